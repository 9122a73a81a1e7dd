#pragma once
/// Command streams: timestamped core::Commands as JSON lines (docs/command-stream.md).
///
/// A scripted demo, a recorded session and a replay are the same file: one JSON object per
/// line, e.g.
///   {"t": 0.25, "cmd": "stroke_begin", "target": "control", "x": 0.1, "y": 0.2}
/// Blank lines and lines whose first non-blank character is '#' are comments. The reader is
/// strict (unknown keys, missing keys, wrong types, out-of-range values and decreasing times
/// are errors) and every error is one line:
///   demo.jsonl:7: value: 1.5 is out of range 0..1 for "viscosity"
///   demo.jsonl:3:17: syntax error: unexpected '}'; expected '[', '{', or a literal
/// (lines 1-based; the column is the 1-based byte of the line at which the JSON parser
/// stopped, i.e. the end of the offending token). Nothing here throws or crashes, whatever the
/// input. Writing is exact: parse_command(to_json_line(c)) reproduces normalized(c) bit for
/// bit.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"

namespace flowsculpt::session {

/// The longest line accepted [bytes], not counting its '\n' (1 MiB). Longer lines, comments
/// included, are an error.
inline constexpr std::size_t kMaxCommandLineBytes = std::size_t{1} << 20;
/// The deepest nesting of arrays and objects accepted on one line (the format needs 3).
inline constexpr int kMaxCommandJsonDepth = 64;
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

/// Parses one command line (no comments or blank lines: those are an error here). A single
/// trailing "\n" or "\r\n" is allowed. Errors read "<source_name>:<line_number>: <field>:
/// <what>" or, for JSON syntax, "<source_name>:<line_number>:<column>: syntax error: <what>".
/// The ordering of times is not checked (that needs the previous line; see
/// parse_command_stream()). Never throws.
core::Result<core::Command> parse_command(std::string_view line_text,
                                          std::string_view source_name = "command",
                                          std::size_t line_number = 1);

/// Parses a whole stream: lines split at '\n' (a '\r' before it is dropped; a UTF-8 byte
/// order mark at the start is skipped), comments and blank lines skipped, every other line
/// parsed as by parse_command(), and t checked to be non-decreasing from line to line. Stops
/// at the first error, which names `source_name` and the 1-based line. Never throws.
core::Result<std::vector<core::Command>> parse_command_stream(std::string_view text,
                                                              std::string_view source_name);

/// Reads and parses the stream file at `path` (any size; each line ≤ kMaxCommandLineBytes),
/// naming `path` in errors. Gives the same result as parse_command_stream() on the file's
/// bytes. A file that cannot be opened gives "<path>: cannot open: <strerror>", one that
/// cannot be read "<path>: cannot read: <strerror>". Never throws.
core::Result<std::vector<core::Command>> load_command_stream(const std::string& path);

/// Checks that a command would be written and read back unchanged (up to normalized()): a
/// known kind, a target allowed for it, finite values in range, a valid name (parameter or
/// preset), an outline of 3..kMaxOutlinePoints finite vertices when touch is on, a position
/// in range where the kind uses one (hand and erase: when on), a direction in range and not
/// all zero ([x, y] for emit), joystick components in [-1, 1], a pressure in [0, 1], an
/// emitter's width in (0, kMaxEmitWidth] and colour with alpha > 0 (or 0: none given), and
/// 0 ≤ t < ∞. The error
/// reads "<field>: <what>", e.g. `value: 1.5 is out of range 0..1 for "viscosity"` or
/// `pos[2]: nan is not a finite number`.
core::Status validate_command(const core::Command& command);

/// `command` with every field its kind does not use reset to its default (target kNone,
/// on false, value 0, point {0, 0}, no points, no name, position, direction and joystick
/// {0, ...}, pressure 0, width 0, rgba 0; a kind with "on" that is off keeps only "on": a
/// touch no outline, a hand or erase no position, an emit nothing else; an emit's direction
/// has z = 0). This is what a write and a read give back.
core::Command normalized(const core::Command& command);

/// One line of JSON (no trailing newline) with "t", "cmd" and exactly the fields of the kind,
/// in the order of docs/command-stream.md, e.g.
///   {"t": 0.25, "cmd": "stroke_begin", "target": "control", "x": 0.1, "y": 0.2}
/// The brush's optional "joy" and "pressure" are written only when they differ from their
/// default 0 in bits (so -0.0 is written, and a read of the line gives the same bits back).
/// Numbers are written in the shortest form that reads back to the same bits (floats at most
/// 9 significant digits, doubles 17); -0 is written as -0.0. A non-finite number is written
/// as null, which the reader rejects (validate_command() catches it first).
std::string to_json_line(const core::Command& command);

/// Writes `commands` as a stream file, one to_json_line() per line, atomically (through
/// io::write_file_atomic: `path` holds either its old content or the whole new stream).
/// Every command is checked first (validate_command() and non-decreasing t); on a bad one
/// nothing is written and the error reads "<path>: command <n>: <field>: <what>" (n 1-based).
core::Status save_command_stream(const std::string& path, std::span<const core::Command> commands);

/// The points [m] of the first stroke drawn with `target` in a stream (its begin and extends,
/// up to its end), e.g. the outline a demo draws; empty when there is none.
std::vector<core::Vec2> first_stroke(std::span<const core::Command> commands,
                                     core::CommandTarget target);
/// Every stroke drawn with `target`, in order (a ring's outline is two: even-odd filled).
std::vector<std::vector<core::Vec2>> strokes(std::span<const core::Command> commands,
                                             core::CommandTarget target);

/// The recording side of "a recorded session and a replay are the same thing": collects the
/// Commands applied to an engine, in order, and saves them as a stream file that
/// load_command_stream() reads back equal to commands().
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

  /// save_command_stream(path, commands()).
  core::Status save(const std::string& path) const;

 private:
  std::vector<core::Command> commands_;
};

}  // namespace flowsculpt::session
