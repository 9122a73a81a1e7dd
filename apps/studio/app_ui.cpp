// The studio's menus (toolbar, settings panel, File window, pie menu, restore question) and
// what they ask for: screenshots and clips, saving and opening sessions.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "app.hpp"
#include "controls.hpp"
#include "io/command_stream.hpp"
#include "io/png.hpp"

namespace flowsculpt::studio {

namespace fs = std::filesystem;

void App::draw_ui(Actions& act) {
  window_.begin_ui();
  const double fb_w = window_.fb_w(), fb_h = window_.fb_h();
  if (preview_ && !modes_.prompt) {  // the picture only
    modes_.shape.set_canvas({0, 0, fb_w, fb_h});
    ImGui::Render();
    return;
  }
  const float panel_w = show_panel_ ? 330.0f * window_.ui_scale() : 0.0f;  // HiDPI: as wide in the eye
  const float scale_x = float(window_.scale_x()), scale_y = float(window_.scale_y());
  const float ui_w = float(fb_w) / scale_x, ui_h = float(fb_h) / scale_y;
  const float bar_h = toolbar(act, ui_w);
  // The 2D picture is framed in what the toolbar and the panel leave free.
  modes_.shape.set_canvas({0, bar_h * scale_y, fb_w - panel_w * scale_x, fb_h - bar_h * scale_y});
  if (show_panel_) {
    ImGui::SetNextWindowPos(ImVec2(ui_w - panel_w, bar_h));
    ImGui::SetNextWindowSize(ImVec2(panel_w, ui_h - bar_h));
    ImGui::Begin(modes_.sketch_mode ? "Sketch settings" : "Shape settings", nullptr,
                 ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoSavedSettings);
    modes_.panel();
    blowing_panel();
    ImGui::End();
  }
  if (show_file_) {
    ImGui::SetNextWindowPos(ImVec2(ui_w * 0.5f, bar_h + 10.0f), ImGuiCond_Appearing, ImVec2(0.5f, 0.0f));
    if (ImGui::Begin("File", &show_file_, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings))
      file_panel();
    ImGui::End();
  }
  if (show_help_) help_overlay(show_help_, ui_w, ui_h);
  pie_.draw();
  if (modes_.prompt) restore_prompt(ui_w, ui_h);
  ImGui::Render();
}

/// The bar along the top: the mode, undo and redo, File, the mode's own tools, and the status
/// line. Returns its height [UI px].
float App::toolbar(Actions& act, float ui_w) {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(ui_w, 0));
  ImGui::Begin("toolbar", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
  if (ImGui::Button(modes_.sketch_mode ? "Mode: Sketch 3D (Tab)" : "Mode: Shape 2D (Tab)")) act.switch_mode = true;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Switch between shaping 2D liquid and sketching 3D fluid.");
  ImGui::SameLine();
  ImGui::BeginDisabled(!modes_.can_undo());
  if (ImGui::Button("Undo")) modes_.undo();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Undo the last action (Ctrl+Z).");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!modes_.can_redo());
  if (ImGui::Button("Redo")) modes_.redo();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Redo the last undone action (Ctrl+Shift+Z or Ctrl+Y).");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Preview (V)")) toggle_preview();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Only the picture: no menus, panels or tools; V or Escape brings them back.");
  ImGui::SameLine();
  if (ImGui::Button("File")) show_file_ = !show_file_;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Screenshot, video of the last seconds, 3D points; save and open sessions. M opens the pie menu.");
  ImGui::SameLine();
  modes_.toolbar();
  // The status line, after the help and the panel's switches.
  if (ImGui::SmallButton("Help (F1)")) show_help_ = !show_help_;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Every key, mouse and gamepad control.");
  ImGui::SameLine();
  if (ImGui::SmallButton(show_panel_ ? "Hide panel (N)" : "Show panel (N)")) show_panel_ = !show_panel_;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Show or hide the settings panel; hidden, the picture takes its place.");
  ImGui::SameLine();
  // The gamepad only when one is there: the line must fit 1280 px.
  ImGui::Text("%s | UI %.0f fps%s%s | %s", modes_.hud().c_str(), fps_,
              gamepad_.present ? " | gamepad: " : "", gamepad_.present ? gamepad_.name.c_str() : "",
              hands_.status().c_str());
  if (const std::string st = exporter_.status(); !st.empty()) {
    ImGui::SameLine();
    ImGui::TextDisabled("| %s", st.c_str());
  }
  const float bar_h = ImGui::GetWindowHeight();
  ImGui::End();
  return bar_h;
}

