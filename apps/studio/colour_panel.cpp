// Sketch mode's colours: the palette on keys 1–9, the recolour brush (C held, or the pie
// menu's Recolour) and the hue / saturation / brightness adjustment of everything drawn
// (sketch3d/colour.hpp). Each change is a Command, so it is recorded and undone like a stroke.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cstdio>
#include <string>

#include "sketch_mode.hpp"
#include "ui_tip.hpp"

namespace flowsculpt::studio {

using core::Command;
using core::CommandKind;

void SketchMode::pick_colour(core::Rgba8 c) {
  ui_color_[0] = c.r / 255.0f, ui_color_[1] = c.g / 255.0f, ui_color_[2] = c.b / 255.0f;
  send_color();
}

void SketchMode::recolor_at_tip(bool on) {
  recoloring_ = on;
  send({.kind = CommandKind::kRecolor, .on = on, .value = recolor_strength_, .position = tip_});
}

void SketchMode::toggle_recolor() {
  recolor_toggled_ = !recolor_toggled_;
  recolor_at_tip(recolor_toggled_);
}

bool SketchMode::colour_key(const InputEvent& e) {
  if (e.type != InputEvent::Type::kKey) return false;
  if (e.code == GLFW_KEY_G && !(e.mods & GLFW_MOD_CONTROL)) {
    if (e.press) show_modulation_ = !show_modulation_;
    return true;
  }
  if (e.code == GLFW_KEY_C && !(e.mods & GLFW_MOD_CONTROL)) {
    if (e.press || !recolor_toggled_) recolor_at_tip(e.press);
    return true;
  }
  if (e.code < GLFW_KEY_1 || e.code > GLFW_KEY_9 || (e.mods & GLFW_MOD_CONTROL)) return false;
  if (!e.press) return true;
  const auto k = std::size_t(e.code - GLFW_KEY_1);
  if (e.mods & GLFW_MOD_SHIFT) palette_.toggle_pin(k, runner_.front().frame.settings.brush.color);
  else if (const auto c = palette_.slot(k)) pick_colour(*c);
  return true;
}

void SketchMode::palette_row() {
  const core::Rgba8 brush = runner_.front().frame.settings.brush.color;
  for (std::size_t k = 0; k < Palette::kSlots; ++k) {
    if (k > 0) ImGui::SameLine();
    char id[16];
    std::snprintf(id, sizeof id, "%zu##palette", k + 1);
    const auto c = palette_.slot(k);
    bool clicked = false;
    if (c) {
      clicked = ImGui::ColorButton(id, ImVec4(c->r / 255.0f, c->g / 255.0f, c->b / 255.0f, 1.0f),
                                   ImGuiColorEditFlags_NoTooltip, ImVec2(22, 22));
    } else {
      clicked = ImGui::Button(id, ImVec2(22, 22));
    }
    if (clicked && c) pick_colour(*c);
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) palette_.toggle_pin(k, brush);
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("Key %zu: %s. Shift+%zu or right-click: %s.", k + 1,
                        !c ? "empty" : palette_.pinned(k) ? "a favourite" : "a recent colour", k + 1,
                        palette_.pinned(k) && c == brush ? "unpin it" : "pin the brush colour here");
    }
  }
}

std::vector<PieSwatch> SketchMode::pie_swatches() {
  std::vector<PieSwatch> out;
  for (std::size_t k = 0; k < Palette::kSlots; ++k) {
    const auto c = palette_.slot(k);
    if (!c) continue;
    char tip[64];
    std::snprintf(tip, sizeof tip, "Paint in this colour (key %zu).", k + 1);
    out.push_back({*c, std::to_string(k + 1), tip, [this, c = *c] { pick_colour(c); }});
  }
  return out;
}

void SketchMode::colour_panel() {
  ImGui::TextUnformatted("Palette (keys 1-9)");
  palette_row();
  ImGui::SetNextItemWidth(140);
  ImGui::SliderFloat("recolour strength", &recolor_strength_, 0.0f, 1.0f, "%.2f");
  item_tip("Hold C and move: what lies inside the brush sphere takes on the brush colour, this "
           "much each time the sphere passes (1: at once).");
  ImGui::TextUnformatted("Adjust everything drawn");
  ImGui::SetNextItemWidth(140);
  ImGui::SliderFloat("hue", &hsb_[0], -180.0f, 180.0f, "%+.0f deg");
  item_tip("Turns every colour around the colour wheel by this many degrees.");
  ImGui::SetNextItemWidth(140);
  ImGui::SliderFloat("saturation", &hsb_[1], -1.0f, 1.0f, "%+.2f");
  item_tip("-1: grey, 0: as it is, +1: twice as vivid.");
  ImGui::SetNextItemWidth(140);
  ImGui::SliderFloat("brightness", &hsb_[2], -1.0f, 1.0f, "%+.2f");
  item_tip("-1: black, 0: as it is, +1: twice as bright.");
  if (ImGui::Button("Apply to the sketch")) {
    send({.kind = CommandKind::kAdjustColor, .hsb = {hsb_[0], hsb_[1], hsb_[2]}});
    hsb_[0] = hsb_[1] = hsb_[2] = 0.0f;
  }
  item_tip("Changes the colours of everything drawn so far; Ctrl+Z gives them back exactly.");
}

}  // namespace flowsculpt::studio
