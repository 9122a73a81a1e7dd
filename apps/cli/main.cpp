// flowsculpt: batch renders, benchmarks and tools. Thin: every piece of work lives in the libraries.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "commands.hpp"

namespace {

/// --threads N: how many threads `what` may use, 0 for all cores (the same option everywhere).
void add_threads_option(CLI::App* command, int& threads, const std::string& what) {
  command->add_option("--threads", threads, what + " (0: all cores)")->check(CLI::Range(0, 256));
}

using namespace flowsculpt::cli;  // NOLINT(google-build-using-namespace): the Args types

/// The `render` subcommand and its options, filling `r`.
CLI::App* add_render(CLI::App& app, RenderArgs& r) {
  auto* render = app.add_subcommand("render", "render a scene headless to PNG frames and/or MP4/MOV");
  render->add_option("scene", r.scene, "scene file (JSON, docs/scene-format.md), or a shipped one's name")->required();
  render->add_option("--frames", r.frames, "number of frames (default: scene duration x fps)")
      ->check(CLI::Range(1, 1000000));
  render->add_option("--commands", r.commands,
                     "command stream to play (JSON lines, docs/command-stream.md), or a shipped one's name");
  render->add_flag("--show-controls", r.show_controls, "draw the control particles as dots");
  render->add_option("--out", r.out_dir, "directory for PNG frames");
  render->add_option("--video", r.video,
                     "video file to write: FILE.mp4 (H.264) or FILE.mov (ProRes 4444 with alpha)");
  render->add_flag("--alpha", r.alpha,
                   "transparent background: RGBA PNG frames (straight alpha) and/or --video FILE.mov");
  render->add_option("--background", r.background,
                     "background instead of the scene's: #rrggbb[aa], a gradient #top,#bottom, or "
                     "an image file (PNG/JPEG, cover-fit; 2D scenes)");
  render->add_option("--size", r.size, "output size WxH in pixels (default: the scene's)");
  render->add_option("--look", r.look,
                     "2D scenes: how the liquid is drawn, stripes (splats), dye or water "
                     "(default: the scene's view.look; docs/rendering.md)");
  add_threads_option(render, r.threads, "simulation threads");
  render->add_option("--set", r.sets,
                     "set an engine parameter before the first frame, NAME=VALUE (repeatable; "
                     "names and ranges: docs/parameters.md), e.g. --set attraction=50")
      ->allow_extra_args(false);
  render->add_option("--obj", r.obj, "3D sketch: export the last frame's points as OBJ (v x y z r g b)");
  render->add_option("--ply", r.ply, "3D sketch: export the last frame's points as binary PLY");
  render->add_option("--style", r.style,
                     "3D sketch: glow (additive light, seed 001 §4.7), paint (pigment) or lit "
                     "(shaded spheres that hide what is behind them); default: the scene's")
      ->check(CLI::IsMember({"glow", "paint", "lit"}));
  render->add_option("--exposure", r.exposure,
                     "3D sketch: glow: brightness of the light; paint: how fast pigment covers; "
                     "lit: light (0.5 as designed); in (0, 1000], default: the scene's")
      ->check(CLI::PositiveNumber & CLI::Range(0.0, 1000.0));
  return render;
}

/// The `bench` subcommand and its options, filling `b`.
CLI::App* add_bench(CLI::App& app, BenchArgs& b) {
  auto* bench = app.add_subcommand("bench", "measure the engines (see --scenario)");
  bench->add_option("--sizes", b.sizes, "comma-separated particle counts");
  bench->add_option("--scenario", b.scenario,
                    "dambreak (Martin & Moyce), heart (the heart demo), sketch (3D particle "
                    "update; sizes default to 100000,1000000,4000000), render (ms per frame "
                    "of the 2D looks, 960x960, offscreen; sizes default to 20000) or render3d "
                    "(the 3D renderer's styles at 960x960; sizes default to 1000000)")
      ->check(CLI::IsMember({"dambreak", "heart", "sketch", "render", "render3d"}));
  bench->add_option("--solver", b.solver,
                    "dambreak: comma-separated solvers of wcsph, dfsph, iisph (default iisph,dfsph: "
                    "the new solver beside the old one); heart: one of them, or 'scene' for the "
                    "scene's own");
  add_threads_option(bench, b.threads, "threads");
  bench->add_flag("!--no-reference", b.reference, "skip the scalar and 1-thread reference runs");
  bench->add_option("--json", b.json, "also write the results as JSON to this file");
  bench->add_option("--stream", b.stream,
                    "heart: another command stream on the heart's scene (scenes/star.jsonl, "
                    "s.jsonl, ring.jsonl; default heart.jsonl); the target is its control strokes");
  return bench;
}

/// The `blow` subcommand and its options, filling `w`.
CLI::App* add_blow(CLI::App& app, BlowArgs& w) {
  auto* blow = app.add_subcommand(
      "blow", "blow detection (docs/blowing.md): per-block strength and segments of a sound file "
              "or the live microphone");
  blow->add_option("file", w.file, "sound file: WAV, FLAC, OGG or headerless 16-bit .raw");
  blow->add_option("--block-ms", w.block_ms, "analysis block [ms] (default 5)")
      ->check(CLI::Range(2.0, 20.0));
  blow->add_option("--window-ms", w.window_ms, "analysis window [ms] (default 64)")
      ->check(CLI::Range(0.0, 100.0));
  blow->add_flag("--json", w.json, "print JSON instead of text lines");
  blow->add_flag("--features", w.features, "text: print every block's features too");
  blow->add_option("--strength", w.strength, "user strength factor")->check(CLI::Range(0.0, 10.0));
  blow->add_option("--smoothing", w.smoothing, "strength smoothing time constant [s]")
      ->check(CLI::Range(0.0, 5.0));
  blow->add_option("--raw-rate", w.raw_rate, "sample rate of .raw/.pcm files [Hz]")
      ->check(CLI::Range(8000, 384000));
  blow->add_option("--commands", w.commands, "write the strength as blow Commands (JSON lines)");
  blow->add_option("--apex", w.apex, "cone apex x,y,z [m] for --commands (default 0,1.6,2)");
  blow->add_option("--axis", w.axis, "cone axis x,y,z for --commands (default 0,0,-1)");
  blow->add_flag("--list-devices", w.list_devices, "list the audio input devices");
  blow->add_flag("--mic", w.mic, "detect live from the microphone");
  blow->add_option("--device", w.device, "--mic: device index or part of its name");
  blow->add_option("--rate", w.rate, "--mic: sample rate [Hz] (default: the device's)")
      ->check(CLI::Range(0, 384000));
  blow->add_option("--seconds", w.seconds, "--mic: stop after this many seconds")
      ->check(CLI::Range(0.0, 86400.0));
  blow->add_flag("--calibrate", w.calibrate,
                 "calibrate to this microphone and room from FILE or --mic (quiet, a blow, a "
                 "sentence) and save $XDG_CONFIG_HOME/flowsculpt/blow.json");
  blow->add_option("--quiet", w.quiet, "--calibrate: the quiet span A-B [s] (default 0-3)");
  blow->add_option("--blow", w.blow, "--calibrate: the blow span A-B [s] (default 3-6)");
  blow->add_option("--speech", w.speech, "--calibrate: the sentence span A-B [s] (default 6-11)");
  blow->add_flag("--no-calibration", w.no_calibration, "ignore a saved blow.json");
  return blow;
}

/// The `hands` subcommand and its options, filling `h`.
CLI::App* add_hands(CLI::App& app, HandsArgs& h) {
  auto* hands = app.add_subcommand(
      "hands", "print per-frame finger states and gesture commands from Leap Motion frames");
  hands->add_option("source", h.source, "LeapJS playback recording (.json) or ws://host:port/v6.json")
      ->required();
  hands->add_flag("--realtime", h.realtime, "replay a file at its own timing");
  hands->add_flag("--sketch", h.sketch, "Sketch mode: brush (right pinch) and hand sphere (left palm)");
  hands->add_option("--method", h.method, "finger rule: chord (default) or palm (seed 000 literal)")
      ->check(CLI::IsMember({"chord", "palm"}));
  hands->add_option("--thumb", h.thumb, "thumb rule: joints (default) or palm (before issue 18)")
      ->check(CLI::IsMember({"joints", "palm"}));
  hands->add_flag("--agreement", h.agreement,
                  "end with each finger's agreement with the tracker's own `extended` labels");
  hands->add_option("--scene", h.scene, "map the interaction box onto this scene's container");
  hands->add_option("--record", h.record, "also write the frames to this recording file");
  return hands;
}

/// The `soak` subcommand and its options, filling `k`.
CLI::App* add_soak(CLI::App& app, SoakArgs& k) {
  auto* soak = app.add_subcommand(
      "soak", "a long run of both engines under random, seeded Commands, checked every few "
              "seconds: no NaN, no escapes, counts within caps, memory flat after warm-up");
  soak->add_option("--minutes", k.minutes, "how long [min] (default 1)")->check(CLI::Range(0.05, 1440.0));
  soak->add_option("--seed", k.seed, "seed of the Commands' random stream (default 1)");
  soak->add_option("--check-seconds", k.check_seconds, "wall seconds between checks (default 5)")
      ->check(CLI::Range(0.5, 600.0));
  soak->add_option("--particles-2d", k.particles_2d, "2D liquid particles (default 4000)")
      ->check(CLI::Range(500, 200000));
  soak->add_option("--capacity-3d", k.capacity_3d, "3D sketch particle cap (default 200000)")
      ->check(CLI::Range(1000, 4000000));
  add_threads_option(soak, k.threads, "threads");
  soak->add_option("--log", k.log, "also write every check as CSV to this file");
  return soak;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flowsculpt — a fluid-art studio (2D SPH shape design and 3D fluid sketching)"};
  app.set_version_flag("--version", std::string("flowsculpt ") + FLOWSCULPT_VERSION);
  app.require_subcommand(1);

  RenderArgs r;
  BenchArgs b;
  BlowArgs w;
  HandsArgs h;
  SoakArgs k;
  CLI::App* render = add_render(app, r);
  CLI::App* bench = add_bench(app, b);
  CLI::App* blow = add_blow(app, w);
  CLI::App* hands = add_hands(app, h);
  CLI::App* soak = add_soak(app, k);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (*render) {
    if (r.out_dir.empty() && r.video.empty() && r.obj.empty() && r.ply.empty()) {
      std::fprintf(stderr,
                   "flowsculpt render: give --out DIR and/or --video FILE.mp4|FILE.mov (or "
                   "--obj/--ply for a sketch)\n");
      return 2;
    }
    return run_render(r);
  }
  if (*bench) return run_bench(b);
  if (*blow) return run_blow(w);
  if (*hands) return run_hands(h);
  if (*soak) return run_soak(k);
  return 2;
}
