// Shape mode: pointer and keys → seed 000 Commands; toolbar, panel and 2D drawing.
#include "shape_mode.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "param_panel.hpp"

namespace flowsculpt::studio {

using core::Command;
using core::CommandKind;
using core::CommandTarget;

void ShapeModel::publish(ShapeFrame& f) const {
  const sph2d::Solver& s = engine_.solver();
  const core::ParticleView2D v = s.view();
  f.x.assign(v.x, v.x + v.count);
  f.y.assign(v.y, v.y + v.count);
  f.vx.assign(v.vx, v.vx + v.count);
  f.vy.assign(v.vy, v.vy + v.count);
  f.rgba.assign(v.rgba, v.rgba + v.count);
  f.spacing = v.spacing;
  const core::SolidsView2D solids = s.solids();
  f.container = solids.container;
  f.polygons.assign(solids.polygons.begin(), solids.polygons.end());
  const sph2d::ControlView c = engine_.controls();
  f.cx.assign(c.x.begin(), c.x.end());
  f.cy.assign(c.y.begin(), c.y.end());
  f.csel.assign(c.selected.begin(), c.selected.end());
  f.lasso.assign(engine_.lasso().begin(), engine_.lasso().end());
  f.params = engine_.params();
  f.physics = s.physics();
  f.attracting = engine_.attracting();
  f.scaling = engine_.scaling();
  f.flow = engine_.flow_speed();
}

ShapeMode::ShapeMode(io::SceneFile file, std::string scene_path)
    : file_(std::move(file)),
      scene_path_(std::move(scene_path)),
      runner_([scene = file_.scene, params = file_.shape, path = scene_path_]() -> core::Result<std::unique_ptr<ShapeModel>> {
        // The constructor settles the scene when it asks: on the sim thread, not the UI's.
        return std::make_unique<ShapeModel>(scene, params, path);
      }),
      look_(file_.view.look) {
  framing_.frame(file_.scene.container);
}

session::Session ShapeMode::session() const {
  if (const ShapeModel* m = runner_.model()) return m->session();
  session::Session s;
  s.scene_path = scene_path_;
  return s;
}

bool ShapeMode::handle_view(const InputEvent& e, bool keyboard_taken) {
  using T = InputEvent::Type;
  const bool left = e.type == T::kButton && e.code == GLFW_MOUSE_BUTTON_LEFT;
  const bool middle = e.type == T::kButton && e.code == GLFW_MOUSE_BUTTON_MIDDLE;
  if (e.type == T::kScroll && !e.over_ui && e.scroll != 0.0 && !(e.mods & GLFW_MOD_CONTROL)) {
    framing_.zoom_about(e.x, e.y, std::pow(kZoomPerNotch, e.scroll));
    return true;
  }
  if (e.type == T::kKey && e.press && e.code == GLFW_KEY_HOME && !keyboard_taken) {
    framing_.frame(file_.scene.container);
    return true;
  }
  // A pan starts with the middle button, or the left one while Space (the keyboard's) is held.
  const bool starts = e.press && !e.over_ui && !stroking_ && !touching_ &&
                      (middle || (left && space_key_));
  if (starts) {
    panning_ = true, space_panned_ = left;
    pan_x_ = e.x, pan_y_ = e.y;
    return true;
  }
  if (!panning_) return false;
  if (e.type == T::kMove) {
    framing_.pan(e.x - pan_x_, e.y - pan_y_);
    pan_x_ = e.x, pan_y_ = e.y;
    return true;
  }
  if ((left || middle) && !e.press) {
    panning_ = false;
    return true;
  }
  return false;
}

void ShapeMode::send(Command c) {
  c.t = runner_.front().info.time;  // the simulated time the UI shows
  runner_.push(std::move(c));
}

void ShapeMode::touch_at(core::Vec2 p) {
  // The hand outline: a 16-gon around the pointer, 4 % of the view wide; with both hands
  // (Shift held at the press) hand 1's around the pointer mirrored across the container's
  // vertical centre line.
  const core::Box2 box = file_.scene.container;
  for (std::uint8_t hand = 0; hand < (both_hands_ ? 2 : 1); ++hand) {
    const core::Vec2 at = hand == 0 ? p : core::Vec2{box.lo.x + box.hi.x - p.x, p.y};
    Command c{.kind = CommandKind::kTouch, .on = true, .hand = hand};
    const float r = 0.04f * file_.view.width;
    for (int k = 0; k < 16; ++k) {
      const float a = float(k) * 6.2831853f / 16.0f;
      c.points.push_back({at.x + r * std::cos(a), at.y + r * std::sin(a)});
    }
    send(std::move(c));
  }
  touching_ = true;
}

void ShapeMode::lift_touch() {
  for (std::uint8_t hand = 0; hand < (both_hands_ ? 2 : 1); ++hand)
    send({.kind = CommandKind::kTouch, .on = false, .hand = hand});
  touching_ = both_hands_ = false;
}

void ShapeMode::end_gesture() {
  if (stroking_) send({.kind = CommandKind::kStrokeEnd});
  if (touching_) lift_touch();
  stroking_ = touching_ = false;
  stroke_.clear();
}

void ShapeMode::handle(const FrameInput& in) {
  runner_.acquire();
  using T = InputEvent::Type;
  for (const InputEvent& e : in.events) {
    if (handle_view(e, in.keyboard_taken)) {
      update_clench();
      continue;
    }
    const core::Vec2 w = to_world(e.x, e.y);
    if (e.type == T::kButton && e.code == GLFW_MOUSE_BUTTON_LEFT) {
      if (e.press && !e.over_ui) {
        if (touch_mode_) {
          both_hands_ = e.mods & GLFW_MOD_SHIFT;
          touch_at(w);
          continue;
        }
        stroking_ = true;
        stroke_target_ = (e.mods & GLFW_MOD_SHIFT) ? CommandTarget::kLasso : CommandTarget::kControl;
        stroke_.assign(1, w);
        last_px_ = e.x, last_py_ = e.y;
        send({.kind = CommandKind::kStrokeBegin, .target = stroke_target_, .point = w});
      } else if (!e.press) {
        if (stroking_) {
          if (e.x != last_px_ || e.y != last_py_)
            send({.kind = CommandKind::kStrokeExtend, .point = w});
          send({.kind = CommandKind::kStrokeEnd});
          stroking_ = false;
          stroke_.clear();
        }
        if (touching_) lift_touch();
      }
    } else if (e.type == T::kMove) {
      if (stroking_ && std::hypot(e.x - last_px_, e.y - last_py_) >= 3.0) {
        send({.kind = CommandKind::kStrokeExtend, .point = w});
        stroke_.push_back(w);
        last_px_ = e.x, last_py_ = e.y;
      }
      if (touching_) touch_at(w);
    } else if (e.type == T::kButton && e.code == GLFW_MOUSE_BUTTON_RIGHT) {
      if (!e.press || !e.over_ui) right_held_ = e.press;
    } else if (e.type == T::kKey && e.code == GLFW_KEY_SPACE && !in.keyboard_taken) {
      space_held_ = e.press;
      if (!e.synthetic) space_key_ = e.press;
      if (!e.press) space_panned_ = false;
    } else if (e.type == T::kKey && !in.keyboard_taken && symmetry_.key(e)) {
      send(symmetry_.command());
    } else if (e.type == T::kScroll && !e.over_ui && e.scroll != 0.0) {
      // Ctrl + wheel is the thumb–index distance ([seed000 §4.5]): the first notch starts the
      // viscosity command with the current maximum, each notch opens or closes the fingers 5%.
      if (!wheel_viscosity_) send({.kind = CommandKind::kViscosityBegin, .value = visc_max_});
      wheel_viscosity_ = true;
      visc_s_ = std::clamp(visc_s_ + 0.05f * float(e.scroll), 0.0f, 1.0f);
      send({.kind = CommandKind::kViscosity, .value = visc_s_});
    }
    update_clench();
  }
}

void ShapeMode::update_clench() {
  // The left hand's clench ([seed000 §4.1]): attract while Space or the right button is held
  // (not while Space pans the view).
  const bool clench = (space_held_ && !space_panned_) || right_held_;
  if (clench != attract_sent_) {
    send({.kind = CommandKind::kAttract, .on = clench});
    attract_sent_ = clench;
  }
}

void ShapeMode::draw(int fb_w, int fb_h) {
  const auto& pub = runner_.front();
  const ShapeFrame& f = pub.frame;
  core::View2D view = fitted_view(fb_w, fb_h);
  view.look = look_;
  // Pause shows by the background turning dark gray ([seed001 §4.6], used in both modes).
  if (paused()) view.background = {56, 56, 56, 255}, view.backdrop = {};
  const core::ParticleView2D particles{std::uint32_t(f.x.size()), f.x.data(), f.y.data(),
                                       f.rgba.data(), f.spacing, f.vx.data(), f.vy.data()};
  const core::SolidsView2D solids{f.container, f.polygons};
  const core::Status drawn = renderer_.draw(particles, solids, view, fb_w, fb_h);
  look_error_ = drawn.ok() ? std::string() : drawn.error().message;
  // Overlays (premultiplied colours): control particles orange (selected) or brown, the lasso
  // blue, and the stroke being drawn as the pointer left it.
  overlay_x_.clear(), overlay_y_.clear(), overlay_rgba_.clear();
  auto dot = [&](core::Vec2 p, core::Rgba8 c) {
    overlay_x_.push_back(p.x), overlay_y_.push_back(p.y), overlay_rgba_.push_back(c.packed());
  };
  for (std::size_t k = 0; k < f.cx.size(); ++k)
    dot({f.cx[k], f.cy[k]}, f.csel[k] ? core::Rgba8{240, 120, 0, 255} : core::Rgba8{140, 80, 30, 255});
  for (core::Vec2 p : f.lasso) dot(p, {30, 90, 220, 255});
  const core::Rgba8 live = stroke_target_ == CommandTarget::kLasso ? core::Rgba8{30, 90, 220, 255}
                                                                    : core::Rgba8{240, 120, 0, 255};
  for (core::Vec2 p : stroke_) dot(p, live);
  for (core::Vec2 p : hand_dots_) dot(p, {90, 90, 96, 200});  // the hands, in pencil gray
  // The symmetry guides (mirror lines, radial spokes) in a faint blue, when on (not in preview).
  for (core::Vec2 p : symmetry_.guide_points(f.container, 0.01f * view.width)) dot(p, {50, 110, 190, 150});
  // The stroke being drawn, as each copy will be.
  const std::vector<core::SymmetryMap> copies = core::symmetry_maps_2d(symmetry_.symmetry());
  for (std::size_t k = 1; k < copies.size() && stroke_target_ == CommandTarget::kControl; ++k)
    for (core::Vec2 p : stroke_) dot(copies[k].point(p), live);
  const core::ParticleView2D pts{std::uint32_t(overlay_x_.size()), overlay_x_.data(),
                                 overlay_y_.data(), overlay_rgba_.data(), 0.0f};
  renderer_.draw_overlay(pts, view, fb_w, fb_h, std::max(4.0f, float(fb_w) / 200.0f));
}

namespace {
/// A toggle button that shows its state.
bool toggle(const char* label, bool on, const char* tip) {
  if (on) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.85f, 0.45f, 0.1f, 1.0f));
  const bool clicked = ImGui::Button(label);
  if (on) ImGui::PopStyleColor();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
  return clicked;
}
void tip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}
}  // namespace

