// The studio's run: the files it starts with, its frame loop and its outputs at exit (app.hpp
// says where the rest lives). The UI thread never waits on a simulation: each mode's engine
// runs on its own SimRunner thread and the loop draws the newest published frame.
#include "studio.hpp"
#include "app.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "core/atomic_file.hpp"
#include "io/xdg.hpp"
#include "export.hpp"
#include "hands.hpp"
#include "input.hpp"
#include "input/audio/mic_source.hpp"
#include "input/gamepad.hpp"
#include "io/autosave.hpp"
#include "io/data_dir.hpp"
#include "io/command_stream.hpp"
#include "io/png.hpp"
#include "io/scene_json.hpp"
#include "io/sketch_scene.hpp"
#include "pen_tablet.hpp"
#include "pie_menu.hpp"
#include "shape_mode.hpp"
#include "sketch_mode.hpp"

namespace flowsculpt::studio {

namespace fs = std::filesystem;

std::string sketch_session_path(const std::string& path) {
  fs::path p(path);
  if (p.extension() == ".jsonl") p.replace_extension();
  return p.string() + ".sketch.jsonl";
}

int fail(const std::string& message) {
  std::fprintf(stderr, "flowsculpt-studio: %s\n", message.c_str());
  return 1;
}

namespace {

// SIGTERM / SIGINT (logout, Ctrl+C in the terminal, a test): leave the loop as if the window
// closed, so the session, screenshot and autosave are written and nothing is lost.
volatile std::sig_atomic_t g_quit_signal = 0;
extern "C" void on_quit_signal(int) { g_quit_signal = 1; }

/// The crashed run's sessions (each mode's autosave) and the one --open-session names, which
/// is replayed without asking; their scene, when --scene names none.
core::Status read_sessions(Startup& s) {
  Options& o = s.options;
  if (o.restore || !o.no_restore_prompt) {
    for (io::Autosaver* a : {&s.autosaver, &s.autosaver_sketch}) {
      auto crashed = a->crashed_session();
      if (!crashed) std::fprintf(stderr, "flowsculpt-studio: autosave not restored: %s\n", crashed.error().message.c_str());
      else if (crashed.value()) s.pending.push_back(std::move(*crashed.value()));
    }
  }
  if (!o.open_session.empty()) {
    auto opened = io::load_session(o.open_session);
    if (!opened) return opened.error();
    s.pending.assign(1, std::move(opened).value());
    o.restore = true;  // replayed at once, no question
  }
  if (!s.pending.empty() && o.scene.empty()) {
    // The sessions run on their own scenes: open those (when no --scene says otherwise).
    for (const session::Session& p : s.pending) {
      if (p.scene_path == kDefaultSketchScene) {
        if (s.pending.size() == 1) o.mode = "sketch";
      } else if (o.scene.empty() && fs::exists(p.scene_path)) {
        o.scene = p.scene_path;
      }
    }
  }
  return {};
}

/// The scenes: --scene is a 2D scene or a sketch scene (then Sketch comes first on the
/// default 2D scene); without it the defaults.
core::Status read_scenes(Startup& s) {
  Options& o = s.options;
  auto shipped_heart = io::shipped("scenes/heart.json");
  if (!shipped_heart) return shipped_heart.error();
  const std::string& default_shape = shipped_heart.value();
  o.scene = io::find_shipped(o.scene, "scenes");  // a bare name: a shipped scene
  s.shape_path = o.scene.empty() ? default_shape : o.scene;
  s.first_mode = o.mode;
  if (!o.scene.empty()) {
    std::ifstream in(o.scene, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (io::is_sketch_scene_text(text.str())) {
      auto sketch = io::load_sketch_scene(o.scene);
      if (!sketch) return sketch.error();
      s.sketch_file = std::move(sketch).value();
      s.shape_path = default_shape;
      s.first_mode = "sketch";
    }
  }
  auto shape = io::load_scene(s.shape_path);
  if (!shape) return shape.error();
  s.shape_file = std::move(shape).value();
  s.shape_container = s.shape_file.scene.container;
  s.sketch_volume = s.sketch_file.volume;
  return {};
}

/// The stream to play from the start (--play, else the sketch scene's own) and where the
/// Sketch presets are looked for.
core::Status read_script_and_presets(Startup& s) {
  const io::SketchSceneFile& sketch = s.sketch_file;
  std::string play_path = s.options.play;
  if (play_path.empty() && !sketch.commands.empty())
    play_path = (fs::path(sketch.path).parent_path() / sketch.commands).string();
  if (!play_path.empty()) {
    auto stream = io::load_command_stream(play_path);
    if (!stream) return stream.error();
    s.script = std::move(stream).value();
  }
  if (!sketch.path.empty())
    s.preset_dirs.push_back((fs::path(sketch.path).parent_path().parent_path() / "presets").string());
  if (auto presets = io::shipped("presets")) s.preset_dirs.insert(s.preset_dirs.begin(), presets.value());
  // The user's own presets ("Save preset"), after the shipped ones: a saved session's preset
  // Commands name shipped presets the same on every machine.
  const std::string user_presets = io::xdg_app_dir("XDG_DATA_HOME", ".local/share");
  if (!user_presets.empty()) {
    s.user_preset_dir = user_presets + "/presets";
    s.preset_dirs.push_back(s.user_preset_dir);
  }
  return {};
}

core::Result<Startup> read_startup(const Options& options) {
  // Autosave and crash detection ($XDG_STATE_HOME/flowsculpt): a previous run that did not exit
  // cleanly left its marker; its autosave is offered (or restored with --restore).
  Startup s{.options = options,
            .autosaver = io::Autosaver(io::xdg_state_dir(), options.autosave_seconds),
            .autosaver_sketch = io::Autosaver(io::xdg_state_dir(), options.autosave_seconds, "autosave-sketch")};
  if (auto st = read_sessions(s); !st) return st.error();
  // Scenes load before the window opens, so a bad file is one clear line and nothing else.
  if (auto st = read_scenes(s); !st) return st.error();
  if (auto st = read_script_and_presets(s); !st) return st.error();
  return s;
}

}  // namespace

int run(const Options& given) {
  // What the last run left ($XDG_CONFIG_HOME/flowsculpt/studio.json): a damaged file is one
  // warning line and the defaults.
  Options options = given;
  auto remembered = load_settings(settings_path());
  if (!remembered)
    std::fprintf(stderr, "flowsculpt-studio: warning: %s (settings not restored: the defaults)\n",
                 remembered.error().message.c_str());
  const Settings settings = remembered ? remembered.value() : Settings{};
  apply_remembered(options, settings);
  auto start = read_startup(options);
  if (!start) return fail(start.error().message);
  start.value().settings = settings;
  // Before the window, so it goes last: it outlives the modes (their export tasks hand it
  // work) and writes what was asked for before the exit.
  Exporter exporter;
  Window window;
  if (auto st = window.open(options.width, options.height); !st) return fail(st.error().message);
  std::signal(SIGTERM, on_quit_signal);
  std::signal(SIGINT, on_quit_signal);
  App app(std::move(start).value(), window, exporter);
  return app.run();
}  // the app first: the renderers release their GL objects while the context is current

App::App(Startup start, Window& window, Exporter& exporter)
    : o_(start.options),
      window_(window),
      exporter_(exporter),
      modes_(start),
      autosave_(std::move(start.autosaver), std::move(start.autosaver_sketch)),
      hands_(o_.hands, start.shape_container, start.sketch_volume),
      blowing_(o_.mic, o_.mic_rate),
      gamepad_(o_.width * 0.5, o_.height * 0.5),
      clip_(o_.clip_seconds, 30.0, std::size_t(384) << 20, 960),
      last_frame_wall_(wall()),
      sessions_{.dir = io::xdg_user_dir("DOCUMENTS", "Documents") / "flowsculpt"},
      fps_t0_(Clock::now()),
      code_(modes_.gl_failed ? 1 : 0),
      quit_(code_ != 0) {
  restore_settings(start.settings);
}

int App::run() {
  while (!quit_) frame();
  return finish();
}

/// One UI frame: the input to Commands (app-wide keys and the pie menu first, then the mode
/// on screen, then the devices), the menus, the picture, the exports, the swap.
void App::frame() {
  const auto frame_start = Clock::now();
  FrameInput& in = window_.poll();
  Actions act;
  const bool pie_was_open = pie_.is_open();
  handle_keys(in, act);
  input::GamepadActions pa = gamepad_.poll();
  const double now_wall = wall(), dt = std::min(0.1, now_wall - last_frame_wall_);
  last_frame_wall_ = now_wall;
  gamepad_.follow_mouse(in.x, in.y);
  handle_gamepad_menu(pa);
  if (!modes_.prompt && !pie_was_open && !pie_.is_open()) send_to_mode(in, pa, act, dt);
  if (pa.undo) act.undo = true;
  update_devices(in, now_wall);
  apply(act);

  draw_ui(act);
  if (act.switch_mode) modes_.switch_mode();
  modes_.draw(window_.fb_w(), window_.fb_h());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  export_requests(now_wall);
  window_.draw_ui();
  end_frame(frame_start);
}

/// --ready-file, the end of the loop (and --screenshot then), the swap; once a UI second the
/// fps and the autosave; the pacing.
void App::end_frame(Clock::time_point frame_start) {
  const int fb_w = window_.fb_w(), fb_h = window_.fb_h();
  ++frame_;
  if (frame_ == 10 && !o_.ready_file.empty()) {
    // "shape-view S X0 Y0": the Shape view's pixels per metre and the pixel of the world
    // origin (scripts map world points to the pointer with it).
    const core::FramedView2D& v = modes_.shape.framing();
    double x0, y0;
    v.to_pixels({0.0f, 0.0f}, x0, y0);
    char text[96];
    const int n = std::snprintf(text, sizeof text, "shape-view %.6f %.3f %.3f\n", v.scale(), x0, y0);
    if (auto st = core::write_file_atomic(o_.ready_file, std::span<const char>(text, std::size_t(n))); !st)
      std::fprintf(stderr, "flowsculpt-studio: --ready-file: %s\n", st.error().message.c_str());
  }
  quit_ = window_.close_requested() || g_quit_signal || (o_.frames > 0 && frame_ >= o_.frames);
  if (quit_ && !o_.screenshot.empty())
    if (auto st = io::write_png(o_.screenshot, fb_w, fb_h, read_back_buffer(fb_w, fb_h)); !st)
      code_ = fail(st.error().message);
  window_.swap();

  ++fps_frames_;
  const auto now = Clock::now();
  if (now - fps_t0_ >= std::chrono::seconds(1)) {
    fps_ = float(fps_frames_ / std::chrono::duration<double>(now - fps_t0_).count());
    fps_t0_ = now, fps_frames_ = 0;
    // Once a UI second: autosave each mode's session when due and changed.
    if (autosave_.on && !modes_.prompt) autosave_.save_due(modes_);
  }
  // The UI + render thread's own work this frame (input, panels, draw, swap), before
  // the pacing sleep: what --frame-stats reports.
  if (o_.frame_stats)
    work_ms_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - frame_start).count());
  // At most 60 UI frames a second where the driver does not wait for the display.
  std::this_thread::sleep_until(frame_start + std::chrono::microseconds(16600));
}

