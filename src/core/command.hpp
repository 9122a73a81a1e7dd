#pragma once
/// The Command: the one door into the engines (STYLE.md, "The shape of the house").
///
/// Every act of a person — a scripted demo, the mouse, pen, gamepad, the hand tracker, a
/// recorded session — becomes a timestamped Command. Engines take Commands and nothing else, so
/// a script, a recording and a replay are the same thing: applying the same Commands at the
/// same simulated times reproduces a run bit for bit.
///
/// The kinds follow the seven gesture commands of seed 000 (Table 1, [seed000 §4.1]–[seed000 §4.6]) plus the
/// parameter changes that any tool may make. Plain data; io/command_stream.hpp reads and
/// writes them as JSON lines (docs/command-stream.md).
#include <cstddef>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.hpp"
#include "core/names.hpp"

namespace flowsculpt::core {

enum class CommandKind : std::uint8_t {
  /// Start a trajectory at `point` [m]. `target` = kControl: draws control particles (seed 000
  /// [seed000 §4.1], fluid shape control); kLasso: draws a range outline ([seed000 §4.3], range specification).
  kStrokeBegin,
  kStrokeExtend,  ///< add `point` [m] to the open trajectory
  kStrokeEnd,     ///< close the open trajectory (control: a new control-particle set; lasso: the pending range)
  kAttract,       ///< `on`: attraction to the control particles is active (left hand clenched, [seed000 §4.1])
  kFlow,          ///< `value` = hand speed [m/s] ≥ 0: flow along the control particles ([seed000 §4.2]); 0 stops it
  kSelect,        ///< `target` = kFluid | kControl: select what lies inside the pending lasso ([seed000 §4.3])
  kScale,         ///< `on` = true: selected control particles narrow toward their centroid; false: stop ([seed000 §4.4])
  kViscosityBegin,///< viscosity control starts ([seed000 §4.5]); `value` = ν_max [m²/s], latched now
  kViscosity,     ///< `value` = normalized thumb–index distance s in [0, 1]: ν = s · ν_max ([seed000 §4.5])
  kTouch,         ///< `on`: the hand outline `points` [m] collides with the fluid; repeated to move it ([seed000 §4.6])
  kReset,         ///< back to the initial condition, bit for bit (Table 1, command 2)
  kSetParam,      ///< parameter `name` = `value` (see docs/command-stream.md for the names)

  // The 3D sketch of seed 001 ([seed001 §4.2]–[seed001 §4.6]). Positions and directions are `position`,
  // `direction` [m]; the brush's modulation sources ([seed001 §4.4]) are `joystick` and `pressure`.
  kBrushBegin,   ///< a brush stroke starts with the tip at `position`, pointing along `direction`
  kBrushExtend,  ///< the next tip sample of the open stroke (same fields)
  kBrushEnd,     ///< the open stroke ends
  kHand,         ///< `on`: the hand sphere at `position` pushes particles ([seed001 eq.2]); repeated to move it
  /// `value` = blow level ≥ 0 (0 stops): the cone from apex `position` along `direction`
  /// ([seed001 eq.3]); `joystick`, `pressure` and `audio` are the modulation sources now (the
  /// blow strength target follows them while blowing).
  kBlow,
  kErase,        ///< `on`: the eraser sphere at `position` removes what it touches ([seed001 §4.5.3]); repeated to move it
  kFreeze,       ///< `on`: every existing particle freezes ([seed001 §4.6]); off: all thaw
  kPause,        ///< `on`: diffusion and interaction pause; drawing and erasing still work ([seed001 §4.6])
  kPreset,       ///< load the preset `name` (presets/<name>.json): brush, fluid and tool settings

  // The 2D liquid again (kept last so that the values above stay as they were).
  /// `on`: an emitter (a nozzle) pours liquid: its centre is `point` [m], it points along
  /// `direction` (x, y; z = 0; any length > 0), the liquid leaves it at `value` [m/s] > 0
  /// across `width` [m] in the colour `rgba` (0: the scene's fluid colour); repeated to move
  /// or change it. Off: it stops (docs/command-stream.md, "emit").
  kEmit,
  /// Symmetric drawing (core/symmetry.hpp): every later brush stroke (3D) or control stroke
  /// (2D) is drawn again once per copy: `mirror` planes through the centre `position` [m] and
  /// radial `value`-fold rotation (1 … 24; 1: none) about the axis `direction` through it (a
  /// 2D scene rotates about z and uses position x, y). Mirror 0 and value 1: symmetry off.
  kSymmetry,