void ShapeMode::toolbar() {
  const ShapeFrame& f = runner_.front().frame;
  if (ImGui::Button("Select fluid")) send({.kind = CommandKind::kSelect, .target = CommandTarget::kFluid});
  tip("Shape control acts only on the fluid inside the lasso (shift+drag draws it).");
  ImGui::SameLine();
  if (ImGui::Button("Select control")) send({.kind = CommandKind::kSelect, .target = CommandTarget::kControl});
  tip("Only the control particles inside the lasso scale and attract.");
  ImGui::SameLine();
  if (toggle("Attract", f.attracting, "The left hand's clench: hold Space or the right button."))
    send({.kind = CommandKind::kAttract, .on = !f.attracting});
  ImGui::SameLine();
  if (toggle("Scale", f.scaling, "Selected control particles narrow toward their centre, then spread."))
    send({.kind = CommandKind::kScale, .on = !f.scaling});
  ImGui::SameLine();
  if (toggle("Flow", flow_on_, "The fluid streams along the drawn trajectory at the speed beside.")) {
    flow_on_ = !flow_on_;
    send({.kind = CommandKind::kFlow, .value = flow_on_ ? flow_speed_ : 0.0f});
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  if (ImGui::SliderFloat("##flowspeed", &flow_speed_, 0.0f, 2.0f, "%.2f m/s") && flow_on_)
    send({.kind = CommandKind::kFlow, .value = flow_speed_});
  tip("Hand speed for flow [m/s]: how fast the fluid streams along the trajectory.");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  const bool moved = ImGui::SliderFloat("s##visc", &visc_s_, 0.0f, 1.0f, "visc s %.2f");
  if (ImGui::IsItemActivated()) {
    send({.kind = CommandKind::kViscosityBegin, .value = visc_max_});
    wheel_viscosity_ = true;
  }
  if (moved) send({.kind = CommandKind::kViscosity, .value = visc_s_});
  tip("Thumb-index distance: 0 = thin as water, 1 = as thick as the panel's maximum.");
  ImGui::SameLine();
  if (toggle("Touch", touch_mode_, "Left-drag moves a hand outline that pushes the fluid; Shift+drag: both hands, mirrored.")) touch_mode_ = !touch_mode_;
  ImGui::SameLine();
  if (ImGui::Button("Reset")) send({.kind = CommandKind::kReset});
  tip("Back to the starting fluid, exactly.");
}

void ShapeMode::look_selector() {
  // How the liquid is drawn (docs/rendering.md); the scene's view.look is the first choice.
  ImGui::TextUnformatted("Look");
  const char* tips[] = {"Particles as splats in their colours (the paper's stripes).",
                        "The colours carried and smoothly blended, a smooth surface.",
                        "Water: refraction, highlights, absorption by depth, foam and spray."};
  for (int k = 0; k < 3; ++k) {
    if (k > 0) ImGui::SameLine();
    if (ImGui::RadioButton(core::kLook2DNames[k].data(), look_ == core::Look2D(k)))
      look_ = core::Look2D(k);
    tip(tips[k]);
  }
  if (!look_error_.empty()) ImGui::TextWrapped("look: %s", look_error_.c_str());
}

void ShapeMode::panel() {
  look_selector();
  liquid_sliders();
  if (symmetry_.panel()) send(symmetry_.command());
  if (!runner_.front().info.last_refusal.empty())
    ImGui::TextWrapped("last refused: %s", runner_.front().info.last_refusal.c_str());
  const std::string failure = runner_.failure();
  if (!failure.empty()) ImGui::TextWrapped("engine: %s", failure.c_str());
}

void ShapeMode::blow(float level, double px, double py, int, int, double wall_time) {
  const core::Vec2 apex = to_world(px, py), centre = framing_.centre();
  core::Vec2 axis{centre.x - apex.x, centre.y - apex.y};
  const float len = std::sqrt(axis.x * axis.x + axis.y * axis.y);
  axis = len > 1e-3f ? core::Vec2{axis.x / len, axis.y / len} : core::Vec2{0.0f, -1.0f};
  auto command = [&](float v) {
    return Command{.kind = CommandKind::kBlow, .value = v, .position = {apex.x, apex.y, 0.0f},
                   .direction = {axis.x, axis.y, 0.0f}};
  };
  if (level <= 0.0f) {
    if (blow_sent_ > 0.0f) send(command(0.0f));
    blow_sent_ = 0.0f;
    return;
  }
  const bool moved = std::abs(apex.x - blow_apex_.x) + std::abs(apex.y - blow_apex_.y) > 1e-3f;
  if (wall_time - blow_sent_at_ < 0.05 || (std::abs(level - blow_sent_) < 0.02f && !moved)) return;
  send(command(level));
  blow_sent_ = level, blow_sent_at_ = wall_time, blow_apex_ = apex;
}

std::vector<PieItem> ShapeMode::pie_items() {
  std::vector<PieItem> items;
  items.push_back({"Select fluid", "Shape control acts only on the fluid inside the lasso.",
                   [this] { send({.kind = CommandKind::kSelect, .target = CommandTarget::kFluid}); }, {}});
  items.push_back({"Select control", "Only the control particles inside the lasso scale and attract.",
                   [this] { send({.kind = CommandKind::kSelect, .target = CommandTarget::kControl}); }, {}});
  items.push_back({"Attract", "Pull the fluid to the control particles (or stop).",
                   [this] { send({.kind = CommandKind::kAttract, .on = !runner_.front().frame.attracting}); }, {}});
  items.push_back({"Scale", "Selected control particles narrow toward their centre, then spread (or stop).",
                   [this] { send({.kind = CommandKind::kScale, .on = !runner_.front().frame.scaling}); }, {}});
  items.push_back({"Flow", "The fluid streams along the drawn trajectory (or stops).", [this] {
                     flow_on_ = !flow_on_;
                     send({.kind = CommandKind::kFlow, .value = flow_on_ ? flow_speed_ : 0.0f});
                   }, {}});
  items.push_back({"Touch", "Left-drag moves a hand outline that pushes the fluid (Shift: both hands).", [this] { touch_mode_ = !touch_mode_; }, {}});
  items.push_back({"Reset", "Back to the starting fluid, exactly.", [this] { send({.kind = CommandKind::kReset}); }, {}});
  items.push_back({"Liquid...", "Attraction, scaling, flow and thickness settings.", {}, [this] { liquid_sliders(); }});
  return items;
}

void ShapeMode::liquid_sliders() {
  // Every row of the 2D engine's table (sph2d::shape_params()), grouped; a change is a "set".
  const ShapeFrame& f = runner_.front().frame;
  if (!ImGui::IsAnyItemActive()) ui_params_ = f.params, ui_physics_ = f.physics;
  const auto table = sph2d::shape_params();
  std::vector<PanelRow> rows;
  for (const sph2d::ShapeParam& p : table) rows.push_back({&p, sph2d::param_value(p, ui_params_, ui_physics_)});
  const RowPicture picture = [&](std::size_t k) { tip_preview_.setting(table[k], ui_params_, ui_physics_); };
  if (const int k = param_panel(rows, picture); k >= 0) {
    const sph2d::ShapeParam& p = table[std::size_t(k)];
    p.ref(ui_params_, ui_physics_) = rows[std::size_t(k)].value;
    send({.kind = CommandKind::kSetParam, .value = rows[std::size_t(k)].value, .name = std::string(p.name)});
  }
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Gesture thickness");
  tip("The thickness the toolbar's thickness slider s (or the wheel) reaches at 1, taken when you grab s.");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1.0f);
  ImGui::SliderFloat("##viscmax", &visc_max_, 1e-5f, 1.0f, "%.5f m^2/s", ImGuiSliderFlags_Logarithmic);
  tip("The thickness the toolbar's thickness slider s (or the wheel) reaches at 1, taken when you grab s.");
}

std::string ShapeMode::hud() const {
  const auto& p = runner_.front();
  char buf[256];
  const char* tool = touch_mode_ ? "touch" : stroking_ ? (stroke_target_ == CommandTarget::kLasso ? "lasso" : "control stroke")
                                                       : "stroke (shift: lasso)";
  if (!p.info.ready)
    std::snprintf(buf, sizeof buf, "Shape | preparing the liquid...");
  else
    std::snprintf(buf, sizeof buf, "Shape | particles %zu | sim %.0f ticks/s | t %.2f s | %s%s | tool: %s%s%s",
                  p.frame.x.size(), p.info.ticks_per_s, p.info.time, paused() ? "PAUSED" : "running",
                  p.frame.attracting ? " | attracting" : "", tool, symmetry_.symmetry().active() ? " | symmetry: " : "",
                  symmetry_.text().c_str());
  return buf;
}

}  // namespace flowsculpt::studio
