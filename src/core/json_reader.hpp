#pragma once
/// The strict, positioned JSON reader (and the writer's number and colour text) for every file
/// a person writes: scenes, sketch scenes, presets, command streams, Leap recordings. It lives
/// in core because readers in several layers use it (io's file formats, command streams among
/// them; input's recordings); it knows nothing of any one format.
///
/// Why a parser of our own: nlohmann::json 3.11 reports a byte offset only for syntax errors
/// (json_sax::parse_error); keys and values carry no positions (JSON_DIAGNOSTIC_POSITIONS came
/// in 3.12), and recovering them by counting what its lexer has consumed depends on its
/// look-ahead. The strict RFC 8259 parser here records the line and column of every key and
/// value, bounds size, depth and value count, and reports every problem as one line.
///
/// A reader walks the Node tree with the schema helpers below (Obj, number_in, color, ...);
/// each of them throws `Failure` on the first problem, and read_document() turns that into
/// the one-line error "NAME:LINE:COL: FIELD: what". No exception leaves read_document().
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <initializer_list>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/math.hpp"
#include "core/names.hpp"

namespace flowsculpt::core::json {

// ------------------------------------------------------------------------------------------
// Text for error messages: everything that echoes input is made printable and short, so that
// a message stays one line whatever the file holds.

/// Escapes control characters and shortens to at most `max_len` bytes (on a UTF-8 boundary).
std::string printable(std::string_view s, std::size_t max_len = std::string_view::npos);

/// Shortest round-trip text of a number for messages: plain digits for everyday magnitudes
/// (0.0001, 1000000, 2.5), exponent notation only beyond them (1e+30).
std::string fmt(double v);
std::string fmt(float v);
std::string fmt(core::Vec2 v);  ///< "[x, y]"
std::string fmt(core::Vec3 v);  ///< "[x, y, z]"

/// strerror-like text of an errno value ("No such file or directory").
std::string errno_text(int err);

// ------------------------------------------------------------------------------------------
// The JSON tree: every key and value knows where it starts in the file.

/// A 1-based line and column; the column counts code points (UTF-8 lead bytes).
struct Pos {
  std::uint32_t line = 1;
  std::uint32_t col = 1;
};

/// A failure on the way; caught in read_document(). `text` is "FIELD: what" or
/// "syntax error: ...".
struct Failure {
  Pos pos;
  bool has_pos = true;
  std::string text;
};

enum class Kind : std::uint8_t { kNull, kBool, kNumber, kString, kArray, kObject };

struct Member;

struct Node {
  Kind kind = Kind::kNull;
  bool boolean = false;
  Pos pos;
  std::string_view raw;         ///< numbers: the token exactly as written (points into the text)
  std::string str;              ///< strings: the decoded value (UTF-8)
  std::vector<Node> items;      ///< arrays
  std::vector<Member> members;  ///< objects, in document order
};

struct Member {
  std::string key;
  Pos pos;  ///< of the key's opening quote
  Node value;
};

/// Bounds on what one document may hold.
struct Limits {
  std::size_t max_bytes;   ///< of the text (checked by read_document() and read_file())
  int max_depth;           ///< nesting of arrays and objects
  std::size_t max_values;  ///< numbers, strings, arrays, ... in all; bounds memory
};

/// Parses strict RFC 8259 JSON: no comments, no trailing commas, no NaN or Infinity, no
/// leading zeros, valid UTF-8 only, escapes checked (surrogate pairs combined, lone surrogates
/// refused). Accepts and skips a leading UTF-8 byte order mark (columns start after it).
/// Throws Failure ("syntax error: ...") on the first problem. `text` must outlive the tree
/// (Node::raw points into it). Does not check limits.max_bytes.
Node parse_document(std::string_view text, const Limits& limits);

// ------------------------------------------------------------------------------------------
// Reading a schema from the tree. Every check names the field by its path in the file
// ("fluid[2].box.min[0]") and points at the value (or, for key errors, at the key).

[[noreturn]] void fail(Pos pos, const std::string& field, const std::string& what);

/// "null", "a boolean", "a number", "a string", "an array", "an object".
std::string_view kind_name(Kind k);

/// "FIELD: wrong type: got KIND (expected EXPECTED)" at the value.
[[noreturn]] void fail_type(const Node& n, const std::string& field, const std::string& expected);

/// "path[i]".
std::string index_path(const std::string& path, std::size_t i);

/// An object of the schema: checks the type, refuses unknown keys (suggesting the nearest
/// allowed key when one is close) and repeated keys, each at the key.
class Obj {
 public:
  /// `path` is the object's field path ("" for the top level); `keys` the allowed keys.
  Obj(const Node& n, std::string path, std::initializer_list<const char*> keys,
      const std::string& expected);
  /// The same with keys known only at run time (a preset section's come from its parameter
  /// table); they must outlive the Obj.
  Obj(const Node& n, std::string path, std::vector<std::string_view> keys,
      const std::string& expected);