  // The 3D sketch's modulation matrix and colour tools (issue 17; after kEmit, so that the
  // values above stay as they were).
  /// Sets one cell of the brush's source → target matrix ([seed001 §4.4]): `name` is
  /// "<source>_to_<target>" (sketch3d::binding_name), `value` its amount (the offset A_m of
  /// [seed001 eq.5] for a scalar target; the weight w_m in [0, 1] for "color", whose target
  /// colour is `rgba`); an amount of 0 removes the binding.
  kModulate,
  /// `on`: the recolour brush at `position` repaints what lies inside the brush sphere towards
  /// the brush colour by `value` (strength in [0, 1]); repeated to move it.
  kRecolor,
  /// The whole sketch's colours turn by `hsb` (hue degrees, saturation and brightness scale;
  /// sketch3d/colour.hpp).
  kAdjustColor,
};

/// The most hands the engines track at once (hand ids 0 … kMaxHands − 1 in "hand" and
/// "touch"): a person's two.
inline constexpr std::size_t kMaxHands = 2;

/// What a stroke draws or a selection picks.
enum class CommandTarget : std::uint8_t {
  kNone,
  kControl,  ///< control particles
  kLasso,    ///< a range outline (strokes only)
  kFluid,    ///< fluid particles (selection only)
};

struct Command {
  double t = 0.0;  ///< simulated time [s] at which the command applies, ≥ 0, non-decreasing in a stream
  CommandKind kind = CommandKind::kReset;
  CommandTarget target = CommandTarget::kNone;
  bool on = false;
  float value = 0.0f;
  Vec2 point{};                ///< kStroke*: a trajectory point; kEmit: the nozzle centre [m]
  std::vector<Vec2> points{};  ///< kTouch: the hand outline polygon (≥ 3 vertices when on)
  std::string name{};        ///< kSetParam: the parameter's name; kPreset: the preset's name
  Vec3 position{};           ///< 3D kinds: brush tip, hand, eraser centre or cone apex [m]
  /// kBrush*: pointing direction; kBlow: cone axis; kEmit: nozzle direction (x, y; z = 0).
  /// Any length > 0.
  Vec3 direction{};
  Vec2 joystick{};           ///< kBrush*, kBlow: modulation sources joystick X, Y in [−1, 1] ([seed001 §4.4])
  float pressure = 0.0f;     ///< kBrush*, kBlow: pen pressure in [0, 1] ([seed001 §4.4])
  float width = 0.0f;        ///< kEmit: nozzle width [m], > 0 while on
  /// kHand, kTouch: which hand, 0 … kMaxHands − 1 (optional in a stream, default 0: streams
  /// from before two hands hold only hand 0). Hands are independent: one off leaves the other.
  std::uint8_t hand = 0;
  std::uint8_t mirror = 0;   ///< kSymmetry: the mirror planes, core::kMirrorX | kMirrorY | kMirrorZ bits
  std::uint32_t rgba = 0;    ///< kEmit: poured colour (packed Rgba8, alpha > 0); 0: the scene's; kModulate: C_m
  /// kBrush*, kBlow: the microphone's level and low, mid, high bands, each in [0, 1] (the
  /// music sources of the modulation matrix; input/audio/music_levels.hpp).
  std::array<float, 4> audio{};
  /// kAdjustColor: hue turn [degrees, -180..180], saturation and brightness scale − 1 [-1..1].
  Vec3 hsb{};

  bool operator==(const Command&) const = default;
};

/// The stable spelling of each kind in files and messages ("stroke_begin", "attract", ...).
inline constexpr Named<CommandKind> kCommandKindNames[] = {
    {CommandKind::kStrokeBegin, "stroke_begin"},
    {CommandKind::kStrokeExtend, "stroke_extend"},
    {CommandKind::kStrokeEnd, "stroke_end"},
    {CommandKind::kAttract, "attract"},
    {CommandKind::kFlow, "flow"},
    {CommandKind::kSelect, "select"},
    {CommandKind::kScale, "scale"},
    {CommandKind::kViscosityBegin, "viscosity_begin"},
    {CommandKind::kViscosity, "viscosity"},
    {CommandKind::kTouch, "touch"},
    {CommandKind::kReset, "reset"},
    {CommandKind::kSetParam, "set"},
    {CommandKind::kBrushBegin, "brush_begin"},
    {CommandKind::kBrushExtend, "brush_extend"},
    {CommandKind::kBrushEnd, "brush_end"},
    {CommandKind::kHand, "hand"},
    {CommandKind::kBlow, "blow"},
    {CommandKind::kErase, "erase"},
    {CommandKind::kFreeze, "freeze"},
    {CommandKind::kPause, "pause"},
    {CommandKind::kPreset, "preset"},
    {CommandKind::kEmit, "emit"},
    {CommandKind::kSymmetry, "symmetry"},
    {CommandKind::kModulate, "modulate"},
    {CommandKind::kRecolor, "recolor"},
    {CommandKind::kAdjustColor, "adjust_color"}};
static_assert(names_every_value(kCommandKindNames, CommandKind::kAdjustColor));

/// The name of a kind in kCommandKindNames.
std::string_view to_string(CommandKind kind);
std::string_view to_string(CommandTarget target);

}  // namespace flowsculpt::core
