#pragma once
/// One run of the studio, in parts: what it starts with (Startup, read before the window
/// opens), the two modes behind one face (Modes), their autosaves, the devices, the menus and
/// the frame loop (App). run() in studio.cpp opens the window and hands it to an App.
///
/// Where each part lives: studio.cpp the start-up files, the loop and the exit; app_modes.cpp
/// Modes and Autosave; app_input.cpp the keys, the gamepad and the other devices; app_ui.cpp
/// the menus and what they ask for (exports, sessions, the restore question).
#include "core/noncopyable.hpp"
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/math.hpp"
#include "export.hpp"
#include "hands.hpp"
#include "input.hpp"
#include "input/audio/mic_source.hpp"
#include "input/gamepad.hpp"
#include "io/autosave.hpp"
#include "io/scene_json.hpp"
#include "io/sketch_scene.hpp"
#include "io/user_export.hpp"
#include "pen_tablet.hpp"
#include "pie_menu.hpp"
#include "session/history.hpp"
#include "settings.hpp"
#include "shape_mode.hpp"
#include "sketch_mode.hpp"
#include "studio.hpp"
#include "window.hpp"

namespace flowsculpt::studio {

using Clock = std::chrono::steady_clock;

/// Wall time [s]: the autosave's, the blowing's and the clip's clock (never the simulation's).
inline double wall() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

/// Prints "flowsculpt-studio: <message>" on stderr; returns the exit code 1.
int fail(const std::string& message);

/// What the studio starts with, read before the window opens (studio.cpp), so a bad file is
/// one clear line and nothing else.
struct Startup {
  /// As given, with what a session to open or restore implies (its scene, its mode, restore).
  Options options;
  /// One autosave per mode (autosave.jsonl: Shape, autosave-sketch.jsonl: Sketch), sharing
  /// the crash marker, so work in the mode not on screen is never overwritten by the other's.
  io::Autosaver autosaver, autosaver_sketch;
  std::vector<session::Session> pending{};  ///< the crashed run's sessions (or --open-session's)
  std::string shape_path{};                 ///< the 2D scene file
  io::SceneFile shape_file{};
  io::SketchSceneFile sketch_file{};        ///< the default volume unless --scene is a sketch scene
  core::Box2 shape_container{};             ///< the 2D scene's (the hands' canvas)
  core::Box3 sketch_volume{};
  std::string first_mode{};                 ///< "shape" or "sketch"
  std::vector<core::Command> script{};      ///< played into the first mode from the start
  std::vector<std::string> preset_dirs{};   ///< where Sketch presets are looked for, in order
  std::string user_preset_dir{};            ///< the user's own presets ("": none)
  Settings settings{};                      ///< remembered from the last run (settings.hpp)
};

/// The remembered size and mode into `o` where --size and --mode do not say (app_settings.cpp).
void apply_remembered(Options& o, const Settings& s);

/// Which mode a session belongs to, by its scene.
enum class SessionOf { kShape, kSketch, kOtherScene };

/// The two modes behind one face: the one on screen gets the app's actions (undo, pause, the
/// toolbar, the panel, drawing); the other keeps its state and its runner sleeps. Also the
/// sessions of a run that did not exit cleanly, restored at once or offered until answered.
struct Modes {
  /// Both modes and their GL objects (the window's context is current); the crashed
  /// sessions restored (--restore, --open-session) or kept to offer; the start-up stream
  /// played into the first mode. A renderer that cannot start is said on stderr (gl_failed).
  explicit Modes(Startup& start);

  SessionOf owner(const session::Session& s) const;
  /// Tells both runners which mode is on screen (sketch_mode).
  void activate();
  /// The other mode on screen; nothing of this one stays half drawn.
  void switch_mode();
  /// The crashed run's sessions into their modes; the first one's mode is the one on screen.
  void restore_pending();

