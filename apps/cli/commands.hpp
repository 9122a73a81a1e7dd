#pragma once
/// Subcommands of the flowsculpt command-line program.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "input/audio/blow_detector.hpp"
#include "sketch3d/sketch.hpp"

namespace flowsculpt::cli {

struct RenderArgs {
  std::string commands;  ///< command stream to play, or empty
  bool show_controls = false;  ///< draw the control particles over the fluid
  std::string scene;
  int frames = -1;           ///< -1: the scene's duration × fps
  std::string out_dir;       ///< PNG frames go here (empty: none)
  std::string video;         ///< MP4 path (empty: none)
  std::string size;          ///< "WxH" (empty: the scene's view size)
  int threads = 0;           ///< 0: all cores
  std::string obj;           ///< sketch scenes: OBJ point export of the last frame (empty: none)
  std::string ply;           ///< sketch scenes: binary PLY export of the last frame (empty: none)
  bool alpha = false;        ///< transparent background: RGBA PNGs, ProRes 4444 .mov with alpha
  /// Overrides the scene's background: "#rrggbb[aa]", a gradient "#top,#bottom" or an image
  /// file (2D; sketch scenes take a colour). Empty: the scene's.
  std::string background;
  std::string style;         ///< sketch scenes: glow | paint | lit (empty: the scene's)
  float exposure = 0.0f;     ///< sketch scenes: exposure in (0, 1000] (0: the scene's)
  std::string look;          ///< 2D scenes: stripes | dye | water (empty: the scene's view.look)
  /// --set NAME=VALUE, in order: parameters of the scene's engine, applied as "set" Commands
  /// at t = 0 (session/param_set.hpp).
  std::vector<std::string> sets;
};
int run_render(const RenderArgs& args);
/// run_render for a 3D sketch scene; width/height 0: the scene's size.
int run_render_sketch(const RenderArgs& args, int width, int height);
/// Loads presets by name: presets/<name>.json next to the scene's folder (a project laid out
/// like this repository), then the presets shipped with flowsculpt.
sketch3d::PresetLoader preset_loader(const std::string& scene_path);

struct SoakArgs {
  double minutes = 1.0;          ///< how long to run [min]
  std::uint64_t seed = 1;        ///< the Commands' random stream
  double check_seconds = 5.0;    ///< wall time between checks [s]
  int particles_2d = 4000;       ///< the 2D liquid's size (the heart scene, rescaled)
  std::size_t capacity_3d = 200000;  ///< the 3D sketch's particle cap
  int threads = 0;               ///< 0: all cores
  std::string log;               ///< CSV of every check (empty: none)
};
int run_soak(const SoakArgs& args);

struct BenchArgs {
  /// Particle counts; empty: the scenario's own (dambreak 5k,20k,100k; heart 20k,50k,100k;
  /// sketch 100k,1M,4M; render 20k).
  std::string sizes;
  std::string solver;  ///< dambreak: list of wcsph, dfsph, iisph; heart: one, or "scene"
  std::string scenario = "dambreak";        ///< dambreak | heart | sketch | render | render3d
  int threads = 0;
  bool reference = true;  ///< also run the scalar path and 1 thread at the first size
  std::string json;       ///< optional machine-readable output
  std::string stream;     ///< heart: the command stream (default scenes/heart.jsonl)
};
int run_bench(const BenchArgs& args);
/// `bench --scenario render3d` (bench_render3d.cpp): ms per frame of the 3D sketch renderer at
/// 960 x 960 for each style and depth cue at each particle count; `json_path` (may be empty)
/// gets the same as JSON. Returns the exit code.
int run_render3d_bench(const std::vector<int>& sizes, const std::string& json_path);
/// `--scenario render` (bench_render.cpp): ms per frame of the 2D looks at each size.
int run_render_bench(const std::vector<int>& sizes);

struct BlowArgs {
  std::string file;          ///< sound file (WAV, FLAC, OGG, .raw 16-bit mono); empty with --mic
  float block_ms = 5.0f;     ///< analysis block [ms], 2..20 (the detector's counts assume 5)
  float window_ms = 0.0f;    ///< analysis window [ms] (0: the detector's default)
  bool json = false;         ///< JSON instead of text lines
  bool features = false;     ///< text: also print every block's features
  float strength = 1.0f;     ///< user strength factor, 0..10
  float smoothing = 0.08f;   ///< strength smoothing time constant [s]
  int raw_rate = 16000;      ///< sample rate of headerless .raw/.pcm files [Hz]
  std::string commands;      ///< write kBlow Commands (JSON lines) here (empty: none)
  std::string apex, axis;    ///< "x,y,z" of the cone for --commands (empty: defaults)
  bool list_devices = false; ///< list the input devices and exit
  bool mic = false;          ///< live: detect from the microphone
  std::string device;        ///< live: device index or part of its name (empty: default)
  int rate = 0;              ///< live: sample rate [Hz] (0: the device's default)
  double seconds = 0.0;      ///< live: stop after this long (0: until Ctrl+C)
  bool calibrate = false;    ///< calibrate from FILE or --mic, save blow.json (blow_calibrate.cpp)
  std::string quiet, blow, speech;  ///< --calibrate: the spans "A-B" [s] (empty: 0-3, 3-6, 6-11)
  bool no_calibration = false;      ///< ignore a saved blow.json
};
/// `flowsculpt blow FILE`: per-block strength lines and the detected segments.
int run_blow(const BlowArgs& args);
/// `flowsculpt blow --calibrate` (blow_calibrate.cpp).
int run_blow_calibrate(const BlowArgs& args);
/// The saved calibration applied to `p` unless --no-calibration; says so on stderr.
void apply_blow_calibration(const BlowArgs& args, input::audio::BlowParams& p);
/// --list-devices and --mic (blow_live.cpp).
int run_blow_live(const BlowArgs& args);
/// flowsculpt hands: Leap frames → finger states → gesture commands, printed per frame.
struct HandsArgs {
  std::string source;      ///< a LeapJS playback recording (.json), or ws://host:port/v6.json
  bool realtime = false;   ///< files: replay at the recording's own timing (default: at once)
  bool sketch = false;     ///< print Sketch-mode commands (brush, hand sphere) instead
  std::string method = "chord";  ///< chord | palm (finger rule, docs/hand-tracking.md)
  std::string thumb = "joints";  ///< joints | palm (thumb rule; palm: the rule before issue 18)
  bool agreement = false;  ///< end with the agreement of the states with the `extended` labels
  std::string scene;       ///< map the interaction box onto this scene's container
  std::string record;      ///< also write the frames to this recording file (atomically)
};
int run_hands(const HandsArgs& args);

}  // namespace flowsculpt::cli
