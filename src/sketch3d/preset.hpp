#pragma once
/// Presets of [seed001 §4.6]: every user-configurable setting of the sketching tool in one
/// value — brush ([seed001 §4.2], with its [seed001 §4.4] modulations), fluid ([seed001 §4.3]) and direct-interaction tools
/// ([seed001 §4.5]) — so that artists can save and restore their toolset (file format: io/preset_json,
/// docs/presets.md).
///
/// The scalar settings are described once, in float_params(): section, key, unit, valid
/// range and default. The preset file reader/writer and validate() iterate that table, and a
/// GUI panel or CLI flag can do the same.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "sketch3d/brush.hpp"

namespace flowsculpt::sketch3d {

/// The fluid configuration of [seed001 §4.3] (global: applies to every particle).
struct FluidSettings {
  float turbulence = 0.5f;       ///< fBm persistence p of [seed001 eq.1], [0, 1]
  float vorticity = 0.5f;        ///< vortex length scale L of [seed001 eq.1] [m], (0, 10]
  float diffusion_speed = 1.0f;  ///< simulation speed factor (time-lapse > 1), [0, 10]
  bool settling = false;         ///< age-based settling on/off ([seed001 §4.3])
  float diffusion_time = 10.0f;  ///< age at which settled particles stop [s], (0, 3600]
  bool operator==(const FluidSettings&) const = default;
};

/// The direct-interaction tools of [seed001 §4.5].
struct ToolSettings {
  float hand_radius = 0.12f;    ///< r_sphere of [seed001 eq.2] [m], (0, 2]
  float hand_strength = 1.0f;   ///< f_strength of [seed001 eq.2] for the hand, [0, 10]
  float blow_range = 0.8f;      ///< h_cone, height of the 60° blowing cone [m], (0, 5]
  float blow_strength = 1.0f;   ///< factor on the microphone's blow strength, [0, 10]
  float eraser_radius = 0.08f;  ///< eraser sphere radius [m], (0, 2]
  bool operator==(const ToolSettings&) const = default;
};

/// One saved configuration ([seed001 §4.6]).
struct Preset {
  std::string description;  ///< one line of text shown in the preset menu (no control chars)
  BrushSettings brush;
  FluidSettings fluid;
  ToolSettings tools;
  bool operator==(const Preset&) const = default;
};

/// The blowing strength after modulation ([seed001 §5.2.1]'s planned target), [seed001 eq.5] with the
/// brush's kBlowStrength modulations, clamped to [0, 10].
float modulated_blow_strength(const Preset& preset, const SourceValues& values);

/// A scalar setting: where it lives in the file and in Preset, its unit and valid range.
struct FloatParam {
  std::string_view section;               ///< "brush", "fluid" or "tools"
  std::string_view key;                   ///< key in that section of the preset file
  std::string_view unit;                  ///< for messages and docs ("m", "m/s", "" for factors)
  float lo = 0.0f;                        ///< lower bound
  bool lo_open = false;                   ///< lower bound excluded ("(lo, hi]")
  float hi = 1.0f;                        ///< upper bound (always included)
  float& (*ref)(Preset&) = nullptr;       ///< the field in a Preset
  float (*get)(const Preset&) = nullptr;  ///< its value
};

/// Every scalar setting of a Preset, in file order within each section.
std::span<const FloatParam> float_params();

/// Ranges of modulation offsets A_m, per target [unit of the target].
inline constexpr float kMaxSizeOffset = 1.0f;       ///< |A_m| for size [m]
inline constexpr float kMaxDensityOffset = 200.0f;  ///< |A_m| for density
inline constexpr float kMaxBlowOffset = 10.0f;      ///< |A_m| for blow strength
inline constexpr float kMaxSprayOffset = 20.0f;     ///< |A_m| for spray speed [m/s]

/// The largest |A_m| of a scalar target (0 for kColor, which takes a colour) and its unit
/// ("m", "(particles/m)^(1/3)", "m/s" or "" for a factor).
float max_offset(ModTarget target);
std::string_view offset_unit(ModTarget target);
/// Longest description [bytes].
inline constexpr std::size_t kMaxDescriptionBytes = 200;

/// "must be in (0, 1] m"-style text of p's range, for messages and docs.
std::string range_text(const FloatParam& p);

/// Checks every value against its range (NaN fails), the modulation count, weights and
/// offsets, and that the description is one line. The error names the field as the preset
/// file does, e.g. "brush.size: must be in [0, 1] m, got 3".
core::Status validate(const Preset& preset);

}  // namespace flowsculpt::sketch3d
