#pragma once
/// Command streams: timestamped core::Commands as JSON lines (docs/command-stream.md), and
/// session files, which are streams with their scene, time and actions in comment lines.
///
/// A scripted demo, a recorded session and a replay are the same file: one JSON object per
/// line, e.g.
///   {"t": 0.25, "cmd": "stroke_begin", "target": "control", "x": 0.1, "y": 0.2}
/// Blank lines and lines whose first non-blank character is '#' are comments. Each line is
/// parsed by the strict positioned reader (core/json_reader.hpp) and checked with the fields
/// and checks of session/commands.hpp: unknown, repeated and missing keys, wrong types,
/// out-of-range values and decreasing times are errors. Every error is one line,
/// "NAME:LINE:COL: FIELD: what":
///   demo.jsonl:7:41: value: 1.5 is out of range 0..1 for "viscosity"
///   demo.jsonl:3:9: syntax error: unexpected '"' in an object (expected ',' or '}')
/// LINE is the 1-based line of the file; COL the 1-based column (in code points) of the value
/// or key at fault, of the object's '{' for a missing key, and 1 for a problem of the whole
/// line (FIELD "line"). Nothing here throws or crashes, whatever the input. Writing is exact:
/// parse_command(to_json_line(c)) reproduces session::normalized(c) bit for bit.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"
#include "session/history.hpp"

namespace flowsculpt::io {

/// The longest line accepted [bytes], not counting its '\n' (1 MiB). Longer lines, comments
/// included, are an error.
inline constexpr std::size_t kMaxCommandLineBytes = std::size_t{1} << 20;
/// The deepest nesting of arrays and objects accepted on one line (the format needs 3).
inline constexpr int kMaxCommandJsonDepth = 64;
/// The most JSON values (numbers, strings, arrays, ...) accepted on one line; bounds the memory
/// of a line's tree. The format needs at most 3 per outline vertex plus 30.
inline constexpr std::size_t kMaxCommandJsonValues = std::size_t{1} << 16;

/// Parses one command line (no comments or blank lines: those are an error here). A single
/// trailing "\n" or "\r\n" is allowed. Errors read "<source_name>:<line_number>:<col>:
/// <field>: <what>". The ordering of times is not checked (that needs the previous line; see
/// parse_command_stream()). Never throws.
core::Result<core::Command> parse_command(std::string_view line_text,
                                          std::string_view source_name = "command",
                                          std::size_t line_number = 1);

/// Parses a whole stream: lines split at '\n' (a '\r' before it is dropped; a UTF-8 byte
/// order mark at the start is skipped), comments and blank lines skipped, every other line
/// parsed as by parse_command(), and t checked to be non-decreasing from line to line. Stops
/// at the first error. Never throws.
core::Result<std::vector<core::Command>> parse_command_stream(std::string_view text,
                                                              std::string_view source_name);

/// Reads and parses the stream file at `path` (any size; each line ≤ kMaxCommandLineBytes),
/// naming `path` in errors. Gives the same result as parse_command_stream() on the file's
/// bytes. A file that cannot be opened gives "<path>: cannot open file: <strerror>", one that
/// cannot be read "<path>: cannot read file: <strerror>". Never throws.
core::Result<std::vector<core::Command>> load_command_stream(const std::string& path);

/// One line of JSON (no trailing newline) with "t", "cmd" and exactly the fields of the kind,
/// in the order of docs/command-stream.md, e.g.
///   {"t": 0.25, "cmd": "stroke_begin", "target": "control", "x": 0.1, "y": 0.2}
/// The optional "joy", "pressure" and "color" are written only when they differ from their
/// default 0 in bits (so -0.0 is written, and a read of the line gives the same bits back).
/// Numbers are written in the shortest form that reads back to the same bits (floats at most
/// 9 significant digits, doubles 17); -0 is written as -0.0. A non-finite number is written
/// as null, which the reader rejects (session::validate_command() catches it first).
std::string to_json_line(const core::Command& command);

/// Writes `commands` as a stream file, one to_json_line() per line, atomically (through
/// core::write_file_atomic: `path` holds either its old content or the whole new stream).
/// Every command is checked first (session::validate_command() and non-decreasing t); on a
/// bad one nothing is written and the error reads "<path>: command <n>: <field>: <what>"
/// (n 1-based).
core::Status save_command_stream(const std::string& path, std::span<const core::Command> commands);

// --- Session files -----------------------------------------------------------------------------

/// Writes a session file atomically: a Command stream whose comment lines carry the rest —
///   # scene: scenes/heart.json      (first line)
///   # time: 12.5                    (second line: the simulated time reached [s])
///   # action                        (before the first Command of each action)
/// — so any stream reader (load_command_stream, Player) reads its Commands. Errors name the
/// path and the bad command ("<path>: command <n>: <field>: <what>") or the write.
core::Status save_session(const std::string& path, const session::Session& session);

/// Reads a session file. Errors are one line naming the file, line and column:
/// "<path>:1:1: scene: expected '# scene: <file>' as the first line", "<path>:2:1: time: …",
/// or the Command stream's own errors ("<path>:7:30: value: …"); "<path>: cannot open file:
/// <strerror>". A plain Command stream (no scene line) is refused. Never throws.
core::Result<session::Session> load_session(const std::string& path);

}  // namespace flowsculpt::io
