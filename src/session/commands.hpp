#pragma once
/// What a Command may hold, whatever carries it: the fields of each kind, their ranges and the
/// checks behind validate_command(), normalized(), the recorder and the strokes of a stream.
/// io/command_stream.hpp reads and writes Commands as JSON lines (docs/command-stream.md) with
/// these fields as its keys and these checks, so a message names the same field either way:
///   value: 1.5 is out of range 0..1 for "viscosity"
///   pos[2]: nan is not a finite number
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"

namespace flowsculpt::session {

/// The most vertices a touch outline may have; the fewest is 3.
inline constexpr std::size_t kMaxOutlinePoints = 4096;
/// The largest coordinate magnitude accepted for x, y, outline vertices and the components of
/// pos and dir [m].
inline constexpr float kMaxCoordinate = 1.0e4f;
/// The largest hand speed accepted by "flow" [m/s].
inline constexpr float kMaxFlowSpeed = 100.0f;
/// The largest ν_max accepted by "viscosity_begin" [m²/s].
inline constexpr float kMaxViscosity = 1.0f;
/// The longest parameter name accepted by "set" [bytes].
inline constexpr std::size_t kMaxParamNameBytes = 64;
/// The largest blow level accepted by "blow".
inline constexpr float kMaxBlowLevel = 100.0f;
/// The largest nozzle speed accepted by "emit" [m/s].
inline constexpr float kMaxEmitSpeed = 100.0f;
/// The widest nozzle accepted by "emit" [m] (the largest container side).
inline constexpr float kMaxEmitWidth = 1000.0f;
/// The longest preset name accepted by "preset" [bytes].
inline constexpr std::size_t kMaxPresetNameBytes = 64;

// ------------------------------------------------------------------------------------------
// The fields of a Command besides t and its kind, as bits of a field set.

enum Field : unsigned {
  kFTarget = 1u << 0,
  kFName = 1u << 1,
  kFX = 1u << 2,  ///< Command::point.x
  kFY = 1u << 3,  ///< Command::point.y
  kFOn = 1u << 4,
  kFValue = 1u << 5,
  kFOutline = 1u << 6,    ///< Command::points
  kFPos = 1u << 7,        ///< Command::position
  kFDir = 1u << 8,        ///< Command::direction
  kFJoy = 1u << 9,        ///< Command::joystick (optional, default [0, 0])
  kFPressure = 1u << 10,  ///< Command::pressure (optional, default 0)
  kFWidth = 1u << 11,     ///< Command::width
  kFColor = 1u << 12,     ///< Command::rgba (optional, default 0: the scene's colour)
  kFHand = 1u << 13,      ///< Command::hand (optional, default 0; kept while "on" is false)
  kFMirror = 1u << 14,    ///< Command::mirror (optional, default 0: no plane), "xz" in a stream
  kFAudio = 1u << 15,     ///< Command::audio (optional, default [0, 0, 0, 0])
  kFHsb = 1u << 16,       ///< Command::hsb
};

/// Every field with its name (a stream line's key, the field in messages), in the order
/// fields are written and checked.
inline constexpr std::array<std::pair<Field, std::string_view>, 17> kFieldNames = {{
    {kFTarget, "target"},
    {kFName, "name"},
    {kFX, "x"},
    {kFY, "y"},
    {kFOn, "on"},
    {kFValue, "value"},
    {kFOutline, "outline"},
    {kFPos, "pos"},
    {kFDir, "dir"},
    {kFJoy, "joy"},
    {kFPressure, "pressure"},
    {kFWidth, "width"},
    {kFColor, "color"},
    {kFHand, "hand"},
    {kFMirror, "mirror"},
    {kFAudio, "audio"},
    {kFHsb, "hsb"},
}};

/// The fields that may be left out: they then hold their default, and a writer leaves them
/// out when they equal it in bits.
inline constexpr unsigned kOptionalFields =
    kFJoy | kFPressure | kFColor | kFHand | kFMirror | kFAudio;

/// The fields of a kind (docs/command-stream.md, "Kinds and fields"); 0 for an unknown kind.
unsigned fields_of(core::CommandKind kind);

/// The fields `c` carries: a kind with "on" has its other fields (touch: outline; hand,
/// erase: pos; emit: x, y, value, dir, width, color) only while "on" is true, except the
/// hand id of touch and hand, which says which hand lets go.
unsigned live_fields(const core::Command& c);

/// How many components "dir" has: 2 ([x, y]) for emit, else 3 ([x, y, z]).
std::size_t dir_size(core::CommandKind kind);

/// "stroke_begin, stroke_extend, ..., emit": every kind, for messages.
std::string kind_list();

/// What a field holds, for "missing" and "wrong type" messages, e.g. "true or false" or
/// "hand speed in m/s, 0..100".
std::string field_expectation(Field f, core::CommandKind kind);

/// The target named `name` among the two that `kind` accepts (stroke_begin: control, lasso;
/// select: fluid, control), or kNone.
core::CommandTarget target_named(core::CommandKind kind, std::string_view name);

// ------------------------------------------------------------------------------------------
// Checks. Each returns why a value is not valid, or "" when it is. Numbers are taken as
// doubles: a number as read from a file before it is rounded to a float (so 1e300 or a
// direction of 1e-50 is caught), or a Command's float (shown as the float it is).

/// t: finite and >= 0 [s].
std::string time_problem(double t);
/// A number of field `f` (x, y, value, a component of outline, pos, dir or joy, pressure,
/// width) for `kind`: finite, in its range, and not 0 once rounded where 0 is refused.
std::string number_problem(core::CommandKind kind, Field f, double v);
/// A direction ([x, y] or [x, y, z]) whose components passed number_problem(): not all zero,
/// also once rounded to floats.
std::string direction_problem(std::span<const double> d);
/// Component i of an "hsb" that passed number_problem() (which holds the hue, i = 0, to
/// -180..180): saturation (1) and brightness (2) in -1..1.
std::string hsb_problem(std::size_t i, double v);
/// A target name for `kind` (see target_named()).
std::string target_problem(core::CommandKind kind, std::string_view name);
/// A parameter name ("set": [a-z_][a-z0-9_]*) or preset name ("preset": [a-z_][a-z0-9_-]*),
/// 1..64 bytes.
std::string name_problem(core::CommandKind kind, std::string_view name);
/// The vertex count of an outline while "on" is true: 3..kMaxOutlinePoints.
std::string outline_size_problem(std::size_t n);
/// A packed colour: 0 (none: the scene's) or alpha > 0.
std::string color_problem(std::uint32_t rgba);
/// Mirror planes: bits of core::kMirrorAll only.
std::string mirror_problem(unsigned mirror);
/// "xz" for kMirrorX | kMirrorZ ("" for none): the spelling in a stream.
std::string mirror_text(std::uint8_t mirror);
/// The bits of a spelling: each of x, y, z at most once, in any order; false when it is not one.
bool mirror_from_text(std::string_view text, std::uint8_t& mirror);
/// A t earlier than the one before it (`previous` names where that is: "line 4"), or "".
std::string order_problem(double t, double previous_t, const std::string& previous);

/// Checks that a command would be written and read back unchanged (up to normalized()): a
/// known kind, a target allowed for it, finite values in range, a valid name (parameter or
/// preset), an outline of 3..kMaxOutlinePoints finite vertices when touch is on, a position
/// in range where the kind uses one (hand and erase: when on), a direction in range and not
/// all zero ([x, y] for emit), joystick components in [-1, 1], a pressure in [0, 1], an
/// emitter's width in (0, kMaxEmitWidth] and colour with alpha > 0 (or 0: none given), and
/// 0 ≤ t < ∞. The error reads "<field>: <what>", e.g. `value: 1.5 is out of range 0..1 for
/// "viscosity"` or `pos[2]: nan is not a finite number`.
core::Status validate_command(const core::Command& command);

/// `command` with every field its kind does not use reset to its default (target kNone,
/// on false, value 0, point {0, 0}, no points, no name, position, direction and joystick
/// {0, ...}, pressure 0, width 0, rgba 0; a kind with "on" that is off keeps only "on": a
/// touch no outline, a hand or erase no position, an emit nothing else; an emit's direction
/// has z = 0). This is what a write and a read give back.
core::Command normalized(const core::Command& command);

/// The points [m] of the first stroke drawn with `target` in a stream (its begin and extends,
/// up to its end), e.g. the outline a demo draws; empty when there is none.
std::vector<core::Vec2> first_stroke(std::span<const core::Command> commands,
                                     core::CommandTarget target);
/// Every stroke drawn with `target`, in order (a ring's outline is two: even-odd filled).
std::vector<std::vector<core::Vec2>> strokes(std::span<const core::Command> commands,
                                             core::CommandTarget target);

/// The recording side of "a recorded session and a replay are the same thing": collects the
/// Commands applied to an engine, in order; io::save_command_stream(path, commands()) writes
/// them as a stream that io::load_command_stream() reads back equal.
class CommandRecorder {
 public:
  /// Appends normalized(command). Refuses (and records nothing) a command that fails
  /// validate_command() or whose t is earlier than the last recorded one; the error reads
  /// "command <n>: <field>: <what>" with n the 1-based index it would have had.
  core::Status record(const core::Command& command);

  /// Everything recorded so far, oldest first.
  const std::vector<core::Command>& commands() const { return commands_; }

  /// Forgets everything recorded.
  void clear() { commands_.clear(); }

 private:
  std::vector<core::Command> commands_;
};

}  // namespace flowsculpt::session