  /// The value of `key`, or nullptr when absent. `key` must be one of the allowed keys.
  const Node* get(std::string_view key) const;

  /// The value of a required key; a missing key is reported at the object's opening brace.
  const Node& require(std::string_view key, const std::string& expected) const;

  /// The field path of a member: "path.key" (or "key" at the top level).
  std::string child(std::string_view key) const;
  const Node& node() const { return node_; }

 private:
  std::string display_path() const;
  std::string unknown_key_hint(const std::string& key) const;

  const Node& node_;
  std::string path_;
  std::vector<std::string_view> keys_;
  std::vector<const Node*> found_;
};

/// A number read both as a double (for range checks) and as the float nearest to the text
/// (what is stored; reading the text straight into a float keeps to_json round trips exact).
struct Num {
  double d = 0.0;
  float f = 0.0f;
};

/// Any number that fits a float (a number too small to represent reads as 0).
Num number(const Node& n, const std::string& field, const std::string& expected);
/// Any number that fits a double (a number too small to represent reads as 0), as read.
double number_double(const Node& n, const std::string& field, const std::string& expected);

/// The number as the nearest double however large or small: ±infinity beyond the double range,
/// ±0 below it (as strtod reads it). For readers that bound values themselves (Leap frames).
double to_double(const Node& n, const std::string& field);

enum class Lo { kClosed, kOpen };

/// A number in [lo, hi] (or (lo, hi] with Lo::kOpen); `unit` follows the range in messages.
Num number_value_in(const Node& n, const std::string& field, double lo, double hi,
                    Lo lo_kind = Lo::kClosed, const char* unit = "");
float number_in(const Node& n, const std::string& field, double lo, double hi,
                Lo lo_kind = Lo::kClosed, const char* unit = "");

/// A whole number in [lo, hi] (read through a double: exact for |n| < 2^53).
int integer_in(const Node& n, const std::string& field, int lo, int hi);

/// A whole number in [lo, hi], decided exactly on the text (so 9007199254740993 is not
/// taken for 2^53, and 1.5e1 is not whole): "7", "7.0" and "7e0" are all 7.
std::uint64_t uinteger_in(const Node& n, const std::string& field, std::uint64_t lo,
                          std::uint64_t hi);

/// true or false.
bool boolean(const Node& n, const std::string& field);

/// A string (any UTF-8 text).
const std::string& string_value(const Node& n, const std::string& field,
                                const std::string& expected);

/// "FIELD: unknown WHAT "S" (expected EXPECTED)" at the string `n`.
[[noreturn]] void fail_unknown(const Node& n, const std::string& field, std::string_view what,
                               const std::string& expected);

/// A string that `table` names, as the value it names; any other string fails with
/// "unknown WHAT "s" (expected one of a, b, c)".
template <class E, std::size_t N>
E named(const Node& n, const std::string& field, const Named<E> (&table)[N],
        std::string_view what = "value") {
  const std::string expected = "one of " + name_list(table);
  if (const std::optional<E> v = value_named(table, string_value(n, field, expected))) {
    return *v;
  }
  fail_unknown(n, field, what, expected);
}

/// An array [x, y] with each component in [-limit, limit]; `what` leads the expected text
/// ("a point in metres" gives "a point in metres [x, y]").
core::Vec2 vec2(const Node& n, const std::string& field, double limit, const char* what);
/// An array [x, y, z] with each component in [-limit, limit].
core::Vec3 vec3(const Node& n, const std::string& field, double limit, const char* what);

/// An image size [width, height] in pixels, each a whole number in [16, 8192].
struct PixelSize {
  int w = 0;
  int h = 0;
};
PixelSize pixel_size(const Node& n, const std::string& field);

inline constexpr const char* kColorExpected =
    "\"#rrggbb\", \"#rrggbbaa\" or [r, g, b] / [r, g, b, a] in 0..255";

/// "#rrggbb", "#rrggbbaa" (hex, any case) or [r, g, b] / [r, g, b, a] in 0..255.
core::Rgba8 color(const Node& n, const std::string& field);

/// Reads "#rrggbb" or "#rrggbbaa" (hex, any case; alpha 255 when left out) into `out`; false
/// (and `out` unchanged) when `s` is neither. Shared with the command-stream reader.
bool hex_color(std::string_view s, core::Rgba8& out);

// ------------------------------------------------------------------------------------------
// Whole documents and files.

/// "NAME:LINE:COL: TEXT" (or "NAME: TEXT" for a failure without a position); `name` must be
/// printable already.
std::string failure_message(const std::string& name, const Failure& f);

/// "16 MiB" for a size that is a whole number of MiB, else "N bytes".
std::string size_text(std::size_t bytes);

/// Checks the size, parses `text` and hands the tree to `read(root, name)`, which returns a
/// core::Result<T> (or throws Failure via the helpers above). Every failure becomes one line
/// starting with printable(name_for_errors); `what` names the document in the rare messages
/// that have no field ("out of memory while reading WHAT"). Never throws.
template <class T, class Read>
core::Result<T> read_document(std::string_view text, const std::string& name_for_errors,
                              const Limits& limits, const char* what, Read&& read) {
  const std::string name = printable(name_for_errors);
  try {
    if (text.size() > limits.max_bytes) {
      return core::Error{name + ": file too large: " + std::to_string(text.size()) +
                         " bytes (expected at most " + size_text(limits.max_bytes) + ")"};
    }
    const Node root = parse_document(text, limits);
    return std::forward<Read>(read)(root, name);
  } catch (const Failure& f) {
    return core::Error{failure_message(name, f)};
  } catch (const std::bad_alloc&) {
    return core::Error{name + ": out of memory while reading " + what};
  } catch (const std::exception& e) {
    return core::Error{name + ": cannot read " + what + ": " + printable(e.what(), 200)};
  }
}

/// The whole file at `path`, at most `max_bytes`. Errors name the file printably:
/// "NAME: cannot open file: ...", "NAME: cannot read file: ...",
/// "NAME: file too large (expected at most 16 MiB)".
core::Result<std::string> read_file(const std::string& path, std::size_t max_bytes);
/// A reader's load_X: the file at `path` (at most `max_bytes`, read by read_file) handed to
/// `parse(text, path)`, which returns a core::Result.
template <class Parse>
auto load_file(const std::string& path, std::size_t max_bytes, Parse&& parse)
    -> decltype(parse(std::string_view{}, path)) {
  core::Result<std::string> text = read_file(path, max_bytes);
  if (!text.ok()) {
    return text.error();
  }
  return std::forward<Parse>(parse)(text.value(), path);
}
/// Calls chunk(bytes) for the file at `path` in order, 64 KiB at a time (EINTR retried), until
/// the end or until chunk returns an error, which is returned. Errors name the file as `name`
/// ("NAME: cannot open file: …", "NAME: cannot read file: …"). read_file and the command
/// stream's line reader both read through it.
core::Status read_chunks(const std::string& path, const std::string& name,
                         const std::function<core::Status(std::string_view)>& chunk);

// ------------------------------------------------------------------------------------------
// Writing.

/// Appends `s` as a JSON string: escapes quotes, backslashes and control characters; copies
/// valid UTF-8 and replaces invalid bytes with U+FFFD so the file stays readable.
void put_string(std::string& out, std::string_view s);

/// The shortest text that reads back to the same float; "null" for NaN and infinities.
std::string num(float f);
std::string vec(core::Vec2 v);  ///< "[x, y]"
std::string vec(core::Vec3 v);  ///< "[x, y, z]"

/// "\"#rrggbb\"", or "\"#rrggbbaa\"" when not opaque (with the quotes).
std::string color_text(core::Rgba8 c);

}  // namespace flowsculpt::core::json