void App::report_frame_stats() const {
  // Past the first frames (start-up), and the last 100 on their own: a scene that grows
  // (a played stream) is measured at its final size there.
  auto report = [](const char* what, std::vector<double> w) {
    std::sort(w.begin(), w.end());
    double sum = 0;
    for (double v : w) sum += v;
    std::printf("flowsculpt-studio: %s: %zu UI frames, UI+render work per frame: mean %.2f ms, "
                "median %.2f ms, p95 %.2f ms, max %.2f ms\n",
                what, w.size(), sum / double(w.size()), w[w.size() / 2], w[w.size() * 95 / 100], w.back());
  };
  report("all", {work_ms_.begin() + 10, work_ms_.end()});
  if (work_ms_.size() > 120) report("last 100", {work_ms_.end() - 100, work_ms_.end()});
  std::printf("flowsculpt-studio: at exit: %s\n", modes_.hud().c_str());
}

/// The outputs at exit: --frame-stats, the sessions (--save-session), the state hashes, and
/// the crash marker removed. Returns the exit code.
int App::finish() {
  if (o_.frame_stats && work_ms_.size() > 20) report_frame_stats();
  modes_.shape.stop();
  modes_.sketch.stop();
  if (!o_.save_session.empty()) {
    if (auto st = io::save_session(o_.save_session, modes_.shape.session()); !st) code_ = fail(st.error().message);
    if (auto st = io::save_session(sketch_session_path(o_.save_session), modes_.sketch.session()); !st)
      code_ = fail(st.error().message);
  }
  if (!o_.state_hash_file.empty()) {
    char text[96];
    const int n = std::snprintf(text, sizeof text, "shape %016llx\nsketch %016llx\n",
                                static_cast<unsigned long long>(modes_.shape.state_hash()),
                                static_cast<unsigned long long>(modes_.sketch.state_hash()));
    if (auto st = core::write_file_atomic(o_.state_hash_file, std::span<const char>(text, std::size_t(n))); !st)
      code_ = fail(st.error().message);
  }
  // Remembered for the next run; a failure to write it is a warning, not a failed exit.
  if (const std::string path = settings_path(); !path.empty())
    if (auto st = save_settings(path, current_settings()); !st)
      std::fprintf(stderr, "flowsculpt-studio: warning: settings not saved: %s\n", st.error().message.c_str());
  autosave_.finish();
  return code_;
}

}  // namespace flowsculpt::studio