  // The mode on screen's.
  void end_gesture() { sketch_mode ? sketch.end_gesture() : shape.end_gesture(); }
  void undo() { sketch_mode ? sketch.undo() : shape.undo(); }
  void redo() { sketch_mode ? sketch.redo() : shape.redo(); }
  bool can_undo() const { return sketch_mode ? sketch.can_undo() : shape.can_undo(); }
  bool can_redo() const { return sketch_mode ? sketch.can_redo() : shape.can_redo(); }
  void toggle_pause() { sketch_mode ? sketch.toggle_pause() : shape.toggle_pause(); }
  void send_external(core::Command c) { sketch_mode ? sketch.send_external(std::move(c)) : shape.send_external(std::move(c)); }
  std::string hud() const { return sketch_mode ? sketch.hud() : shape.hud(); }
  std::vector<PieItem> pie_items() { return sketch_mode ? sketch.pie_items() : shape.pie_items(); }
  std::vector<PieSwatch> pie_swatches() { return sketch_mode ? sketch.pie_swatches() : std::vector<PieSwatch>{}; }
  void toolbar() { sketch_mode ? sketch.toolbar() : shape.toolbar(); }
  void panel() { sketch_mode ? sketch.panel() : shape.panel(); }
  void draw(int fb_w, int fb_h) { sketch_mode ? sketch.draw(fb_w, fb_h) : shape.draw(fb_w, fb_h); }

  ShapeMode shape;
  SketchMode sketch;
  std::string shape_path;
  bool gl_failed = false;
  bool sketch_mode = false;               ///< Sketch is on screen (else Shape)
  std::vector<session::Session> pending;  ///< the crashed run's sessions, to offer
  std::vector<bool> pending_sketch;       ///< pending[k] is a Sketch session
  bool prompt = false;                    ///< the restore question is up: the scene gets no input
};

/// Both modes' autosaves ($XDG_STATE_HOME/flowsculpt), started on construction: both or
/// neither, since a half-started pair would leave the shared marker behind on exit.
struct Autosave {
  Autosave(io::Autosaver shape_saver, io::Autosaver sketch_saver);
  /// Each mode's session when due and changed.
  void save_due(const Modes& modes);
  /// Clean exit: the crash marker goes (the autosaves stay).
  void finish();

  io::Autosaver shape, sketch;
  bool on = false;
};

/// The microphone ([seed001 §4.5.2]): blowing into it pushes the fluid; without one the
/// studio goes on (B held blows at the slider's strength).
struct Blowing {
  /// `device` as Options::mic ("off": none); a microphone that cannot open is said on stderr.
  Blowing(const std::string& device, int rate);
  /// Says once (stderr and the panel) when the microphone failed after it opened.
  void check_mic();
  /// How hard the person blows now: the microphone, or B held.
  float level() const;

  std::unique_ptr<input::audio::MicSource> mic;
  std::string mic_line = "mic: off";
  bool mic_failure_shown = false;
  float blow_factor = 1.0f;  ///< the "mic strength" slider: B's strength too
  bool blow_key = false;     ///< B held
};

/// The gamepad ([seed001 §4.1]'s Flystick roles): the first controller GLFW maps.
struct Gamepad {
  Gamepad(double x0, double y0) : x(x0), y(y0) {}
  /// This frame's actions; when it was unplugged, the release of whatever it held (a held
  /// trigger ends its stroke).
  input::GamepadActions poll();
  /// The mouse leads: when it moved, the stick's pointer is where the mouse is.
  void follow_mouse(double mouse_x, double mouse_y);
  /// Shape mode's gamepad as pointer events: the right stick moves the fingertip, the right
  /// trigger draws (the left button), the left trigger is the left hand's clench (Space).
  FrameInput shape_input(const input::GamepadActions& a, const FrameInput& in, double dt);

