// Sketch mode: pointer, wheel and keys → seed 001 Commands; camera, panel and 3D drawing.
#include "session/commands.hpp"
#include "sketch_mode.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "export.hpp"
#include "param_panel.hpp"
#include "ui_tip.hpp"
#include "io/point_export.hpp"
#include "io/preset_json.hpp"

namespace flowsculpt::studio {

namespace fs = std::filesystem;
using core::Command;
using core::CommandKind;
using core::Vec3;

namespace {
constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;
Vec3 add(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 mul(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
float dot3(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
void tip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace

core::Status SketchModel::apply(const Command& c) {
  core::Status st = history_.record(c);
  if (st && c.kind == CommandKind::kFreeze) frozen_ = c.on;
  return st;
}

void SketchModel::refresh_frozen() {
  frozen_ = false;
  for (const Command& c : history_.commands())
    if (c.kind == CommandKind::kFreeze) frozen_ = c.on;
}

core::Status SketchModel::undo() {
  core::Status st = history_.undo();
  refresh_frozen();
  return st;
}

core::Status SketchModel::redo() {
  core::Status st = history_.redo();
  refresh_frozen();
  return st;
}

std::size_t SketchModel::open(const session::Session& s) {
  const std::size_t refused = history_.open(s);
  refresh_frozen();
  return refused;
}

std::size_t SketchModel::replay(const session::Session& s) {
  const std::size_t refused = history_.replay(s);
  refresh_frozen();
  return refused;
}

session::Session SketchMode::session() const {
  if (const SketchModel* m = runner_.model()) return m->session();
  session::Session s;
  s.scene_path = scene_path();
  return s;
}

void SketchModel::publish(SketchFrame& f) const {
  const core::ParticleView3D v = sketch_.view();
  f.x.assign(v.x, v.x + v.count);
  f.y.assign(v.y, v.y + v.count);
  f.z.assign(v.z, v.z + v.count);
  f.rgba.assign(v.rgba, v.rgba + v.count);
  if (v.flags) f.flags.assign(v.flags, v.flags + v.count);
  else f.flags.assign(v.count, 0xff);
  f.active_mask = v.active_mask;
  f.active = sketch_.engine().active_count();
  f.tools = sketch_.tools();
  f.sources = sketch_.sources();
  f.settings = sketch_.settings();
  f.paused = sketch_.engine().paused();
  f.frozen = frozen_;
}

SketchMode::SketchMode(io::SketchSceneFile file, std::vector<std::string> preset_dirs)
    : file_(std::move(file)),
      preset_dirs_(std::move(preset_dirs)),
      runner_([f = file_, dirs = preset_dirs_, path = file_.path.empty() ? std::string(kDefaultSketchScene) : file_.path]() -> core::Result<std::unique_ptr<SketchModel>> {
        auto created = io::create_sketch(f, io::preset_loader(dirs));
        if (!created) return created.error();
        return std::make_unique<SketchModel>(std::move(created).value(), path);
      }) {
  camera_ = render::camera_for(file_.view);
  style_ = render::style_for(file_.view, file_.volume);
  if (!preset_dirs_.empty()) preset_names_ = list_presets(preset_dirs_.front());
  preset_loader_ = io::preset_loader(preset_dirs_);
}

std::vector<std::string> SketchMode::list_presets(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

void SketchMode::set_user_preset_dir(std::string dir) {
  user_preset_dir_ = std::move(dir);
  user_preset_names_ = list_presets(user_preset_dir_);
}

void SketchMode::save_preset_ui() {
  ImGui::SetNextItemWidth(140);
  ImGui::InputText("name##preset", save_name_, sizeof save_name_);
  tip("A name for the current brush, fluid and tool settings: small letters, digits, - and _.");
  ImGui::SetNextItemWidth(220);
  ImGui::InputText("description##preset", save_description_, sizeof save_description_);
  tip("One line shown with the preset.");
  ImGui::BeginDisabled(user_preset_dir_.empty());
  if (ImGui::Button("Save preset")) {
    const std::string name = save_name_;
    const bool shipped = std::find(preset_names_.begin(), preset_names_.end(), name) != preset_names_.end();
    sketch3d::Preset p = runner_.front().frame.settings;
    p.description = save_description_;
    if (auto st = session::validate_command({.kind = CommandKind::kPreset, .name = name}); !st) {
      save_status_ = st.error().message;
    } else if (shipped) {
      save_status_ = "\"" + name + "\" is a shipped preset: choose another name";
    } else if (auto valid = sketch3d::validate(p); !valid) {
      save_status_ = valid.error().message;
    } else {
      std::error_code ec;
      fs::create_directories(user_preset_dir_, ec);
      const std::string path = (fs::path(user_preset_dir_) / (name + ".json")).string();
      const bool existed = fs::exists(path, ec);
      if (auto saved = io::save_preset(path, p); !saved) save_status_ = saved.error().message;
      else save_status_ = (existed ? "updated " : "saved ") + path;
      user_preset_names_ = list_presets(user_preset_dir_);
    }
  }
  ImGui::EndDisabled();
  if (!save_status_.empty()) ImGui::TextWrapped("%s", save_status_.c_str());
}

void SketchMode::send(Command c) {
  if (c.kind == CommandKind::kBrushBegin) palette_.used(runner_.front().frame.settings.brush.color);
  c.t = runner_.front().info.time;
  runner_.push(std::move(c));
}

void SketchMode::pointer_ray(double px, double py, int fb_w, int fb_h, Vec3& dir, Vec3& tip_out) const {
  const float aspect = float(fb_w) / float(fb_h);
  const float ty = std::tan(camera_.fov_y * 0.5f);
  const float nx = float(2.0 * px / fb_w - 1.0), ny = float(1.0 - 2.0 * py / fb_h);
  Vec3 d = add(camera_.forward(), add(mul(camera_.right(), nx * ty * aspect), mul(camera_.up(), ny * ty)));
  d = mul(d, 1.0f / std::sqrt(dot3(d, d)));
  // The brush plane faces the camera at the target's depth plus depth_.
  const float along = std::max(camera_.near_clip * 2.0f, camera_.distance + depth_);
  tip_out = add(camera_.eye(), mul(d, along / dot3(d, camera_.forward())));
  dir = d;
}

void SketchMode::toggle_pause() { send({.kind = CommandKind::kPause, .on = !paused()}); }

void SketchMode::set_preview(bool on) {
  if (on && !preview_) {  // whatever was held ends: a stroke, the eraser, the hand
    end_gesture();
    if (erasing_) send({.kind = CommandKind::kErase, .on = false, .position = tip_});
    if (hand_) send_hands(false);
    if (recoloring_) recolor_at_tip(false);
    erasing_ = eraser_toggled_ = hand_ = both_hands_ = recolor_toggled_ = false;
  }
  preview_ = on;
}

void SketchMode::handle(const FrameInput& in) {
  runner_.acquire();
  using T = InputEvent::Type;
  for (const InputEvent& e : in.events) {
    pointer_ray(e.x, e.y, in.fb_w, in.fb_h, dir_, tip_);
    if (preview_ && ((e.type == T::kButton && e.code == GLFW_MOUSE_BUTTON_LEFT) || e.type == T::kKey))
      continue;  // preview: the camera only
    if (e.type == T::kButton) {
      if (e.press && e.over_ui) continue;
      if (e.code == GLFW_MOUSE_BUTTON_LEFT) {
        if (e.press) {
          brushing_ = true;
          send(brush(CommandKind::kBrushBegin));
        } else if (brushing_) {
          send(brush(CommandKind::kBrushExtend));
          send({.kind = CommandKind::kBrushEnd});
          brushing_ = false;
        }
      } else if (e.code == GLFW_MOUSE_BUTTON_RIGHT) {
        orbiting_ = e.press;
      } else if (e.code == GLFW_MOUSE_BUTTON_MIDDLE) {
        panning_ = e.press;
      }
      drag_x_ = e.x, drag_y_ = e.y;
    } else if (e.type == T::kMove) {
      const float dx = float(e.x - drag_x_), dy = float(e.y - drag_y_);
      if (orbiting_) camera_.orbit_pixels(dx, dy);
      if (panning_) camera_.pan_pixels(dx, dy, in.fb_h);
      drag_x_ = e.x, drag_y_ = e.y;
      if (orbiting_ || panning_) pointer_ray(e.x, e.y, in.fb_w, in.fb_h, dir_, tip_);
      if (brushing_) send(brush(CommandKind::kBrushExtend));
    } else if (e.type == T::kScroll && !e.over_ui) {
      if (e.mods & GLFW_MOD_CONTROL) depth_ -= float(e.scroll) * 0.05f;  // away from the viewer
      else camera_.zoom_wheel(float(e.scroll));
      pointer_ray(e.x, e.y, in.fb_w, in.fb_h, dir_, tip_);
    } else if (e.type == T::kKey && !in.keyboard_taken && !colour_key(e)) {
      if (e.code == GLFW_KEY_F && e.press)
        send({.kind = CommandKind::kFreeze, .on = !runner_.front().frame.frozen});
      else if (e.code == GLFW_KEY_E) {
        erasing_ = e.press;
        send({.kind = CommandKind::kErase, .on = e.press, .position = tip_});
      } else if (e.code == GLFW_KEY_H) {
        if (e.press) both_hands_ = e.mods & GLFW_MOD_SHIFT;  // Shift+H: both hands
        hand_ = e.press;
        send_hands(e.press);
        if (!e.press) both_hands_ = false;
      } else if (symmetry_.key(e)) {
        send(symmetry_.command());
      }
    }
    // The eraser and the hand sphere follow the cursor while their key is held.
    if (e.type == T::kMove || e.type == T::kScroll) {
      if (erasing_) send({.kind = CommandKind::kErase, .on = true, .position = tip_});
      if (hand_) send_hands(true);
      if (recoloring_) recolor_at_tip(true);
    }
  }
}

void SketchMode::draw(int fb_w, int fb_h) {
  const SketchFrame& f = runner_.front().frame;
  // [seed001 §4.6]: light gray (or the scene's gradient or image), dark gray in pause mode.
  style_.background = f.paused ? render::BillboardStyle::kBackgroundPaused : file_.view.background;
  style_.backdrop = f.paused ? core::Backdrop{} : file_.view.backdrop;
  const core::ParticleView3D view{std::uint32_t(f.x.size()), f.x.data(), f.y.data(), f.z.data(),
                                  f.rgba.data(), f.flags.data(), f.active_mask};
  (void)renderer_.draw(view, camera_, style_, fb_w, fb_h);  // a failure shows the background
  if (preview_) return;  // only the picture
  std::vector<render::ToolSphere> spheres;
  const sketch3d::ToolState& t = f.tools;
  using Look = render::ToolSphere::Look;
  for (std::size_t i = 0; i < core::kMaxHands; ++i)
    if (t.hand[i] && hand_look_ != kHidden)
      spheres.push_back({t.hand_at[i], t.hand_radius, render::ToolSphere::kHandColor,
                         hand_look_ == kSolid ? Look::kSolid : Look::kOutline});
  if (t.eraser && eraser_look_ != kHidden)
    spheres.push_back({t.eraser_at, t.eraser_radius, render::ToolSphere::kEraserColor,
                       eraser_look_ == kSolid ? Look::kSolid : Look::kOutline});
  if (t.recolor) spheres.push_back({t.recolor_at, t.recolor_radius, f.settings.brush.color, Look::kOutline});
  // The 3D cursor at the brush tip, in the brush colour; brighter while emitting.
  core::Rgba8 c = f.settings.brush.color;
  c.a = brushing_ ? 230 : 120;
  spheres.push_back({tip_, std::max(0.5f * f.settings.brush.size, 0.015f), c});
  std::vector<render::ToolCone> cones;
  if (t.blow > 0.0f) {
    render::ToolCone cone;
    cone.apex = t.blow_apex, cone.axis = t.blow_axis, cone.height = t.blow_range;
    cones.push_back(cone);
  }
  renderer_.draw_tools(spheres, cones, camera_, fb_w, fb_h);
}

void SketchMode::toolbar() {
  const SketchFrame& f = runner_.front().frame;
  auto button = [&](const char* label, bool on, const char* text) {
    if (on) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.85f, 0.45f, 0.1f, 1.0f));
    const bool clicked = ImGui::Button(label);
    if (on) ImGui::PopStyleColor();
    tip(text);
    return clicked;
  };
  if (button("Freeze (F)", f.frozen, "Stop everything drawn so far; hand and blowing wake it."))
    send({.kind = CommandKind::kFreeze, .on = !f.frozen});
  ImGui::SameLine();
  if (button("Pause (P)", f.paused, "Stop the motion; you can still draw and erase."))
    toggle_pause();
  ImGui::SameLine();
  ImGui::TextDisabled("E: eraser  H: hand (Shift: both)  X/K: symmetry  right-drag: orbit  wheel: zoom  F1: all");
  symmetry_guides();
}

Vec3 SketchMode::mirrored(Vec3 p) const {
  // Across the vertical plane through the view's centre: the second hand moves as the first's
  // mirror image on the screen.
  const Vec3 r = camera_.right();
  return p - r * (2.0f * core::dot(p - camera_.target, r));
}

void SketchMode::send_hands(bool on) {
  send({.kind = CommandKind::kHand, .on = on, .position = tip_});
  if (both_hands_) send({.kind = CommandKind::kHand, .on = on, .position = mirrored(tip_), .hand = 1});
}

void SketchMode::symmetry_guides() const {
  // Over the scene, under the panels: the mirror planes' outlines, the axis and the spokes.
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  for (const auto& [a, b] : symmetry_.guide_segments(file_.volume)) {
    const auto pa = camera_.project(a, size.x / size.y), pb = camera_.project(b, size.x / size.y);
    if (!pa || !pb) continue;
    dl->AddLine(ImVec2((pa->x + 1) * 0.5f * size.x, (1 - pa->y) * 0.5f * size.y),
                ImVec2((pb->x + 1) * 0.5f * size.x, (1 - pb->y) * 0.5f * size.y),
                IM_COL32(80, 160, 255, 170), 1.5f);
  }
}

void SketchMode::send_color() {
  static const char* kChannels[] = {"brush_color_r", "brush_color_g", "brush_color_b"};
  for (int k = 0; k < 3; ++k) send({.kind = CommandKind::kSetParam, .value = ui_color_[k], .name = kChannels[k]});
}

void SketchMode::preset_buttons() {
  int n = 0;
  for (const std::string& name : preset_names_) {
    if (n++ % 3) ImGui::SameLine();
    if (ImGui::Button(name.c_str())) send({.kind = CommandKind::kPreset, .name = name});
    preset_tip(name, "Load this preset's brush, fluid and tool settings.");
  }
  if (!user_preset_names_.empty()) ImGui::TextDisabled("yours");
  n = 0;
  for (const std::string& name : user_preset_names_) {
    if (std::find(preset_names_.begin(), preset_names_.end(), name) != preset_names_.end()) continue;
    if (n++ % 3) ImGui::SameLine();
    if (ImGui::Button((name + "##user").c_str())) send({.kind = CommandKind::kPreset, .name = name});
    preset_tip(name, "One of your presets: load its settings.");
  }
  save_preset_ui();
}

void SketchMode::preset_tip(const std::string& name, const char* what) {
  item_tip(what, [&] {
    const std::string description = tip_preview_.preset(name, preset_loader_, style_);
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 32.0f);
    if (!description.empty()) ImGui::TextUnformatted(description.c_str());
    ImGui::PopTextWrapPos();
  });
}

void SketchMode::panel() {
  const SketchFrame& f = runner_.front().frame;
  if (!ImGui::IsAnyItemActive()) {
    ui_settings_ = f.settings;
    const core::Rgba8 c = f.settings.brush.color;
    ui_color_[0] = c.r / 255.0f, ui_color_[1] = c.g / 255.0f, ui_color_[2] = c.b / 255.0f;
  }
  // Widgets with their label on the right keep room for it (none is cut off at 1280x720).
  ImGui::PushItemWidth(ImGui::GetContentRegionAvail().x * 0.55f);
  ImGui::TextUnformatted("Presets");
  preset_buttons();
  if (ImGui::ColorEdit3("brush colour", ui_color_)) send_color();
  tip("The colour new strokes are painted in.");
  colour_panel();
  if (ImGui::Button("Modulation matrix (G)")) show_modulation_ = !show_modulation_;
  tip("Bind the joystick, stroke speed, pen pressure, blowing or music to brush size, density, "
      "colour, spray and blow strength.");
  modulation_window();
  param_sliders({});
  tool_looks();
  if (symmetry_.panel()) send(symmetry_.command());
  look_panel();
  ImGui::PopItemWidth();
  if (!runner_.front().info.last_refusal.empty())
    ImGui::TextWrapped("last refused: %s", runner_.front().info.last_refusal.c_str());
  const std::string failure = runner_.failure();
  if (!failure.empty()) ImGui::TextWrapped("engine: %s", failure.c_str());
}

void SketchMode::param_sliders(std::string_view section) {
  // The rows of the sketch's table (sketch3d::float_params()) in `section`, grouped; a change
  // is a "set" Command.
  std::vector<PanelRow> rows;
  std::vector<const sketch3d::FloatParam*> of_row;
  for (const sketch3d::FloatParam& p : sketch3d::float_params()) {
    if (!section.empty() && p.section != section) continue;
    rows.push_back({&p, p.get(ui_settings_)});
    of_row.push_back(&p);
  }
  const RowPicture picture = [&](std::size_t k) { tip_preview_.setting(*of_row[k], ui_settings_, style_); };
  if (const int k = param_panel(rows, picture); k >= 0) {
    const sketch3d::FloatParam& p = *of_row[std::size_t(k)];
    p.set(ui_settings_, rows[std::size_t(k)].value);
    send({.kind = CommandKind::kSetParam, .value = rows[std::size_t(k)].value, .name = std::string(p.name)});
  }
}

void SketchMode::tool_looks() {
  static const char* kLooks[] = {"outline", "solid", "hidden"};
  ImGui::Combo("hand sphere", &hand_look_, kLooks, 3);
  tip("How the hand's reach is shown: a see-through outline, a solid ball, or not at all.");
  ImGui::Combo("eraser sphere", &eraser_look_, kLooks, 3);
  tip("How the eraser (red) is shown: a see-through outline, a solid ball, or not at all.");
}

void SketchMode::look_panel() {
  ImGui::Separator();
  ImGui::TextUnformatted("Look (V: preview)");
  static const char* kStyles[] = {"glow", "paint", "lit"};
  int style = int(style_.look);
  if (ImGui::Combo("style", &style, kStyles, 3)) style_.look = core::SketchStyle(style);
  tip("glow: particles give light (the paper's look); paint: they are pigment; lit: shaded "
      "balls, near strokes hide far ones.");
  ImGui::SliderFloat("exposure", &style_.exposure, 0.02f, 5.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
  tip("glow: how bright the light is; paint: how quickly pigment covers; lit: the light (0.5 as designed).");
  ImGui::SliderFloat("fog", &style_.fog.density, 0.0f, 3.0f, "%.2f");
  tip("Far particles fade into the background: how quickly, per metre (0: no fog).");
  ImGui::Checkbox("floor", &style_.ground.on);
  tip("A grid on the floor of the volume and the sketch's soft shadow on it.");
}

Command SketchMode::brush(CommandKind kind) const {
  return {.kind = kind, .position = tip_, .direction = dir_, .joystick = joystick_,
          .pressure = std::max(pressure_, pen_pressure_), .audio = audio_};
}

void SketchMode::toggle_eraser() {
  eraser_toggled_ = !eraser_toggled_;
  erasing_ = eraser_toggled_;
  send({.kind = CommandKind::kErase, .on = erasing_, .position = tip_});
}

void SketchMode::gamepad(const input::GamepadActions& a, const FrameInput& in, double dt, double& px, double& py) {
  runner_.acquire();
  if (preview_) return;  // preview: the picture only
  joystick_ = a.joystick;
  if (a.drawing || a.draw_end) pressure_ = a.pressure;
  // The right stick moves the pointer (1.5 screen heights a second at full tilt); the bumpers
  // would be the Flystick's 6DOF, which a gamepad does not have.
  const double speed = 1.5 * in.fb_h * dt;
  if (a.look.x != 0.0f || a.look.y != 0.0f) {
    px = std::clamp(px + a.look.x * speed, 0.0, double(in.fb_w - 1));
    py = std::clamp(py - a.look.y * speed, 0.0, double(in.fb_h - 1));
  }
  if (a.depth_step != 0) depth_ -= float(a.depth_step) * 0.05f;
  pointer_ray(px, py, in.fb_w, in.fb_h, dir_, tip_);
  if (a.draw_begin && !brushing_) {
    brushing_ = true;
    send(brush(CommandKind::kBrushBegin));
  } else if (a.drawing && brushing_) {
    send(brush(CommandKind::kBrushExtend));
  }
  if (a.draw_end && brushing_) {
    send(brush(CommandKind::kBrushExtend));
    send({.kind = CommandKind::kBrushEnd});
    brushing_ = false;
    pressure_ = 0.0f;
  }
  if (a.hand_begin || (a.hand && !a.hand_begin)) {
    hand_ = true;
    send({.kind = CommandKind::kHand, .on = true, .position = tip_});
  }
  if (a.hand_end) {
    hand_ = false;
    send({.kind = CommandKind::kHand, .on = false, .position = tip_});
  }
  if (a.freeze) send({.kind = CommandKind::kFreeze, .on = !runner_.front().frame.frozen});
  if (a.eraser) toggle_eraser();
  else if (erasing_ && (a.look.x != 0.0f || a.look.y != 0.0f)) send({.kind = CommandKind::kErase, .on = true, .position = tip_});
  if (a.pause) toggle_pause();
}

void SketchMode::export_points(bool ply, Exporter& exporter) {
  Exporter* ex = &exporter;
  runner_.push_task([ply, ex](const SketchModel& m) {
    auto copy = std::make_shared<const sketch3d::Particles>(m.sketch().engine().particles());
    ex->run(ply ? "PLY" : "OBJ", [copy, ply]() -> core::Result<std::string> {
      auto path = io::save_new(io::xdg_user_dir("DOCUMENTS", "Documents") / "flowsculpt", ply ? "ply" : "obj",
                               [&](const std::string& p) { return ply ? io::export_ply(p, *copy) : io::export_obj(p, *copy); });
      if (!path) return path.error();
      return path.value().string() + " (" + std::to_string(io::count_active(*copy)) + " particles)";
    });
  });
}

void SketchMode::blow(float level, double wall_time) {
  // The cone's apex at the viewer, its axis the view direction: the user blows into the screen.
  const Vec3 apex = camera_.eye(), axis = camera_.forward();
  if (level <= 0.0f) {
    if (blow_sent_ > 0.0f) send({.kind = CommandKind::kBlow, .value = 0.0f, .position = apex, .direction = axis});
    blow_sent_ = 0.0f;
    return;
  }
  const bool moved = !(apex == blow_apex_) || !(axis == blow_axis_);
  // The modulation sources go with it, so a blow strength bound to them follows them live.
  const Command sources = brush(CommandKind::kBlow);
  const bool sources_moved = !(sources.joystick == blow_sources_.joystick) ||
                             sources.pressure != blow_sources_.pressure || sources.audio != blow_sources_.audio;
  if (wall_time - blow_sent_at_ < 0.05 || (std::abs(level - blow_sent_) < 0.02f && !moved && !sources_moved)) return;
  send({.kind = CommandKind::kBlow, .value = level, .position = apex, .direction = axis, .joystick = sources.joystick,
        .pressure = sources.pressure, .audio = sources.audio});
  blow_sources_ = sources;
  blow_sent_ = level, blow_sent_at_ = wall_time, blow_apex_ = apex, blow_axis_ = axis;
}

std::vector<PieItem> SketchMode::pie_items() {
  std::vector<PieItem> items;
  items.push_back({"Brush...", "Brush size, colour, density, spray speed and viscosity.", {}, [this] {
                     if (ImGui::ColorEdit3("brush colour", ui_color_)) send_color();
                     tip("The colour new strokes are painted in.");
                     param_sliders("brush");
                   }});
  items.push_back({"Fluid...", "How the paint swirls and settles.", {}, [this] { param_sliders("fluid"); }});
  items.push_back({"Tools...", "Hand, blowing and eraser: size, strength, how they show.", {}, [this] {
                     param_sliders("tools");
                     tool_looks();
                   }});
  items.push_back({"Colours...", "The palette (keys 1-9), the recolour strength, the hue of everything drawn.", {},
                   [this] { colour_panel(); }});
  items.push_back({"Presets...", "Water, honey, smoke, ink, marbling: a whole look at once.", {}, [this] { preset_buttons(); }});
  items.push_back({"Pause", "Stop the motion; you can still draw and erase.", [this] { toggle_pause(); }, {}});
  items.push_back({"Freeze", "Stop everything drawn so far; hand and blowing wake it.",
                   [this] { send({.kind = CommandKind::kFreeze, .on = !runner_.front().frame.frozen}); }, {}});
  items.push_back({"Eraser", "Erase what the red sphere touches (again: stop erasing).", [this] { toggle_eraser(); }, {}});
  // Pause stays the bottom slice (index 5 of 10 with the app's File...).
  items.push_back({"Recolour", "Repaint what the brush sphere touches in the brush colour (again: stop).",
                   [this] { toggle_recolor(); }, {}});
  return items;
}

std::string SketchMode::hud() const {
  const auto& p = runner_.front();
  char buf[256];
  const char* tool = brushing_ ? "brush (drawing)" : erasing_ ? "eraser" : hand_ ? (both_hands_ ? "both hands" : "hand") : recoloring_ ? "recolour" : "brush";
  if (!p.info.ready)
    std::snprintf(buf, sizeof buf, "Sketch | preparing the volume...");
  else
    std::snprintf(buf, sizeof buf, "Sketch | particles %zu | sim %.0f steps/s | t %.2f s | %s%s | tool: %s | depth %+.2f m%s%s",
                  p.frame.active, p.info.ticks_per_s, p.info.time, p.frame.paused ? "PAUSED" : "running",
                  p.frame.frozen ? " | FROZEN" : "", tool, depth_, symmetry_.symmetry().active() ? " | symmetry: " : "",
                  symmetry_.text().c_str());
  return buf;
}

}  // namespace flowsculpt::studio
