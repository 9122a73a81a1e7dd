#pragma once
/// Source–target modulation of [seed001 §4.4]: input "sources" (joystick X/Y, stroke velocity,
/// pen pressure, and — beyond the paper — the blow level and the microphone's level and
/// low/mid/high bands, for drawing to music) change brush "targets" (size, density, colour,
/// spray speed) and, as the paper plans in [seed001 §5.2.1], the blowing strength. Targets
/// follow their sources continuously: the brush at every particle it emits, the blow strength
/// at every step (sketch.hpp).
///
/// Scalar targets follow [seed001 eq.5] (offsets added to the base value); colour follows [seed001 eq.6]–[seed001 eq.7] (a
/// convex combination of the base colour and per-modulation target colours). Everything here
/// is a pure function of its arguments.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.hpp"
#include "core/names.hpp"

namespace flowsculpt::sketch3d {

/// Where a modulation reads its value s_m ([seed001 §4.4]). Ranges after source_value():
enum class ModSource : std::uint8_t {
  kJoystickX,  ///< analog joystick X, [-1, 1], 0 = centred (left negative)
  kJoystickY,  ///< analog joystick Y, [-1, 1], 0 = centred (down negative)
  kVelocity,   ///< stroke speed / BrushSettings::max_stroke_speed, [0, 1]
  kPressure,   ///< pen pressure, [0, 1] (0 = none; not in the paper, a pen/tablet source)
  // Not in the paper: sound (the blow detector and the microphone's spectrum, input/audio).
  kBlow,       ///< the current blow level (kBlow Command), [0, 1]
  kMicLevel,   ///< microphone level, [0, 1] (input/audio/music_levels.hpp: -60..0 dBFS)
  kMicLow,     ///< microphone band below 200 Hz, [0, 1]
  kMicMid,     ///< microphone band 200 Hz..3 kHz, [0, 1]
  kMicHigh,    ///< microphone band above 3 kHz, [0, 1]
};

/// What a modulation changes ([seed001 §4.4]; blow strength from [seed001 §5.2.1]'s planned addition).
enum class ModTarget : std::uint8_t {
  kSize,          ///< brush diameter [m], offset ([seed001 eq.5])
  kDensity,       ///< f_density [(particles/m)^(1/3)], offset ([seed001 eq.5])
  kColor,         ///< particle colour, target colour ([seed001 eq.6]–[seed001 eq.7])
  kBlowStrength,  ///< blowing strength factor (tools), offset ([seed001 eq.5])
  kSpray,         ///< brush spray speed [m/s], offset ([seed001 eq.5]; not in the paper's list)
};

inline constexpr std::array<ModSource, 9> kAllModSources = {
    ModSource::kJoystickX, ModSource::kJoystickY, ModSource::kVelocity,
    ModSource::kPressure,  ModSource::kBlow,      ModSource::kMicLevel,
    ModSource::kMicLow,    ModSource::kMicMid,    ModSource::kMicHigh};
inline constexpr std::array<ModTarget, 5> kAllModTargets = {
    ModTarget::kSize, ModTarget::kDensity, ModTarget::kColor, ModTarget::kBlowStrength,
    ModTarget::kSpray};

/// The names used in preset files.
inline constexpr core::Named<ModSource> kModSourceNames[] = {
    {ModSource::kJoystickX, "joystick_x"}, {ModSource::kJoystickY, "joystick_y"},
    {ModSource::kVelocity, "velocity"},    {ModSource::kPressure, "pressure"},
    {ModSource::kBlow, "blow"},            {ModSource::kMicLevel, "mic_level"},
    {ModSource::kMicLow, "mic_low"},       {ModSource::kMicMid, "mic_mid"},
    {ModSource::kMicHigh, "mic_high"}};
static_assert(core::names_every_value(kModSourceNames, ModSource::kMicHigh));
inline constexpr core::Named<ModTarget> kModTargetNames[] = {
    {ModTarget::kSize, "size"},   {ModTarget::kDensity, "density"},
    {ModTarget::kColor, "color"}, {ModTarget::kBlowStrength, "blow_strength"},
    {ModTarget::kSpray, "spray"}};
static_assert(core::names_every_value(kModTargetNames, ModTarget::kSpray));

/// The name in preset files: "joystick_x", "joystick_y", "velocity", "pressure", "blow",
/// "mic_level", "mic_low", "mic_mid", "mic_high".
std::string_view to_string(ModSource s);
/// The name in preset files: "size", "density", "color", "blow_strength", "spray".
std::string_view to_string(ModTarget t);

/// The raw source values at one instant. Values outside the ranges of ModSource are clamped
/// by source_value(); NaN reads as 0.
struct SourceValues {
  float joystick_x = 0.0f;  ///< [-1, 1]
  float joystick_y = 0.0f;  ///< [-1, 1]
  float velocity = 0.0f;    ///< [0, 1], normalized stroke speed
  float pressure = 0.0f;    ///< [0, 1]
  float blow = 0.0f;        ///< [0, 1], the blow level
  /// The microphone's level, low, mid and high bands, each [0, 1].
  std::array<float, 4> audio{};
};

/// s_m of [seed001 eq.5]–[seed001 eq.6]: the value of `source`, clamped to its range (see ModSource).
float source_value(ModSource source, const SourceValues& values);

/// One binding of a source to a target ([seed001 §4.4]).
struct Modulation {
  ModSource source = ModSource::kJoystickX;
  ModTarget target = ModTarget::kSize;
  float weight = 1.0f;  ///< w_m in [0, 1]
  /// A_m of [seed001 eq.5] for kSize [m], kDensity [(particles/m)^(1/3)] and kBlowStrength [factor];
  /// unused (and 0) for kColor.
  float offset = 0.0f;
  /// C_m of [seed001 eq.7] for kColor (sRGB, straight alpha); unused for the other targets.
  core::Rgba8 color{255, 255, 255, 255};
  constexpr bool operator==(const Modulation&) const = default;
};

/// Largest number of modulations a brush holds (menus and preset files).
inline constexpr std::size_t kMaxModulations = 16;

/// The name of one cell of the source → target matrix, as the "modulate" Command's name:
/// "<source>_to_<target>", e.g. "joystick_x_to_size", "mic_low_to_color".
std::string binding_name(ModSource source, ModTarget target);
/// The cell a binding_name() names; false for any other text.
bool parse_binding_name(std::string_view name, ModSource& source, ModTarget& target);

/// Sets the matrix cell (m.source, m.target) in `mods`: the first modulation of that cell
/// becomes `m` and any later one of it goes; a new cell is appended. A binding that does
/// nothing (weight 0, or offset 0 for a scalar target) removes the cell instead.
void set_binding(std::vector<Modulation>& mods, const Modulation& m);

/// [seed001 eq.5]: A = A_base + Σ_{m : target_m = target} s_m · w_m · A_m, summed in list order.
/// `target` must be a scalar target (not kColor). The result is not clamped; the brush clamps
/// it to the target's valid range.
float modulate(float base, ModTarget target, std::span<const Modulation> mods,
               const SourceValues& values);

/// A colour with float channels on the 0–255 scale of Rgba8 (r, g, b, a).
using ColorF = std::array<float, 4>;

/// [seed001 eq.6]–[seed001 eq.7] without rounding. Over the N modulations whose target is kColor and whose weight
/// is > 0 (the "active" ones; a weight-0 binding does not dilute the others):
///   α_m = |s_m| · w_m / N,  α_b = 1 − Σ α_m,  C = α_b · C_b + Σ α_m · C_m,
/// per channel including alpha, in list order. With N = 0 the result is C_b.
/// Since |s_m| ≤ 1 and w_m ≤ 1, Σ α_m ≤ 1, so C is a convex combination.
ColorF modulate_color_f(core::Rgba8 base, std::span<const Modulation> mods,
                        const SourceValues& values);

/// modulate_color_f() rounded to the nearest 8-bit value per channel (clamped to [0, 255]).
core::Rgba8 modulate_color(core::Rgba8 base, std::span<const Modulation> mods,
                           const SourceValues& values);

}  // namespace flowsculpt::sketch3d