void App::blowing_panel() {
  ImGui::Separator();
  ImGui::TextUnformatted("Blowing");
  ImGui::TextWrapped("%s", blowing_.mic_line.c_str());
  ImGui::TextDisabled("%s", pen_.status().c_str());
  const auto& mic = blowing_.mic;
  const float level = mic ? mic->strength() : 0.0f;
  ImGui::ProgressBar(std::min(1.0f, level), ImVec2(-1, 0), level > 0 ? "blowing" : "quiet");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("How hard you are blowing into the microphone now.");
  if (ImGui::SliderFloat("mic strength", &blowing_.blow_factor, 0.0f, 4.0f, "%.2f") && mic)
    mic->set_strength_factor(blowing_.blow_factor);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("How much a breath pushes: more for a quiet microphone. Hold B to blow without one.");
}

/// The File window (also the pie menu's "File..." slice): exports and sessions.
void App::file_panel() {
  if (ImGui::Button("Screenshot (F12)")) want_screenshot_ = true;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Save the picture, without the menus, to Pictures/flowsculpt.");
  ImGui::BeginDisabled(clip_.seconds() <= 0);
  char label[64];
  std::snprintf(label, sizeof label, "MP4 of the last %.0f s", clip_.seconds());
  if (ImGui::Button(label)) want_clip_ = true;
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Save what the window showed in the last seconds as a video, to Videos/flowsculpt (Shift+F12).");
  ImGui::EndDisabled();
  if (modes_.sketch_mode) {
    if (ImGui::Button("Points as OBJ")) modes_.sketch.export_points(false, exporter_);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The sketch as a point cloud for Blender & co., to Documents/flowsculpt.");
    ImGui::SameLine();
    if (ImGui::Button("Points as PLY")) modes_.sketch.export_points(true, exporter_);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The same as binary PLY: smaller, keeps alpha and age.");
  }
  const std::string st = exporter_.status();
  if (!st.empty()) ImGui::TextWrapped("%s", st.c_str());
  sessions_panel();
}

void App::sessions_panel() {
  ImGui::Separator();
  if (ImGui::Button("Save session (Ctrl+S)")) save_session_of(modes_.sketch_mode, "session");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Everything you did in this mode, to Documents/flowsculpt; open it again below.");
  SessionFiles& f = sessions_;
  if (wall() - f.recent_at > 2.0) {
    f.recent.clear();
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(f.dir, ec))
      if (e.path().extension() == ".jsonl") f.recent.push_back(e.path());
    std::sort(f.recent.begin(), f.recent.end(), [](const fs::path& a, const fs::path& b) { return a.filename() > b.filename(); });
    if (f.recent.size() > 8) f.recent.resize(8);
    f.recent_at = wall();
  }
  if (!f.recent.empty()) ImGui::TextDisabled("open a session (replaces the work, which is saved first):");
  for (const fs::path& p : f.recent)
    if (ImGui::SmallButton(p.filename().string().c_str())) open_session_file(p);
  if (!f.line.empty()) ImGui::TextWrapped("%s", f.line.c_str());
}

/// The session of one mode, copied on its sim thread, to a new file in Documents/flowsculpt
/// (on the exporter's thread).
void App::save_session_of(bool sketch_side, const std::string& what) {
  auto job = [&exporter = exporter_, sessions_dir = sessions_.dir, what](session::Session s) {
    exporter.run(what, [s = std::move(s), sessions_dir]() -> core::Result<std::string> {
      auto path = io::save_new(sessions_dir, "jsonl", [&](const std::string& p) { return io::save_session(p, s); });
      if (!path) return path.error();
      return path.value().string() + " (" + std::to_string(s.commands.size()) + " Commands)";
    });
  };
  if (sketch_side) modes_.sketch.with_session(job);
  else modes_.shape.with_session(job);
  sessions_.recent_at = -1e9;  // list it
}

