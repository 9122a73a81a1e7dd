#pragma once
/// Presets of [seed001 §4.6]: every user-configurable setting of the sketching tool in one
/// value — brush ([seed001 §4.2], with its [seed001 §4.4] modulations), fluid ([seed001 §4.3]) and direct-interaction tools
/// ([seed001 §4.5]) — so that artists can save and restore their toolset (file format: io/preset_json,
/// docs/presets.md).
///
/// The scalar settings are described once, in float_params(): section, key, label, unit,
/// valid range, default, step, tooltip and group. The preset file reader/writer, validate(),
/// Sketch::set_param (the "set" Command, --set) and the studio panel iterate that table.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "core/param_table.hpp"
#include "sketch3d/brush.hpp"

namespace flowsculpt::sketch3d {

/// The fluid configuration of [seed001 §4.3] (global: applies to every particle).
struct FluidSettings {
  float turbulence = 0.5f;       ///< fBm persistence p of [seed001 eq.1], [0, 1]
  float vorticity = 0.5f;        ///< vortex length scale L of [seed001 eq.1] [m], (0, 10]
  /// Factor on the curl-noise drift, [0, 10]: the noise velocity and the rate at which the
  /// noise pattern evolves (a time-lapse of the noise flow); the settling clock, the brush's
  /// spray and the tools run in real time (docs/presets.md).
  float diffusion_speed = 1.0f;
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

/// A scalar setting (core/param_table.hpp: name, label, unit, range, default, step, tooltip,
/// group) and where it lives: the preset file's `section` and key, and its field in Preset.
/// Its name, the "set" Command's and --set's, is "section_key" ("brush_size").
struct FloatParam : core::ParamInfo {
  std::string_view section;                    ///< "brush", "fluid" or "tools"
  float (*get)(const Preset&) = nullptr;       ///< its value (a toggle: 0 or 1)
  void (*set)(Preset&, float) = nullptr;       ///< sets it (a toggle: v != 0)
  /// The key in its section of the preset file ("size").
  std::string_view key() const { return name.substr(section.size() + 1); }
};

/// Every scalar setting of a Preset (settling included, as a toggle), in file order within
/// each section: the one description the panel, the preset reader and writer, validate(),
/// the "set" Command and --set read.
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

/// Checks every value against its range (NaN fails), the modulation count, weights and
/// offsets, and that the description is one line. The error names the field as the preset
/// file does, e.g. "brush.size: must be in [0, 1] m, got 3".
core::Status validate(const Preset& preset);

}  // namespace flowsculpt::sketch3d
