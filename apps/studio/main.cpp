// flowsculpt-studio: the desktop studio (docs/studio.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdlib>

#include "controls.hpp"
#include "session/param_set.hpp"
#include "studio.hpp"

namespace {
/// Allocates a block and keeps only a scrambled copy of its address, so no scan finds it.
[[gnu::noinline]] void plant_leak() {
  [[maybe_unused]] static volatile std::uintptr_t scrambled = 0;
  scrambled = reinterpret_cast<std::uintptr_t>(new int[64]) ^ 0x5a5a5a5a5a5a5a5aULL;
}
}  // namespace

int main(int argc, char** argv) {
  // OpenMP threads that spin while waiting starve the UI thread and the GL driver's threads
  // (measured: 2 instead of 60 sim ticks/s under Xvfb on 2 cores). libgomp reads its policy
  // when it loads, before main, so set it and start again once.
  if (!std::getenv("OMP_WAIT_POLICY")) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: go on with the default policy
  }
  flowsculpt::studio::Options o;
  CLI::App app{"flowsculpt studio: shape 2D liquid and sketch 3D fluid", "flowsculpt-studio"};
  app.set_version_flag("--version", FLOWSCULPT_VERSION);
  app.add_option("--scene", o.scene, "2D scene or 3D sketch scene (default scenes/heart.json)");
  app.add_option("--mode", o.mode, "mode shown first")->check(CLI::IsMember({"shape", "sketch"}));
  std::string size;
  app.add_option("--size", size, "window size WxH (default 1280x720)");
  app.add_option("--screenshot", o.screenshot, "save the window as PNG (after --frames, else at exit)");
  app.add_option("--frames", o.frames, "exit after N UI frames")->check(CLI::PositiveNumber);
  app.add_option("--set", o.sets, "set an engine parameter at the start, NAME=VALUE (repeatable; a 2D "
                 "or a 3D sketch parameter, docs/parameters.md), e.g. --set attraction=50")
      ->allow_extra_args(false);
  app.add_flag("--frame-stats", o.frame_stats, "at exit, print the UI+render work per frame");
  app.add_option("--ready-file", o.ready_file,
                 "write this file once the window takes input (for scripts and tests): the Shape view");
  app.add_option("--save-session", o.save_session,
                 "on exit write the sessions: FILE (Shape) and FILE.sketch.jsonl (Sketch)");
  app.add_flag("--no-restore-prompt", o.no_restore_prompt,
               "do not offer to restore the autosave of a run that did not exit cleanly");
  app.add_flag("--restore", o.restore, "restore the autosave of a run that did not exit cleanly, without asking");
  app.add_option("--autosave-seconds", o.autosave_seconds, "wall time between autosaves (default 60)")
      ->check(CLI::PositiveNumber);
  app.add_option("--play", o.play, "play this Command stream into the first mode at its own times "
                 "(default: a sketch scene's own stream)");
  app.add_option("--open-session", o.open_session, "open a saved session (replayed into its mode)");
  app.add_option("--clip-seconds", o.clip_seconds, "seconds kept for the MP4 export of the last seconds (0: off)")
      ->check(CLI::Range(0.0, 120.0));
  app.add_option("--state-hash-file", o.state_hash_file,
                 "at exit write the engines' state hashes here (to check a headless replay)");
  app.add_option("--mic", o.mic, "microphone for blowing: a device index, part of its name, or off "
                 "(default: the default input)");
  app.add_option("--hands", o.hands, "hand tracker service URL (Leap / Ultraleap WebSocket v6), or off "
                 "(default ws://127.0.0.1:6437/v6.json)");
  app.add_option("--mic-rate", o.mic_rate, "microphone sample rate [Hz] (default: the device's)")
      ->check(CLI::Range(0, 384000));
  bool list_controls = false;
  app.add_flag("--list-controls", list_controls, "print every key, mouse and gamepad control (the F1 help) and exit");
  CLI11_PARSE(app, argc, argv);
  if (list_controls) {
    std::fputs(flowsculpt::studio::controls_text().c_str(), stdout);
    return 0;
  }
  o.size_given = !size.empty();
  o.mode_given = app.count("--mode") > 0;
  if (!size.empty() && std::sscanf(size.c_str(), "%dx%d", &o.width, &o.height) != 2) {
    std::fprintf(stderr, "flowsculpt-studio: --size: expected WxH, got \"%s\"\n", size.c_str());
    return 1;
  }
  if (o.width < 320 || o.height < 240 || o.width > 8192 || o.height > 8192) {
    std::fprintf(stderr, "flowsculpt-studio: --size: must be 320x240 .. 8192x8192, got %s\n", size.c_str());
    return 1;
  }
  // --set: one clear line before any window opens (session/param_set.hpp).
  if (auto sets = flowsculpt::session::parse_param_sets(o.sets); !sets) {
    std::fprintf(stderr, "flowsculpt-studio: %s\n", sets.error().message.c_str());
    return 1;
  }
  // The leak test's positive control (tests/test_studio.cpp): a block nobody frees, so the
  // test proves it would see a leak of the studio's own.
  if (std::getenv("FLOWSCULPT_STUDIO_TEST_LEAK")) plant_leak();
  return flowsculpt::studio::run(o);
}