void App::open_session_file(const fs::path& path) {
  auto loaded = io::load_session(path.string());
  if (!loaded) {
    sessions_.line = loaded.error().message;
    return;
  }
  session::Session s = std::move(loaded).value();
  const SessionOf of = modes_.owner(s);
  if (of == SessionOf::kOtherScene) {
    sessions_.line = path.filename().string() + " is for the scene " + s.scene_path +
                     ": start the studio with --open-session " + path.string();
    return;
  }
  const bool for_sketch = of == SessionOf::kSketch;
  // The work it replaces is kept: saved first, like any session.
  save_session_of(for_sketch, "the work before opening");
  if (for_sketch) modes_.sketch.open(std::move(s));
  else modes_.shape.open(std::move(s));
  if (for_sketch != modes_.sketch_mode) {
    modes_.sketch_mode = for_sketch;
    modes_.activate();
  }
  sessions_.line = "opened " + path.filename().string();
}

/// "Restore the session from the last run?" while a crashed run's sessions wait.
void App::restore_prompt(float ui_w, float ui_h) {
  const char* title = "Restore the session from the last run?";
  if (!ImGui::IsPopupOpen(title)) ImGui::OpenPopup(title);
  ImGui::SetNextWindowPos(ImVec2(ui_w * 0.5f, ui_h * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings))
    return;
  std::string what;
  for (std::size_t k = 0; k < modes_.pending.size(); ++k) {
    char one[128];
    std::snprintf(one, sizeof one, "%s%s mode, %zu Commands, t %.1f s", k ? " and " : "",
                  modes_.pending_sketch[k] ? "Sketch" : "Shape", modes_.pending[k].commands.size(), modes_.pending[k].time);
    what += one;
  }
  ImGui::Text("The studio did not exit cleanly. Its autosave (%s) is here.", what.c_str());
  if (ImGui::Button("Restore")) {
    modes_.restore_pending();
    modes_.activate();
    modes_.prompt = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Discard")) {
    modes_.pending.clear();
    modes_.prompt = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

std::vector<PieItem> App::pie_items() {
  std::vector<PieItem> items = modes_.pie_items();
  items.push_back({"File...", "Screenshot, video of the last seconds, 3D points; sessions.", {}, [this] { file_panel(); }});
  return items;
}

/// What the File window and the keys asked for this frame, from the picture just drawn (the
/// menus are not on it yet): the MP4 of the last seconds, the screenshot; and the clip's frame.
void App::export_requests(double now_wall) {
  const int fb_w = window_.fb_w(), fb_h = window_.fb_h();
  if (want_clip_) {
    want_clip_ = false;
    auto frames = clip_.frames();
    const double clip_fps = clip_.fps();
    exporter_.run("MP4", [frames = std::move(frames), clip_fps]() -> core::Result<std::string> {
      auto path = io::save_new(io::xdg_user_dir("VIDEOS", "Videos") / "flowsculpt", "mp4",
                               [&](const std::string& p) { return io::write_clip(p, frames, clip_fps); });
      if (!path) return path.error();
      return path.value().string() + " (" + std::to_string(frames.size()) + " frames)";
    });
  }
  // The picture without the menus: for the screenshot and the clip of the last seconds.
  if (want_screenshot_ || clip_.due(now_wall)) {
    auto pixels = std::make_shared<const std::vector<std::uint8_t>>(read_back_buffer(fb_w, fb_h));
    if (clip_.due(now_wall)) clip_.add(fb_w, fb_h, *pixels, now_wall);
    if (want_screenshot_) {
      want_screenshot_ = false;
      exporter_.run("PNG", [pixels, fb_w, fb_h]() -> core::Result<std::string> {
        auto path = io::save_new(io::xdg_user_dir("PICTURES", "Pictures") / "flowsculpt", "png",
                                 [&](const std::string& p) { return io::write_png(p, fb_w, fb_h, *pixels); });
        if (!path) return path.error();
        return path.value().string();
      });
    }
  }
}

}  // namespace flowsculpt::studio