  input::GamepadMapper mapper;
  bool present = false;
  std::string name;
  double x, y;  ///< the pointer the right stick moves [framebuffer px]
  double last_mouse_x = -1, last_mouse_y = -1;
};

/// Sessions saved to and opened from Documents/flowsculpt (Ctrl+S saves).
struct SessionFiles {
  std::filesystem::path dir;
  std::vector<std::filesystem::path> recent{};  ///< the newest few, listed in the File window
  double recent_at = -1e9;                      ///< wall time of the listing (-1e9: list again)
  std::string line{};                           ///< what the last open did
};

/// The app-wide actions of one UI frame (keys, gamepad, toolbar), done after the input went
/// to the mode on screen.
struct Actions {
  bool switch_mode = false, pause = false, undo = false, redo = false;
  bool preview = false;  ///< toggle preview mode (V)
};

/// One run of the studio on an open window: the frame loop (input → Commands, the menus, the
/// picture, the outputs) and what it keeps between frames. The window and the exporter
/// outlive it.
class App : core::NonCopyable {
 public:
  App(Startup start, Window& window, Exporter& exporter);
  /// Frames until the window closes (Escape), SIGTERM/SIGINT or --frames; then the outputs
  /// at exit. Returns the exit code.
  int run();

 private:
  // The loop (studio.cpp).
  void frame();
  void end_frame(Clock::time_point frame_start);
  void report_frame_stats() const;
  int finish();
  // Input (app_input.cpp).
  void handle_keys(const FrameInput& in, Actions& act);
  void toggle_pie(float ui_x, float ui_y);
  void handle_gamepad_menu(input::GamepadActions& pa);
  void send_to_mode(const FrameInput& in, const input::GamepadActions& pa, Actions& act, double dt);
  void update_devices(const FrameInput& in, double now_wall);
  void apply(const Actions& act);
  void toggle_preview();
  // The menus and what they ask for (app_ui.cpp).
  void draw_ui(Actions& act);
  float toolbar(Actions& act, float ui_w);
  void blowing_panel();
  void file_panel();
  void sessions_panel();
  void restore_prompt(float ui_w, float ui_h);
  std::vector<PieItem> pie_items();
  void save_session_of(bool sketch_side, const std::string& what);
  void open_session_file(const std::filesystem::path& path);
  void export_requests(double now_wall);
  // Remembered between runs (app_settings.cpp).
  void restore_settings(const Settings& s);
  Settings current_settings() const;

  // Built in this order, the start-up order (the devices open once the work is restored and
  // autosaved), and gone in the reverse: the modes last, their GL objects before the window.
  Options o_;
  Window& window_;
  Exporter& exporter_;
  Modes modes_;
  Autosave autosave_;  // after modes_: started once the crashed sessions are restored or offered
  /// A graphics tablet's pen pressure (XInput 2; none without a tablet).
  PenTablet pen_;
  /// The hand tracker ([seed000 §3]): its frames become Commands of the mode on screen.
  HandInput hands_;
  Blowing blowing_;
  PieMenu pie_;
  Gamepad gamepad_;
  bool show_file_ = false, want_screenshot_ = false, want_clip_ = false;
  bool show_help_ = false;  ///< the F1 overlay of every control
  bool show_panel_ = true;  ///< the settings panel (N); hidden, the picture takes its strip
  /// What the last run left, and the looks the scenes came with: a look is remembered when
  /// the person chose another than the scene's (app_settings.cpp).
  Settings remembered_;
  core::Look2D scene_look_{};
  Settings::SketchLook scene_sketch_look_{};
  /// Preview mode (V): the picture only, no menus, panels or HUD; Sketch mode also hides its
  /// tools and does not draw (SketchMode::set_preview). V or Escape leaves it.
  bool preview_ = false;
  io::ClipRecorder clip_;
  double last_frame_wall_;
  SessionFiles sessions_;
  Clock::time_point fps_t0_;
  std::vector<double> work_ms_;  // --frame-stats
  int fps_frames_ = 0, frame_ = 0;
  float fps_ = 0.0f;
  int code_;
  bool quit_;
};

}  // namespace flowsculpt::studio
