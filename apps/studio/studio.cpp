// The studio window and its frame loop. The UI thread never waits on a simulation: each mode's
// engine runs on its own SimRunner thread and the loop draws the newest published frame.
#include "studio.hpp"

#include <epoxy/gl.h>
// GLFW after epoxy (which provides the GL declarations).
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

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
#include "io/command_stream.hpp"
#include "io/png.hpp"
#include "io/scene_json.hpp"
#include "io/sketch_scene.hpp"
#include "pen_tablet.hpp"
#include "pie_menu.hpp"
#include "session/history.hpp"
#include "shape_mode.hpp"
#include "sketch_mode.hpp"

namespace flowsculpt::studio {

namespace fs = std::filesystem;

std::string sketch_session_path(const std::string& path) {
  fs::path p(path);
  if (p.extension() == ".jsonl") p.replace_extension();
  return p.string() + ".sketch.jsonl";
}

namespace {

// SIGTERM / SIGINT (logout, Ctrl+C in the terminal, a test): leave the loop as if the window
// closed, so the session, screenshot and autosave are written and nothing is lost.
volatile std::sig_atomic_t g_quit_signal = 0;
extern "C" void on_quit_signal(int) { g_quit_signal = 1; }

int fail(const std::string& message) {
  std::fprintf(stderr, "flowsculpt-studio: %s\n", message.c_str());
  return 1;
}

/// Collects GLFW's events between frames (installed before ImGui's, which chains to them).
struct EventSink {
  FrameInput frame;
  double x = 0, y = 0;
  double scale_x = 1, scale_y = 1;  // window → framebuffer pixels
  InputEvent make(InputEvent::Type type) const {
    InputEvent e;
    e.type = type, e.x = x, e.y = y;
    e.over_ui = ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse;
    return e;
  }
};

EventSink* sink(GLFWwindow* w) { return static_cast<EventSink*>(glfwGetWindowUserPointer(w)); }

void on_cursor(GLFWwindow* w, double x, double y) {
  EventSink* s = sink(w);
  s->x = x * s->scale_x, s->y = y * s->scale_y;
  s->frame.events.push_back(s->make(InputEvent::Type::kMove));
}
void on_button(GLFWwindow* w, int button, int action, int mods) {
  EventSink* s = sink(w);
  InputEvent e = s->make(InputEvent::Type::kButton);
  e.code = button, e.press = action == GLFW_PRESS, e.mods = mods;
  s->frame.events.push_back(e);
}
void on_key(GLFWwindow* w, int key, int, int action, int mods) {
  if (action == GLFW_REPEAT) return;
  EventSink* s = sink(w);
  InputEvent e = s->make(InputEvent::Type::kKey);
  e.code = key, e.press = action == GLFW_PRESS, e.mods = mods;
  s->frame.events.push_back(e);
}
void on_scroll(GLFWwindow* w, double, double dy) {
  EventSink* s = sink(w);
  InputEvent e = s->make(InputEvent::Type::kScroll);
  e.scroll = dy;
  e.mods = (glfwGetKey(w, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS)
               ? GLFW_MOD_CONTROL : 0;
  s->frame.events.push_back(e);
}

/// The window's back buffer as RGBA8, top row first, opaque.
std::vector<std::uint8_t> read_back_buffer(int w, int h) {
  std::vector<std::uint8_t> rows(std::size_t(w) * h * 4), out(rows.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t stride = std::size_t(w) * 4;
  for (int y = 0; y < h; ++y)
    std::copy_n(rows.data() + std::size_t(h - 1 - y) * stride, stride, out.data() + std::size_t(y) * stride);
  for (std::size_t k = 3; k < out.size(); k += 4) out[k] = 255;
  return out;
}

}  // namespace

int run(const Options& options) {
  Options o = options;
  using Clock = std::chrono::steady_clock;
  auto wall = [] { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); };
  // Autosave and crash detection ($XDG_STATE_HOME/flowsculpt): a previous run that did not exit
  // cleanly left its marker; its autosave is offered (or restored with --restore).
  // One autosave per mode (autosave.jsonl: Shape, autosave-sketch.jsonl: Sketch), sharing the
  // crash marker, so work in the mode not on screen is never overwritten by the other's.
  io::Autosaver autosaver(io::xdg_state_dir(), o.autosave_seconds);
  io::Autosaver autosaver_sketch(io::xdg_state_dir(), o.autosave_seconds, "autosave-sketch");
  std::vector<session::Session> pending;  // the crashed run's sessions, to offer
  if (o.restore || !o.no_restore_prompt) {
    for (io::Autosaver* a : {&autosaver, &autosaver_sketch}) {
      auto crashed = a->crashed_session();
      if (!crashed) std::fprintf(stderr, "flowsculpt-studio: autosave not restored: %s\n", crashed.error().message.c_str());
      else if (crashed.value()) pending.push_back(std::move(*crashed.value()));
    }
  }
  if (!o.open_session.empty()) {
    auto opened = io::load_session(o.open_session);
    if (!opened) return fail(opened.error().message);
    pending.assign(1, std::move(opened).value());
    o.restore = true;  // replayed at once, no question
  }
  if (!pending.empty() && o.scene.empty()) {
    // The sessions run on their own scenes: open those (when no --scene says otherwise).
    for (const session::Session& p : pending) {
      if (p.scene_path == kDefaultSketchScene) {
        if (pending.size() == 1) o.mode = "sketch";
      } else if (o.scene.empty() && fs::exists(p.scene_path)) {
        o.scene = p.scene_path;
      }
    }
  }
  // Scenes load before the window opens, so a bad file is one clear line and nothing else.
  std::string shape_path = o.scene.empty() ? std::string(FLOWSCULPT_SCENES_DIR) + "/heart.json" : o.scene;
  io::SketchSceneFile sketch_file;
  std::string first_mode = o.mode;
  if (!o.scene.empty()) {
    std::ifstream in(o.scene, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (io::is_sketch_scene_text(text.str())) {
      auto s = io::load_sketch_scene(o.scene);
      if (!s) return fail(s.error().message);
      sketch_file = std::move(s).value();
      shape_path = std::string(FLOWSCULPT_SCENES_DIR) + "/heart.json";
      first_mode = "sketch";
    }
  }
  auto shape_file = io::load_scene(shape_path);
  if (!shape_file) return fail(shape_file.error().message);
  const core::Box2 shape_container = shape_file.value().scene.container;
  const core::Box3 sketch_volume = sketch_file.volume;
  // A stream to play from the start: --play, else the sketch scene's own.
  std::string play_path = o.play;
  if (play_path.empty() && !sketch_file.commands.empty())
    play_path = (fs::path(sketch_file.path).parent_path() / sketch_file.commands).string();
  std::vector<core::Command> script;
  if (!play_path.empty()) {
    auto stream = io::load_command_stream(play_path);
    if (!stream) return fail(stream.error().message);
    script = std::move(stream).value();
  }
  std::vector<std::string> preset_dirs;
  if (!sketch_file.path.empty())
    preset_dirs.push_back((fs::path(sketch_file.path).parent_path().parent_path() / "presets").string());
  preset_dirs.insert(preset_dirs.begin(), FLOWSCULPT_PRESETS_DIR);
  // The user's own presets ("Save preset"), after the shipped ones: a saved session's preset
  // Commands name shipped presets the same on every machine.
  const std::string user_presets = io::xdg_app_dir("XDG_DATA_HOME", ".local/share");
  if (!user_presets.empty()) preset_dirs.push_back(user_presets + "/presets");

  if (!glfwInit()) return fail("cannot open a window: GLFW could not initialize (is DISPLAY set?)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "flowsculpt-studio", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    return fail("cannot open an OpenGL 3.3 core window");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  EventSink events;
  glfwSetWindowUserPointer(window, &events);
  glfwSetCursorPosCallback(window, on_cursor);
  glfwSetMouseButtonCallback(window, on_button);
  glfwSetKeyCallback(window, on_key);
  glfwSetScrollCallback(window, on_scroll);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsLight();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  std::signal(SIGTERM, on_quit_signal);
  std::signal(SIGINT, on_quit_signal);
  int code = 0;
  Exporter exporter;  // outlives the modes: their export tasks hand it work
  {
    ShapeMode shape(std::move(shape_file).value(), shape_path);
    SketchMode sketch(std::move(sketch_file), preset_dirs);
    if (!user_presets.empty()) sketch.set_user_preset_dir(user_presets + "/presets");
    if (auto st = shape.init_gl(); !st) code = fail(st.error().message);
    if (auto st = sketch.init_gl(); !st) code = fail(st.error().message);
    bool sketch_mode = first_mode == "sketch";
    // Which mode each crashed session belongs to (by its scene); one for another scene is left.
    std::vector<bool> pending_sketch;
    for (std::size_t k = 0; k < pending.size();) {
      const bool is_sketch = pending[k].scene_path == sketch.scene_path();
      if (!is_sketch && pending[k].scene_path != shape_path) {
        std::fprintf(stderr, "flowsculpt-studio: autosave not restored: it is for the scene %s\n",
                     pending[k].scene_path.c_str());
        pending.erase(pending.begin() + std::ptrdiff_t(k));
        continue;
      }
      pending_sketch.push_back(is_sketch);
      ++k;
    }
    auto restore_pending = [&] {
      for (std::size_t k = 0; k < pending.size(); ++k) {
        if (pending_sketch[k]) sketch.restore(std::move(pending[k]));
        else shape.restore(std::move(pending[k]));
      }
      if (!pending.empty()) sketch_mode = pending_sketch.front();
      pending.clear();
    };
    if (!pending.empty() && o.restore) restore_pending();
    if (!script.empty()) sketch_mode ? sketch.play(std::move(script)) : shape.play(std::move(script));
    bool prompt = !pending.empty();
    shape.set_active(!sketch_mode);
    sketch.set_active(sketch_mode);
    // Both or neither: a half-started pair would leave the shared marker behind on exit.
    bool autosave = false;
    if (auto st = autosaver.start(wall()); !st) {
      std::fprintf(stderr, "flowsculpt-studio: no autosave: %s\n", st.error().message.c_str());
    } else if (auto st2 = autosaver_sketch.start(wall()); !st2) {
      std::fprintf(stderr, "flowsculpt-studio: no autosave: %s\n", st2.error().message.c_str());
      autosaver.finish();
    } else {
      autosave = true;
    }

    // A graphics tablet's pen pressure (XInput 2; none without a tablet).
    PenTablet pen;

    // The hand tracker ([seed000 §3]): its frames become Commands of the mode on screen.
    HandInput hands(o.hands, shape_container, sketch_volume);

    // The microphone ([seed001 §4.5.2]): blowing into it pushes the fluid; without one the
    // studio goes on (B held blows at full strength).
    std::unique_ptr<input::audio::MicSource> mic;
    std::string mic_line = "mic: off";
    bool mic_failure_shown = false;
    float blow_factor = 1.0f;
    if (o.mic != "off") {
      input::audio::MicOptions mic_options;
      mic_options.device = o.mic;
      mic_options.rate = o.mic_rate;
      auto opened = input::audio::MicSource::open(mic_options);
      if (opened) {
        mic = std::move(opened).value();
        mic_line = "mic: " + mic->device_name();
      } else {
        std::fprintf(stderr, "flowsculpt-studio: %s (hold B to blow)\n",
                     opened.error().message.c_str());
        mic_line = "mic: none";
      }
    }
    bool blow_key = false;
    auto blowing_panel = [&] {
      ImGui::Separator();
      ImGui::TextUnformatted("Blowing");
      ImGui::TextWrapped("%s", mic_line.c_str());
      ImGui::TextDisabled("%s", pen.status().c_str());
      const float level = mic ? mic->strength() : 0.0f;
      ImGui::ProgressBar(std::min(1.0f, level), ImVec2(-1, 0), level > 0 ? "blowing" : "quiet");
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("How hard you are blowing into the microphone now.");
      if (ImGui::SliderFloat("mic strength", &blow_factor, 0.0f, 4.0f, "%.2f") && mic) mic->set_strength_factor(blow_factor);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("How much a breath pushes: more for a quiet microphone. Hold B to blow without one.");
    };

    // Pie menu, gamepad, exports.
    PieMenu pie;
    input::GamepadMapper pad;
    bool pad_present = false;
    std::string pad_name;
    double pad_x = o.width * 0.5, pad_y = o.height * 0.5;  // the pointer the right stick moves
    double last_mouse_x = -1, last_mouse_y = -1;
    bool show_export = false, want_screenshot = false, want_clip = false;
    io::ClipRecorder clip(o.clip_seconds, 30.0, std::size_t(384) << 20, 960);
    double last_frame_wall = wall();
    // Sessions: saved to and opened from Documents/flowsculpt (Ctrl+S saves).
    const fs::path sessions_dir = io::xdg_user_dir("DOCUMENTS", "Documents") / "flowsculpt";
    std::vector<fs::path> recent;
    double recent_at = -1e9;
    std::string session_line;
    auto save_session_of = [&](bool sketch_side, const std::string& what) {
      auto job = [&exporter, sessions_dir, what](session::Session s) {
        exporter.run(what, [s = std::move(s), sessions_dir]() -> core::Result<std::string> {
          auto path = io::save_new(sessions_dir, "jsonl", [&](const std::string& p) { return io::save_session(p, s); });
          if (!path) return path.error();
          return path.value().string() + " (" + std::to_string(s.commands.size()) + " Commands)";
        });
      };
      if (sketch_side) sketch.with_session(job);
      else shape.with_session(job);
      recent_at = -1e9;  // list it
    };
    auto open_session_file = [&](const fs::path& path) {
      auto loaded = io::load_session(path.string());
      if (!loaded) {
        session_line = loaded.error().message;
        return;
      }
      session::Session s = std::move(loaded).value();
      const bool for_sketch = s.scene_path == sketch.scene_path();
      if (!for_sketch && s.scene_path != shape_path) {
        session_line = path.filename().string() + " is for the scene " + s.scene_path +
                       ": start the studio with --open-session " + path.string();
        return;
      }
      // The work it replaces is kept: saved first, like any session.
      save_session_of(for_sketch, "the work before opening");
      if (for_sketch) sketch.open(std::move(s));
      else shape.open(std::move(s));
      if (for_sketch != sketch_mode) {
        sketch_mode = for_sketch;
        shape.set_active(!sketch_mode);
        sketch.set_active(sketch_mode);
      }
      session_line = "opened " + path.filename().string();
    };
    auto sessions_panel = [&] {
      ImGui::Separator();
      if (ImGui::Button("Save session (Ctrl+S)")) save_session_of(sketch_mode, "session");
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Everything you did in this mode, to Documents/flowsculpt; open it again below.");
      if (wall() - recent_at > 2.0) {
        recent.clear();
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(sessions_dir, ec))
          if (e.path().extension() == ".jsonl") recent.push_back(e.path());
        std::sort(recent.begin(), recent.end(), [](const fs::path& a, const fs::path& b) { return a.filename() > b.filename(); });
        if (recent.size() > 8) recent.resize(8);
        recent_at = wall();
      }
      if (!recent.empty()) ImGui::TextDisabled("open a session (replaces the work, which is saved first):");
      for (const fs::path& p : recent)
        if (ImGui::SmallButton(p.filename().string().c_str())) open_session_file(p);
      if (!session_line.empty()) ImGui::TextWrapped("%s", session_line.c_str());
    };
    auto export_panel = [&] {
      if (ImGui::Button("Screenshot (F12)")) want_screenshot = true;
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Save the picture, without the menus, to Pictures/flowsculpt.");
      ImGui::BeginDisabled(clip.seconds() <= 0);
      char label[64];
      std::snprintf(label, sizeof label, "MP4 of the last %.0f s", clip.seconds());
      if (ImGui::Button(label)) want_clip = true;
      if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("Save what the window showed in the last seconds as a video, to Videos/flowsculpt (Shift+F12).");
      ImGui::EndDisabled();
      if (sketch_mode) {
        if (ImGui::Button("Points as OBJ")) sketch.export_points(false, exporter);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("The sketch as a point cloud for Blender & co., to Documents/flowsculpt.");
        ImGui::SameLine();
        if (ImGui::Button("Points as PLY")) sketch.export_points(true, exporter);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("The same as binary PLY: smaller, keeps alpha and age.");
      }
      const std::string st = exporter.status();
      if (!st.empty()) ImGui::TextWrapped("%s", st.c_str());
      sessions_panel();
    };
    auto pie_items = [&] {
      std::vector<PieItem> items = sketch_mode ? sketch.pie_items() : shape.pie_items();
      items.push_back({"File...", "Screenshot, video of the last seconds, 3D points; sessions.", {}, export_panel});
      return items;
    };

    auto fps_t0 = Clock::now();
    std::vector<double> work_ms;  // --frame-stats
    int fps_frames = 0, frame = 0;
    float fps = 0.0f;
    bool quit = code != 0;
    while (!quit) {
      const auto frame_start = Clock::now();
      int win_w, win_h, fb_w, fb_h;
      glfwGetWindowSize(window, &win_w, &win_h);
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      events.scale_x = win_w > 0 ? double(fb_w) / win_w : 1.0;
      events.scale_y = win_h > 0 ? double(fb_h) / win_h : 1.0;
      events.frame.events.clear();
      glfwPollEvents();
      FrameInput& in = events.frame;
      in.x = events.x, in.y = events.y, in.fb_w = std::max(fb_w, 1), in.fb_h = std::max(fb_h, 1);
      in.keyboard_taken = ImGui::GetIO().WantTextInput;
      // App-wide keys: Tab switches the mode, P pauses, Escape quits, Ctrl+Z undoes, Ctrl+Shift+Z
      // and Ctrl+Y redo. While the restore prompt is up the scene gets no input.
      bool switch_mode = false, pause = false, undo = false, redo = false;
      const bool pie_was_open = pie.is_open();
      const float ui_x = float(in.x / events.scale_x), ui_y = float(in.y / events.scale_y);
      for (const InputEvent& e : in.events)
        if (e.type == InputEvent::Type::kKey && !e.press && e.code == GLFW_KEY_B) blow_key = false;
      for (const InputEvent& e : in.events)
        if (e.type == InputEvent::Type::kKey && e.press && !in.keyboard_taken && !prompt) {
          const bool ctrl = e.mods & GLFW_MOD_CONTROL, shift = e.mods & GLFW_MOD_SHIFT;
          if (e.code == GLFW_KEY_M && !ctrl) {
            if (pie.is_open()) {
              pie.close();
            } else {
              sketch_mode ? sketch.end_gesture() : shape.end_gesture();  // the menu takes the input
              pie.open(ui_x, ui_y, pie_items());
            }
            continue;
          }
          if (e.code == GLFW_KEY_ESCAPE && pie.is_open()) {
            pie.close();
            continue;
          }
          if (e.code == GLFW_KEY_TAB) switch_mode = true;
          if (e.code == GLFW_KEY_P && !ctrl) pause = true;
          if (e.code == GLFW_KEY_B && !ctrl) blow_key = true;
          if (e.code == GLFW_KEY_S && ctrl) save_session_of(sketch_mode, "session");
          if (e.code == GLFW_KEY_F12 && !shift) want_screenshot = true;
          if (e.code == GLFW_KEY_F12 && shift) want_clip = true;
          if (e.code == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window, GLFW_TRUE);
          if (ctrl && e.code == GLFW_KEY_Z) (shift ? redo : undo) = true;
          if (ctrl && e.code == GLFW_KEY_Y) redo = true;
        }
      // The gamepad ([seed001 §4.1]'s Flystick roles): the first controller GLFW maps.
      input::GamepadActions pa;
      {
        int id = -1;
        for (int j = GLFW_JOYSTICK_1; j <= GLFW_JOYSTICK_LAST && id < 0; ++j)
          if (glfwJoystickIsGamepad(j)) id = j;
        GLFWgamepadstate gs;
        if (id >= 0 && glfwGetGamepadState(id, &gs)) {
          input::GamepadState st;
          for (int b = 0; b < 15; ++b) st.buttons[std::size_t(b)] = gs.buttons[b] == GLFW_PRESS;
          for (int a = 0; a < 6; ++a) st.axes[std::size_t(a)] = gs.axes[a];
          pa = pad.update(st);
          if (!pad_present) pad_name = glfwGetGamepadName(id) ? glfwGetGamepadName(id) : "gamepad";
          pad_present = true;
        } else if (pad_present) {
          pa = pad.release();  // unplugged: a held trigger ends its stroke
          pad_present = false;
        }
      }
      const double now_wall = wall(), dt = std::min(0.1, now_wall - last_frame_wall);
      last_frame_wall = now_wall;
      if (in.x != last_mouse_x || in.y != last_mouse_y) pad_x = in.x, pad_y = in.y;  // the mouse leads
      last_mouse_x = in.x, last_mouse_y = in.y;
      if (!prompt && pa.menu) {
        if (pie.is_open()) {
          pie.close();
        } else {
          sketch_mode ? sketch.end_gesture() : shape.end_gesture();
          pie.open(float(pad_x / events.scale_x), float(pad_y / events.scale_y), pie_items());
        }
      }
      if (pie.is_open()) {
        pie.aim(pa.joystick.x, pa.joystick.y);
        if (pa.pause) pie.pick();  // A chooses while the menu is open
        pa.pause = false;
      }
      if (!prompt && !pie_was_open && !pie.is_open()) {
        if (sketch_mode) {
          sketch.handle(in);
          sketch.gamepad(pa, in, dt, pad_x, pad_y);
        } else {
          shape.handle(in);
          // The gamepad in Shape mode: the right stick moves the fingertip, the right trigger
          // draws (the left button), the left trigger is the left hand's clench (Space).
          FrameInput g;
          g.fb_w = in.fb_w, g.fb_h = in.fb_h;
          auto ev = [&](InputEvent::Type type, int code, bool press) {
            InputEvent e;
            e.type = type, e.code = code, e.press = press, e.x = pad_x, e.y = pad_y;
            g.events.push_back(e);
          };
          if (pa.look.x != 0.0f || pa.look.y != 0.0f) {
            const double speed = 1.5 * in.fb_h * dt;
            pad_x = std::clamp(pad_x + pa.look.x * speed, 0.0, double(in.fb_w - 1));
            pad_y = std::clamp(pad_y - pa.look.y * speed, 0.0, double(in.fb_h - 1));
            ev(InputEvent::Type::kMove, 0, false);
          }
          if (pa.draw_begin) ev(InputEvent::Type::kButton, GLFW_MOUSE_BUTTON_LEFT, true);
          if (pa.draw_end) ev(InputEvent::Type::kButton, GLFW_MOUSE_BUTTON_LEFT, false);
          if (pa.hand_begin) ev(InputEvent::Type::kKey, GLFW_KEY_SPACE, true);
          if (pa.hand_end) ev(InputEvent::Type::kKey, GLFW_KEY_SPACE, false);
          g.x = pad_x, g.y = pad_y;
          if (!g.events.empty()) shape.handle(g);
          if (pa.pause) pause = true;
        }
      }
      if (pa.undo) undo = true;
      pen.poll();
      sketch.set_pen_pressure(pen.pressure());
      {
        std::vector<core::Command> from_hands;
        hands.set_focused(glfwGetWindowAttrib(window, GLFW_FOCUSED) == GLFW_TRUE);
        hands.update(sketch_mode, from_hands);
        if (!prompt)
          for (core::Command& c : from_hands) sketch_mode ? sketch.send_external(std::move(c)) : shape.send_external(std::move(c));
        if (!sketch_mode) shape.set_hand_overlay(hands.overlay());
      }
      // Blowing: the microphone's strength (or B held), sent to the mode on screen.
      if (mic && !mic_failure_shown && mic->status().state == input::audio::MicState::kFailed) {
        std::fprintf(stderr, "flowsculpt-studio: %s\n", mic->status().message.c_str());
        mic_line = "mic: " + mic->status().message;
        mic_failure_shown = true;
      }
      if (!prompt) {
        const float level = std::max(blow_key ? blow_factor : 0.0f, mic ? mic->strength() : 0.0f);
        if (sketch_mode) sketch.blow(level, now_wall);
        else shape.blow(level, in.x, in.y, in.fb_w, in.fb_h, now_wall);
      }
      if (pause) sketch_mode ? sketch.toggle_pause() : shape.toggle_pause();
      // Undo/redo go through the mode's queue, in order with its Commands.
      if (undo) sketch_mode ? sketch.undo() : shape.undo();
      if (redo) sketch_mode ? sketch.redo() : shape.redo();

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      const float panel_w = 330.0f;
      const float scale_x = float(events.scale_x);
      const float ui_w = float(fb_w) / scale_x, ui_h = float(fb_h) / float(events.scale_y);
      ImGui::SetNextWindowPos(ImVec2(0, 0));
      ImGui::SetNextWindowSize(ImVec2(ui_w, 0));
      ImGui::Begin("toolbar", nullptr,
                   ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                       ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
      if (ImGui::Button(sketch_mode ? "Mode: Sketch 3D (Tab)" : "Mode: Shape 2D (Tab)")) switch_mode = true;
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Switch between shaping 2D liquid and sketching 3D fluid.");
      ImGui::SameLine();
      ImGui::BeginDisabled(!(sketch_mode ? sketch.can_undo() : shape.can_undo()));
      if (ImGui::Button("Undo")) sketch_mode ? sketch.undo() : shape.undo();
      if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Undo the last action (Ctrl+Z).");
      ImGui::EndDisabled();
      ImGui::SameLine();
      ImGui::BeginDisabled(!(sketch_mode ? sketch.can_redo() : shape.can_redo()));
      if (ImGui::Button("Redo")) sketch_mode ? sketch.redo() : shape.redo();
      if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("Redo the last undone action (Ctrl+Shift+Z or Ctrl+Y).");
      ImGui::EndDisabled();
      ImGui::SameLine();
      if (ImGui::Button("File")) show_export = !show_export;
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Screenshot, video of the last seconds, 3D points; save and open sessions. M opens the pie menu.");
      ImGui::SameLine();
      if (sketch_mode) sketch.toolbar();
      else shape.toolbar();
      ImGui::Text("%s | UI %.0f fps | gamepad: %s | %s", sketch_mode ? sketch.hud().c_str() : shape.hud().c_str(), fps,
                  pad_present ? pad_name.c_str() : "none", hands.status().c_str());
      if (const std::string st = exporter.status(); !st.empty()) {
        ImGui::SameLine();
        ImGui::TextDisabled("| %s", st.c_str());
      }
      const float bar_h = ImGui::GetWindowHeight();
      ImGui::End();
      ImGui::SetNextWindowPos(ImVec2(ui_w - panel_w, bar_h));
      ImGui::SetNextWindowSize(ImVec2(panel_w, ui_h - bar_h));
      ImGui::Begin(sketch_mode ? "Sketch settings" : "Shape settings", nullptr,
                   ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                       ImGuiWindowFlags_NoSavedSettings);
      if (sketch_mode) sketch.panel();
      else shape.panel();
      blowing_panel();
      ImGui::End();
      if (show_export) {
        ImGui::SetNextWindowPos(ImVec2(ui_w * 0.5f, bar_h + 10.0f), ImGuiCond_Appearing, ImVec2(0.5f, 0.0f));
        if (ImGui::Begin("File", &show_export, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings))
          export_panel();
        ImGui::End();
      }
      pie.draw();
      if (prompt) {
        const char* title = "Restore the session from the last run?";
        if (!ImGui::IsPopupOpen(title)) ImGui::OpenPopup(title);
        ImGui::SetNextWindowPos(ImVec2(ui_w * 0.5f, ui_h * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
        if (ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
          std::string what;
          for (std::size_t k = 0; k < pending.size(); ++k) {
            char one[128];
            std::snprintf(one, sizeof one, "%s%s mode, %zu Commands, t %.1f s", k ? " and " : "",
                          pending_sketch[k] ? "Sketch" : "Shape", pending[k].commands.size(), pending[k].time);
            what += one;
          }
          ImGui::Text("The studio did not exit cleanly. Its autosave (%s) is here.", what.c_str());
          if (ImGui::Button("Restore")) {
            restore_pending();
            shape.set_active(!sketch_mode);
            sketch.set_active(sketch_mode);
            prompt = false;
            ImGui::CloseCurrentPopup();
          }
          ImGui::SameLine();
          if (ImGui::Button("Discard")) {
            pending.clear();
            prompt = false;
            ImGui::CloseCurrentPopup();
          }
          ImGui::EndPopup();
        }
      }
      ImGui::Render();

      if (switch_mode) {
        sketch_mode ? sketch.end_gesture() : shape.end_gesture();  // nothing stays half drawn
        sketch_mode = !sketch_mode;
        shape.set_active(!sketch_mode);
        sketch.set_active(sketch_mode);
      }
      if (sketch_mode) sketch.draw(fb_w, fb_h);
      else shape.draw(fb_w, fb_h);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      if (want_clip) {
        want_clip = false;
        auto frames = clip.frames();
        const double clip_fps = clip.fps();
        exporter.run("MP4", [frames = std::move(frames), clip_fps]() -> core::Result<std::string> {
          auto path = io::save_new(io::xdg_user_dir("VIDEOS", "Videos") / "flowsculpt", "mp4",
                                   [&](const std::string& p) { return io::write_clip(p, frames, clip_fps); });
          if (!path) return path.error();
          return path.value().string() + " (" + std::to_string(frames.size()) + " frames)";
        });
      }
      // The picture without the menus: for the screenshot and the clip of the last seconds.
      if (want_screenshot || clip.due(now_wall)) {
        auto pixels = std::make_shared<const std::vector<std::uint8_t>>(read_back_buffer(fb_w, fb_h));
        if (clip.due(now_wall)) clip.add(fb_w, fb_h, *pixels, now_wall);
        if (want_screenshot) {
          want_screenshot = false;
          exporter.run("PNG", [pixels, fb_w, fb_h]() -> core::Result<std::string> {
            auto path = io::save_new(io::xdg_user_dir("PICTURES", "Pictures") / "flowsculpt", "png",
                                     [&](const std::string& p) { return io::write_png(p, fb_w, fb_h, *pixels); });
            if (!path) return path.error();
            return path.value().string();
          });
        }
      }
      glViewport(0, 0, fb_w, fb_h);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      ++frame;
      if (frame == 10 && !o.ready_file.empty()) {
        if (auto st = core::write_file_atomic(o.ready_file, std::span<const char>{}); !st)
          std::fprintf(stderr, "flowsculpt-studio: --ready-file: %s\n", st.error().message.c_str());
      }
      quit = glfwWindowShouldClose(window) || g_quit_signal || (o.frames > 0 && frame >= o.frames);
      if (quit && !o.screenshot.empty())
        if (auto st = io::write_png(o.screenshot, fb_w, fb_h, read_back_buffer(fb_w, fb_h)); !st)
          code = fail(st.error().message);
      glfwSwapBuffers(window);

      ++fps_frames;
      const auto now = Clock::now();
      if (now - fps_t0 >= std::chrono::seconds(1)) {
        fps = float(fps_frames / std::chrono::duration<double>(now - fps_t0).count());
        fps_t0 = now, fps_frames = 0;
        // Once a UI second: autosave each mode's session when due and changed.
        if (autosave && !prompt) {
          auto save = [&](io::Autosaver& a, auto latest_and_revision) {
            const auto [latest, revision] = latest_and_revision;
            if (!latest) return;
            auto saved = a.maybe_save(wall(), revision, [&] { return *latest; });
            if (!saved) std::fprintf(stderr, "flowsculpt-studio: autosave: %s\n", saved.error().message.c_str());
          };
          save(autosaver, shape.latest_session());
          save(autosaver_sketch, sketch.latest_session());
        }
      }
      // The UI + render thread's own work this frame (input, panels, draw, swap), before
      // the pacing sleep: what --frame-stats reports.
      if (o.frame_stats)
        work_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - frame_start).count());
      // At most 60 UI frames a second where the driver does not wait for the display.
      std::this_thread::sleep_until(frame_start + std::chrono::microseconds(16600));
    }
    if (o.frame_stats && work_ms.size() > 20) {
      // Past the first frames (start-up), and the last 100 on their own: a scene that grows
      // (a played stream) is measured at its final size there.
      auto report = [&](const char* what, std::vector<double> w) {
        std::sort(w.begin(), w.end());
        double sum = 0;
        for (double v : w) sum += v;
        std::printf("flowsculpt-studio: %s: %zu UI frames, UI+render work per frame: mean %.2f ms, "
                    "median %.2f ms, p95 %.2f ms, max %.2f ms\n",
                    what, w.size(), sum / double(w.size()), w[w.size() / 2], w[w.size() * 95 / 100], w.back());
      };
      report("all", {work_ms.begin() + 10, work_ms.end()});
      if (work_ms.size() > 120) report("last 100", {work_ms.end() - 100, work_ms.end()});
      std::printf("flowsculpt-studio: at exit: %s\n", sketch_mode ? sketch.hud().c_str() : shape.hud().c_str());
    }
    shape.stop();
    sketch.stop();
    if (!o.save_session.empty()) {
      if (auto st = io::save_session(o.save_session, shape.session()); !st) code = fail(st.error().message);
      if (auto st = io::save_session(sketch_session_path(o.save_session), sketch.session()); !st)
        code = fail(st.error().message);
    }
    if (!o.state_hash_file.empty()) {
      char text[96];
      const int n = std::snprintf(text, sizeof text, "shape %016llx\nsketch %016llx\n",
                                  static_cast<unsigned long long>(shape.state_hash()),
                                  static_cast<unsigned long long>(sketch.state_hash()));
      if (auto st = core::write_file_atomic(o.state_hash_file, std::span<const char>(text, std::size_t(n))); !st)
        code = fail(st.error().message);
    }
    if (autosave) autosaver.finish(), autosaver_sketch.finish();
  }  // the renderers release their GL objects while the context is current
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}

}  // namespace flowsculpt::studio
