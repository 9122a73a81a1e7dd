#include "sketch3d/preset.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace flowsculpt::sketch3d {

namespace {

using core::ParamInfo;
using core::ParamKind;

// One row per scalar setting: section, field, key, then label, unit, lo, lo_open, hi,
// default, step, log, tooltip, group (core::ParamInfo). In the paper: the brush of
// [seed001 §4.2] (viscosity is k_d of [seed001 eq.4]; max_stroke_speed scales the velocity
// source of [seed001 §4.4]); the fluid of [seed001 §4.3] (turbulence is the persistence p and
// vorticity the scale L of [seed001 eq.1]; settling and its diffusion time); the tools of
// [seed001 §4.5] (hand: r_sphere and f_strength of [seed001 eq.2]; blow: h_cone of
// [seed001 eq.3]).
// clang-format off
#define FS_PRESET_PARAM(sec, member, key, ...)                                         \
  FloatParam{ParamInfo{#sec "_" key, __VA_ARGS__}, #sec,                              \
             [](const Preset& p) { return float(p.sec.member); },                     \
             [](Preset& p, float v) { p.sec.member = decltype(p.sec.member)(v); }}

const FloatParam kParams[] = {
    FS_PRESET_PARAM(brush, size, "size", "Brush size", "m", 0.0f, true, 1.0f, 0.03f, 0.001f, true,
                    "How wide the brush paints: the width of the trail one stroke leaves.", "Brush"),
    FS_PRESET_PARAM(brush, damping, "viscosity", "Paint thickness", "", 0.0f, false, 1.0f, 0.1f, 0.01f, false,
                    "How quickly new paint slows down: 0 flows on freely, 1 stops where it is laid.", "Brush"),
    FS_PRESET_PARAM(brush, density, "density", "Paint density", "(particles/m)^(1/3)", 0.0f, false, 200.0f, 20.0f, 1.0f, false,
                    "How many particles the brush lays down: more is a denser, brighter trail (and slower).", "Brush"),
    FS_PRESET_PARAM(brush, spray_speed, "spray_speed", "Spray speed", "m/s", 0.0f, false, 20.0f, 0.0f, 0.01f, false,
                    "How fast paint shoots out of the brush tip along the pen (0: it stays where it is laid).", "Brush"),
    FS_PRESET_PARAM(brush, max_stroke_speed, "max_stroke_speed", "Fastest stroke", "m/s", 0.0f, true, 20.0f, 2.0f, 0.01f, false,
                    "The stroke speed at which effects bound to stroke speed (modulations) are at full strength.", "Brush"),
    FS_PRESET_PARAM(fluid, turbulence, "turbulence", "Turbulence", "", 0.0f, false, 1.0f, 0.5f, 0.01f, false,
                    "How much fine detail the swirls have: 0 smooth broad currents, 1 small ragged eddies on top.", "Fluid flow"),
    FS_PRESET_PARAM(fluid, vorticity, "vorticity", "Swirl size", "m", 0.0f, true, 10.0f, 0.5f, 0.01f, true,
                    "How big the swirls are: small curls tightly, large sweeps the paint in wide arcs.", "Fluid flow"),
    FS_PRESET_PARAM(fluid, diffusion_speed, "diffusion_speed", "Noise drift speed", "", 0.0f, false, 10.0f, 1.0f, 0.01f, false,
                    "How fast the swirling currents carry the paint and change their pattern (1: 0.1 m/s; "
                    "0 stops the drift). Only the drift: settling time, spray and the hand keep real time.", "Fluid flow"),
    FloatParam{ParamInfo{"fluid_settling", "Settling", "", 0.0f, false, 1.0f, 0.0f, 1.0f, false,
                         "On: each bit of paint drifts more and more slowly and comes to rest once it is "
                         "the settling time old; a hand or a blow wakes it. Off: paint drifts on.",
                         "Settling", ParamKind::kToggle}, "fluid",
               [](const Preset& p) { return p.fluid.settling ? 1.0f : 0.0f; },
               [](Preset& p, float v) { p.fluid.settling = v != 0.0f; }},
    FS_PRESET_PARAM(fluid, diffusion_time, "diffusion_time", "Settling time", "s", 0.0f, true, 3600.0f, 10.0f, 0.1f, true,
                    "How long paint keeps moving before it comes to rest (with Settling on).", "Settling"),
    FS_PRESET_PARAM(tools, hand_radius, "hand_radius", "Hand size", "m", 0.0f, true, 2.0f, 0.12f, 0.01f, false,
                    "How big the hand sphere is (hold H): paint inside it is pushed along.", "Hand"),
    FS_PRESET_PARAM(tools, hand_strength, "hand_strength", "Hand strength", "", 0.0f, false, 10.0f, 1.0f, 0.01f, false,
                    "How hard the hand pushes: 1 carries paint at the centre with the hand.", "Hand"),
    FS_PRESET_PARAM(tools, blow_range, "blow_range", "Blow reach", "m", 0.0f, true, 5.0f, 0.8f, 0.01f, false,
                    "How far blowing reaches (the length of the blowing cone).", "Blowing"),
    FS_PRESET_PARAM(tools, blow_strength, "blow_strength", "Blow strength", "", 0.0f, false, 10.0f, 1.0f, 0.01f, false,
                    "How hard a breath pushes the paint (a factor on the microphone's level).", "Blowing"),
    FS_PRESET_PARAM(tools, eraser_radius, "eraser_radius", "Eraser size", "m", 0.0f, true, 2.0f, 0.08f, 0.01f, false,
                    "How big the eraser sphere is (hold E).", "Eraser"),
};
#undef FS_PRESET_PARAM
// clang-format on

std::string fmt(float v) {
  std::array<char, 32> buf{};
  auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc() ? std::string(buf.data(), end) : std::string("?");
}

std::string with_unit(const std::string& text, std::string_view unit) {
  return unit.empty() ? text : text + " " + std::string(unit);
}

bool in_range(float v, float lo, bool lo_open, float hi) {
  return (lo_open ? v > lo : v >= lo) && v <= hi;  // false for NaN
}

core::Error field_error(const std::string& field, const std::string& what) {
  return core::Error{field + ": " + what};
}

}  // namespace

std::span<const FloatParam> float_params() { return kParams; }

namespace {
/// |A_m| and unit per scalar target, in the order of ModTarget (colour takes a colour: 0).
struct OffsetRange {
  float max;
  std::string_view unit;
};
constexpr OffsetRange kOffsetRanges[] = {{kMaxSizeOffset, "m"},
                                         {kMaxDensityOffset, "(particles/m)^(1/3)"},
                                         {0.0f, ""},
                                         {kMaxBlowOffset, ""},
                                         {kMaxSprayOffset, "m/s"}};
static_assert(std::size(kOffsetRanges) == kAllModTargets.size());
}  // namespace

float max_offset(ModTarget target) {
  return std::size_t(target) < std::size(kOffsetRanges) ? kOffsetRanges[std::size_t(target)].max : 0.0f;
}

std::string_view offset_unit(ModTarget target) {
  return std::size_t(target) < std::size(kOffsetRanges) ? kOffsetRanges[std::size_t(target)].unit : "";
}

float modulated_blow_strength(const Preset& preset, const SourceValues& values) {
  const float s = modulate(preset.tools.blow_strength, ModTarget::kBlowStrength,
                           preset.brush.modulations, values);
  return std::clamp(s, 0.0f, 10.0f);
}

core::Status validate(const Preset& preset) {
  if (preset.description.size() > kMaxDescriptionBytes) {
    return field_error("description",
                       "longer than " + std::to_string(kMaxDescriptionBytes) + " bytes (one line)");
  }
  for (char c : preset.description) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      return field_error("description", "must be one line of text (no control characters)");
    }
  }
  for (const FloatParam& p : float_params()) {
    const std::string field = std::string(p.section) + "." + std::string(p.key());
    if (auto st = core::check(p, p.get(preset), field); !st) return st;
  }
  const auto& mods = preset.brush.modulations;
  if (mods.size() > kMaxModulations) {
    return field_error("brush.modulations", "at most " + std::to_string(kMaxModulations) +
                                                " modulations, got " + std::to_string(mods.size()));
  }
  for (std::size_t i = 0; i < mods.size(); ++i) {
    const Modulation& m = mods[i];
    const std::string f = "brush.modulations[" + std::to_string(i) + "]";
    if (!in_range(m.weight, 0.0f, false, 1.0f)) {
      return field_error(f + ".weight", "must be in [0, 1], got " + fmt(m.weight));
    }
    const float max = max_offset(m.target);
    const std::string_view unit = offset_unit(m.target);
    if (m.target == ModTarget::kColor) {
      if (m.offset != 0.0f) {
        return field_error(f + ".offset", "must be 0 for the colour target (it uses \"color\")");
      }
    } else if (!in_range(m.offset, -max, false, max)) {
      return field_error(
          f + ".offset",
          "must be in " + with_unit("[" + fmt(-max) + ", " + fmt(max) + "]", unit) +
              ", got " + fmt(m.offset));
    }
  }
  return {};
}

}  // namespace flowsculpt::sketch3d
