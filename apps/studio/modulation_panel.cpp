// Sketch mode's modulation matrix ([seed001 §4.4]): a window of source → target cells (K, or
// the panel's button). A cell is one binding: its amount in the target's unit (the offset A_m of
// [seed001 eq.5]) or, for colour, the weight w_m of [seed001 eq.6] and the target colour C_m of
// [seed001 eq.7]. Every edit is a "modulate" Command (recorded, undone; one drag on one cell is
// one undo step) and applies at once: to the next particles the brush emits and, for the blow
// target, to the blowing now.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "sketch3d/colour.hpp"
#include "sketch_mode.hpp"
#include "ui_tip.hpp"

namespace flowsculpt::studio {

using core::Command;
using core::CommandKind;
using sketch3d::ModSource;
using sketch3d::ModTarget;

namespace {

/// Width of one cell [UI px] (the Xvfb test clicks the cells by position).
constexpr float kCellWidth = 64.0f;

struct SourceRow {
  ModSource source;
  const char* label;
  const char* tip;
};
const SourceRow kRows[] = {
    {ModSource::kJoystickX, "joystick X", "The gamepad's left stick: left -1 .. right +1."},
    {ModSource::kJoystickY, "joystick Y", "The gamepad's left stick: down -1 .. up +1."},
    {ModSource::kVelocity, "stroke speed", "How fast the brush moves: 0 .. 1 at the brush's max stroke speed."},
    {ModSource::kPressure, "pen pressure", "A tablet pen's pressure (or the gamepad's trigger): 0 .. 1."},
    {ModSource::kBlow, "blow strength", "How hard you blow into the microphone (or hold B): 0 .. 1."},
    {ModSource::kMicLevel, "music level", "How loud the microphone hears: 0 (-60 dB) .. 1 (full scale)."},
    {ModSource::kMicLow, "music low", "The microphone below 200 Hz: bass, drums."},
    {ModSource::kMicMid, "music mid", "The microphone from 200 Hz to 3 kHz: voices, most instruments."},
    {ModSource::kMicHigh, "music high", "The microphone above 3 kHz: cymbals, hiss."},
};

struct TargetColumn {
  ModTarget target;
  const char* label;
  float start;  ///< the amount of a new binding
  float speed;  ///< drag speed per pixel
  const char* tip;
};
const TargetColumn kColumns[] = {
    {ModTarget::kSize, "size", 0.03f, 0.001f, "Brush diameter: + metres at a source of 1."},
    {ModTarget::kDensity, "density", 10.0f, 0.2f, "Particles laid down: + density at a source of 1."},
    {ModTarget::kColor, "colour", 1.0f, 0.01f, "Blend towards this colour: weight 0 .. 1 at a source of 1."},
    {ModTarget::kSpray, "spray", 2.0f, 0.05f, "Spray speed out of the tip: + m/s at a source of 1."},
    {ModTarget::kBlowStrength, "blow", 2.0f, 0.05f, "Blowing strength: + factor at a source of 1, while you blow."},
};

const sketch3d::Modulation* binding(const sketch3d::Preset& p, ModSource s, ModTarget t) {
  for (const sketch3d::Modulation& m : p.brush.modulations)
    if (m.source == s && m.target == t) return &m;
  return nullptr;
}

}  // namespace

void SketchMode::modulation_cell(ModSource s, ModTarget t, const sketch3d::Preset& settings) {
  const TargetColumn* col = &kColumns[0];
  for (const TargetColumn& c : kColumns)
    if (c.target == t) col = &c;
  const sketch3d::Modulation* m = binding(settings, s, t);
  Command c{.kind = CommandKind::kModulate, .name = sketch3d::binding_name(s, t)};
  ImGui::PushID(c.name.c_str());
  bool changed = false;
  if (m == nullptr) {
    if (ImGui::Button("+", ImVec2(kCellWidth, 0))) {
      c.value = col->start, changed = true;
      if (t == ModTarget::kColor) {  // the brush colour's opposite on the colour wheel
        sketch3d::Hsv hsv = sketch3d::to_hsv(settings.brush.color);
        hsv.h += 180.0f, hsv.s = std::max(hsv.s, 0.6f), hsv.v = std::max(hsv.v, 0.6f);
        c.rgba = sketch3d::from_hsv(hsv).packed();
      }
    }
    item_tip(col->tip);
  } else if (t == ModTarget::kColor) {
    float rgb[3] = {m->color.r / 255.0f, m->color.g / 255.0f, m->color.b / 255.0f};
    float w = m->weight;
    changed = ImGui::ColorEdit3("##colour", rgb, ImGuiColorEditFlags_NoInputs);
    ImGui::SameLine(0, 2);
    ImGui::SetNextItemWidth(kCellWidth - ImGui::GetFrameHeight() - 2);
    changed |= ImGui::DragFloat("##weight", &w, col->speed, 0.0f, 1.0f, "%.2f");
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) w = 0.0f, changed = true;
    item_tip("Weight: drag to change, right-click to unbind.");
    const auto to8 = [](float v) { return std::uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
    c.value = w;
    c.rgba = w > 0.0f ? core::Rgba8{to8(rgb[0]), to8(rgb[1]), to8(rgb[2]), 255}.packed() : 0u;
  } else {
    const float lim = sketch3d::max_offset(t);
    float amount = m->weight * m->offset;
    ImGui::SetNextItemWidth(kCellWidth);
    changed = ImGui::DragFloat("##amount", &amount, col->speed, -lim, lim, "%+.3g");
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) amount = 0.0f, changed = true;
    item_tip("Drag: how much the target changes at a source of 1. Right-click: unbind.");
    c.value = amount;
  }
  if (changed) send(std::move(c));
  ImGui::PopID();
}

void SketchMode::modulation_window() {
  if (!show_modulation_) return;
  const SketchFrame& f = runner_.front().frame;
  ImGui::SetNextWindowPos(ImVec2(20, 60), ImGuiCond_Appearing);
  if (!ImGui::Begin("Modulation: source -> target (K)", &show_modulation_, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  ImGui::TextDisabled("+ binds a source to a target; drag sets how much; right-click unbinds.");
  // The meters: the devices now (what the next brush or blow Command carries), stroke speed
  // and blow level as the engine has them.
  sketch3d::SourceValues now = f.sources;
  now.joystick_x = joystick_.x, now.joystick_y = joystick_.y;
  now.pressure = std::max(pressure_, pen_pressure_), now.audio = audio_;
  constexpr int kColumnsN = int(std::size(kColumns));
  if (ImGui::BeginTable("matrix", 2 + kColumnsN, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("source");
    ImGui::TableSetupColumn("now");
    for (const TargetColumn& col : kColumns) ImGui::TableSetupColumn(col.label, ImGuiTableColumnFlags_WidthFixed, kCellWidth);
    ImGui::TableHeadersRow();
    for (const SourceRow& row : kRows) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(row.label);
      item_tip(row.tip);
      ImGui::TableSetColumnIndex(1);
      const float v = sketch3d::source_value(row.source, now);
      const bool signed_source = row.source == ModSource::kJoystickX || row.source == ModSource::kJoystickY;
      char text[16];
      std::snprintf(text, sizeof text, signed_source ? "%+.2f" : "%.2f", v);
      ImGui::ProgressBar(signed_source ? 0.5f * (v + 1.0f) : v, ImVec2(48, 0), text);
      for (int k = 0; k < kColumnsN; ++k) {
        ImGui::TableSetColumnIndex(2 + k);
        modulation_cell(row.source, kColumns[k].target, f.settings);
      }
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace flowsculpt::studio
