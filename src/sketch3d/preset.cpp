#include "sketch3d/preset.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace flowsculpt::sketch3d {

namespace {

// One row per scalar setting: section, key, unit, lo, lo_open, hi, and the field.
// clang-format off
#define FS_PRESET_PARAM(sec, member, key, unit, lo, lo_open, hi)        \
  FloatParam{#sec, key, unit, lo, lo_open, hi,                           \
             [](Preset& p) -> float& { return p.sec.member; },           \
             [](const Preset& p) { return p.sec.member; }}
// clang-format on

const FloatParam kParams[] = {
    // brush, [seed001 §4.2] (+ the velocity source's scale of [seed001 §4.4])
    FS_PRESET_PARAM(brush, size, "size", "m", 0.0f, true, 1.0f),
    FS_PRESET_PARAM(brush, damping, "viscosity", "", 0.0f, false, 1.0f),
    FS_PRESET_PARAM(brush, density, "density", "(particles/m)^(1/3)", 0.0f, false, 200.0f),
    FS_PRESET_PARAM(brush, spray_speed, "spray_speed", "m/s", 0.0f, false, 20.0f),
    FS_PRESET_PARAM(brush, max_stroke_speed, "max_stroke_speed", "m/s", 0.0f, true, 20.0f),
    // fluid, [seed001 §4.3]
    FS_PRESET_PARAM(fluid, turbulence, "turbulence", "", 0.0f, false, 1.0f),
    FS_PRESET_PARAM(fluid, vorticity, "vorticity", "m", 0.0f, true, 10.0f),
    FS_PRESET_PARAM(fluid, diffusion_speed, "diffusion_speed", "", 0.0f, false, 10.0f),
    FS_PRESET_PARAM(fluid, diffusion_time, "diffusion_time", "s", 0.0f, true, 3600.0f),
    // tools, [seed001 §4.5]
    FS_PRESET_PARAM(tools, hand_radius, "hand_radius", "m", 0.0f, true, 2.0f),
    FS_PRESET_PARAM(tools, hand_strength, "hand_strength", "", 0.0f, false, 10.0f),
    FS_PRESET_PARAM(tools, blow_range, "blow_range", "m", 0.0f, true, 5.0f),
    FS_PRESET_PARAM(tools, blow_strength, "blow_strength", "", 0.0f, false, 10.0f),
    FS_PRESET_PARAM(tools, eraser_radius, "eraser_radius", "m", 0.0f, true, 2.0f),
};
#undef FS_PRESET_PARAM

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

std::string range_text(const FloatParam& p) {
  return with_unit(std::string(p.lo_open ? "(" : "[") + fmt(p.lo) + ", " + fmt(p.hi) + "]", p.unit);
}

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
    const float v = p.get(preset);
    if (!in_range(v, p.lo, p.lo_open, p.hi)) {
      return field_error(std::string(p.section) + "." + std::string(p.key),
                         "must be in " + range_text(p) + ", got " + fmt(v));
    }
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
