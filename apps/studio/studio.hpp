#pragma once
/// The studio window: GLFW + OpenGL 3.3 core + Dear ImGui, the two modes, the HUD, and the
/// screenshot and session outputs that tests check.
#include <string>
#include <vector>

namespace flowsculpt::studio {

struct Options {
  std::string scene;          ///< a 2D scene or a sketch scene ("": the defaults)
  std::string mode = "shape"; ///< the mode shown first: "shape" or "sketch"
  int width = 1280, height = 720;
  /// --size / --mode were given: they win over the remembered window size and mode.
  bool size_given = false, mode_given = false;
  std::string screenshot;     ///< PNG of the window: after `frames` frames, else at exit
  int frames = 0;             ///< > 0: exit after this many UI frames
  std::string save_session;   ///< FILE.jsonl: the Shape session; FILE.sketch.jsonl: the Sketch one
  bool no_restore_prompt = false; ///< a crashed run's autosave is not offered (tests)
  bool restore = false;       ///< a crashed run's autosave is restored without asking
  double autosave_seconds = 60.0; ///< wall time between autosaves (> 0)
  /// Written once 10 UI frames are on screen: scripts and tests wait for it before they send
  /// input ("": none). It holds one line, "shape-view S X0 Y0": the Shape view's pixels per
  /// metre and the framebuffer pixel of the world origin.
  std::string ready_file;
  /// At exit, print the UI + render thread's work per frame (mean, median, p95, max).
  bool frame_stats = false;
  /// A Command stream played into the first mode from the start, at its own times ("": a
  /// sketch scene's own stream, if it names one).
  std::string play;
  /// A saved session (--save-session, autosave) to open: replayed into its mode, whose scene
  /// is opened when --scene does not say otherwise.
  std::string open_session;
  /// At exit, write "shape HASH" and "sketch HASH" (the engines' state hashes, hex) to this
  /// file: a script checks that the saved sessions replay headless to the same state.
  std::string state_hash_file;
  /// The microphone for blowing: "" the default input, digits a device index, else part of
  /// a device name (flowsculpt blow --list-devices); "off": none.
  std::string mic;
  /// The microphone's sample rate [Hz]; 0: the device's default.
  int mic_rate = 0;
  /// The hand tracker's WebSocket (Leap / Ultraleap service, protocol v6), or "off".
  std::string hands = "ws://127.0.0.1:6437/v6.json";
  /// --set NAME=VALUE: engine parameters sent as "set" Commands at the start (recorded in the
  /// sessions); main() has checked them (session/param_set.hpp).
  std::vector<std::string> sets;
  /// Seconds of the window kept for "Export MP4 of the last seconds" (0: off).
  double clip_seconds = 10.0;
};

/// Runs the studio until the window closes or Escape; returns the exit code.
int run(const Options& options);

/// "x/session.jsonl" → "x/session.sketch.jsonl" (the Sketch mode's recorded stream).
std::string sketch_session_path(const std::string& path);

}  // namespace flowsculpt::studio
