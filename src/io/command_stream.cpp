#include "io/command_stream.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <new>
#include <type_traits>
#include <utility>

#include "core/atomic_file.hpp"
#include "core/json_reader.hpp"
#include "session/commands.hpp"

// Each line is parsed by core::json::parse_document() (the line is the whole document, so
// the reader's column is the line's) and read field by field with the checks of
// session/commands.hpp. Failures are thrown — core::json::Failure by the reader and the
// schema helpers, core::Error with the whole message once the line number is added — and
// caught in the public functions: none leaves this file.

namespace flowsculpt::io {
namespace json = core::json;
namespace {

using core::Command;
using core::CommandKind;
using json::fail;
using json::fail_type;
using json::Kind;
using json::Node;
using session::Field;
using enum session::Field;

constexpr json::Limits kLimits{kMaxCommandLineBytes, kMaxCommandJsonDepth, kMaxCommandJsonValues};
constexpr const char* kLineExpected = "an object {\"t\": ..., \"cmd\": ..., ...}";
constexpr const char* kTimeExpected = "simulated time in seconds >= 0";
constexpr const char* kVertexExpected = "a vertex [x, y] in metres";
constexpr std::string_view kBom = "\xEF\xBB\xBF";

std::string quoted(std::string_view s) {
  std::string out(1, '"');  // appended, not "\"" + ...: g++ 12 warns wrongly (-Wrestrict)
  out += json::printable(s, 80);
  out += '"';
  return out;
}

std::string for_kind(CommandKind kind) { return " for " + quoted(core::to_string(kind)); }

std::string name_of(Field f) {
  for (const auto& [field, name] : session::kFieldNames) {
    if (field == f) {
      return std::string(name);
    }
  }
  return "?";
}

// ------------------------------------------------------------------------------------------
// One line's JSON → one Command.

/// The line's "cmd".
CommandKind kind_of(const Node& root) {
  for (const json::Member& m : root.members) {
    if (m.key == "cmd") {
      return json::named(m.value, "cmd", core::kCommandKindNames, "command");
    }
  }
  fail(root.pos, "cmd", "missing required key (expected one of " + session::kind_list() + ")");
}

/// "t", "cmd" and the keys of the kind's fields.
std::vector<std::string_view> keys_of(CommandKind kind) {
  std::vector<std::string_view> keys = {"t", "cmd"};
  for (const auto& [f, name] : session::kFieldNames) {
    if (session::fields_of(kind) & f) {
      keys.push_back(name);  // literals: they outlive the Obj
    }
  }
  return keys;
}

/// What a number of field `f` is, in "wrong type" messages.
std::string number_expectation(Field f, CommandKind kind) {
  if (f & (kFX | kFY | kFOutline | kFPos | kFDir | kFWidth)) {
    return "a number in metres";
  }
  if (f == kFHand) return "a hand id, 0 or 1";
  if (f == kFAudio) {
    return "a number, 0..1";
  }
  return f == kFJoy ? "a number, -1..1" : session::field_expectation(f, kind);
}

/// Reads the object of one line as a Command of `kind`: unknown and repeated keys are refused
/// (json::Obj), then the fields in the order of session::kFieldNames.
class LineReader {
 public:
  LineReader(const Node& root, CommandKind kind)
      : kind_(kind), obj_(root, "", keys_of(kind), kLineExpected) {}

  Command read(json::Pos& t_pos) const {
    Command c;
    c.kind = kind_;
    const Node& t = obj_.require("t", kTimeExpected);
    c.t = json::number_double(t, "t", kTimeExpected);
    if (std::string p = session::time_problem(c.t); !p.empty()) {
      fail(t.pos, "t", p);
    }
    t_pos = t.pos;
    const unsigned fields = session::fields_of(kind_);
    if (fields & kFOn) {
      const Node& n = require(kFOn);
      if (n.kind != Kind::kBool) {
        fail_type(n, "on", session::field_expectation(kFOn, kind_));
      }
      c.on = n.boolean;
    }
    const unsigned live = session::live_fields(c);
    for (const auto& [f, name] : session::kFieldNames) {  // touch's outline: read_outline()
      if (const Node* n = (fields & ~live & f) && f != kFOutline ? get(f) : nullptr) {
        fail(n->pos, std::string(name),
             "must be absent" + for_kind(kind_) + " when \"on\" is false");
      }
    }
    if (live & kFTarget) {
      const Node& n = require(kFTarget);
      const std::string& s = json::string_value(n, "target", expectation(kFTarget));
      if (std::string p = session::target_problem(kind_, s); !p.empty()) {
        fail(n.pos, "target", p);
      }
      c.target = session::target_named(kind_, s);
    }
    if (live & kFName) {
      const Node& n = require(kFName);
      c.name = json::string_value(n, "name", expectation(kFName));
      if (std::string p = session::name_problem(kind_, c.name); !p.empty()) {
        fail(n.pos, "name", p);
      }
    }
    c.point.x = (live & kFX) ? float(number(require(kFX), "x", kFX)) : 0.0f;
    c.point.y = (live & kFY) ? float(number(require(kFY), "y", kFY)) : 0.0f;
    c.value = (live & kFValue) ? float(number(require(kFValue), "value", kFValue)) : 0.0f;
    if (fields & kFOutline) {
      read_outline(c);
    }
    if (live & kFPos) {
      std::array<double, 3> p{};
      numbers(require(kFPos), "pos", kFPos, expectation(kFPos), p);
      c.position = {float(p[0]), float(p[1]), float(p[2])};
    }
    if (live & kFDir) {
      const Node& n = require(kFDir);
      std::array<double, 3> d{};
      const std::span<double> given(d.data(), session::dir_size(kind_));
      numbers(n, "dir", kFDir, expectation(kFDir), given);
      if (std::string p = session::direction_problem(given); !p.empty()) {
        fail(n.pos, "dir", p);
      }
      c.direction = {float(d[0]), float(d[1]), float(d[2])};
    }
    if (const Node* n = (live & kFJoy) ? get(kFJoy) : nullptr) {
      std::array<double, 2> j{};
      numbers(*n, "joy", kFJoy, expectation(kFJoy), j);
      c.joystick = {float(j[0]), float(j[1])};
    }
    if (const Node* n = (live & kFPressure) ? get(kFPressure) : nullptr) {
      c.pressure = float(number(*n, "pressure", kFPressure));
    }
    c.width = (live & kFWidth) ? float(number(require(kFWidth), "width", kFWidth)) : 0.0f;
    if (const Node* n = (live & kFColor) ? get(kFColor) : nullptr) {
      const std::string expected = expectation(kFColor);
      const std::string& s = json::string_value(*n, "color", expected);
      core::Rgba8 rgba;
      if (!json::hex_color(s, rgba)) {
        fail(n->pos, "color", "invalid colour " + quoted(s) + " (expected " + expected + ")");
      }
      if (rgba.a == 0) {
        fail(n->pos, "color",
             quoted(s) + " has alpha 0, which is invisible (expected " + expected + ")");
      }
      c.rgba = rgba.packed();
    }
    if (const Node* n = (live & kFHand) ? get(kFHand) : nullptr) {
      c.hand = std::uint8_t(number(*n, "hand", kFHand));  // absent: hand 0 (older streams)
    }
    if (const Node* n = (live & kFMirror) ? get(kFMirror) : nullptr) {
      const std::string& s = json::string_value(*n, "mirror", expectation(kFMirror));
      if (!session::mirror_from_text(s, c.mirror)) {
        fail(n->pos, "mirror",
             "invalid planes " + quoted(s) + " (expected " + expectation(kFMirror) + ")");
      }
    }
    if (const Node* n = (live & kFAudio) ? get(kFAudio) : nullptr) {
      std::array<double, 4> a{};
      numbers(*n, "audio", kFAudio, expectation(kFAudio), a);
      c.audio = {float(a[0]), float(a[1]), float(a[2]), float(a[3])};
    }
    if (live & kFHsb) {
      const Node& n = require(kFHsb);
      std::array<double, 3> h{};
      numbers(n, "hsb", kFHsb, expectation(kFHsb), h);
      for (std::size_t i = 0; i < h.size(); ++i) {
        if (std::string p = session::hsb_problem(i, h[i]); !p.empty()) {
          fail(n.items[i].pos, json::index_path("hsb", i), p);
        }
      }
      c.hsb = {float(h[0]), float(h[1]), float(h[2])};
    }
    return c;
  }

 private:
  std::string expectation(Field f) const { return session::field_expectation(f, kind_); }

  const Node* get(Field f) const { return obj_.get(name_of(f)); }

  /// A field of the kind that must be there (for a kind with "on": while it is true).
  const Node& require(Field f) const {
    if (const Node* n = get(f)) {
      return *n;
    }
    const bool when_on = f != kFOn && (session::fields_of(kind_) & kFOn);
    fail(obj_.node().pos, name_of(f),
         "missing required key" + for_kind(kind_) + (when_on ? " when \"on\" is true" : "") +
             " (expected " + expectation(f) + ")");
  }

  /// A number of field `f` (named `field` in messages), as read and checked.
  double number(const Node& n, const std::string& field, Field f) const {
    const double v = json::number_double(n, field, number_expectation(f, kind_));
    if (std::string p = session::number_problem(kind_, f, v); !p.empty()) {
      fail(n.pos, field, p);
    }
    return v;
  }

  /// An array of exactly out.size() numbers, each read as number() (field[i] in messages).
  void numbers(const Node& n, const std::string& field, Field f, const std::string& expected,
               std::span<double> out) const {
    if (n.kind != Kind::kArray) {
      fail_type(n, field, expected);
    }
    if (n.items.size() != out.size()) {
      fail(n.pos, field,
           "has " + std::to_string(n.items.size()) +
               (n.items.size() == 1 ? " number" : " numbers") + " (expected " + expected + ")");
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = number(n.items[i], json::index_path(field, i), f);
    }
  }

  /// touch's "outline": 3..kMaxOutlinePoints vertices while "on" is true, else absent or [].
  void read_outline(Command& c) const {
    if (!c.on) {
      const Node* n = get(kFOutline);
      if (n != nullptr && !(n->kind == Kind::kArray && n->items.empty())) {
        if (n->kind != Kind::kArray) {
          fail_type(*n, "outline", "absent or [] when \"on\" is false");
        }
        fail(n->pos, "outline",
             "must be absent or [] when \"on\" is false (got " + std::to_string(n->items.size()) +
                 " vertices)");
      }
      return;
    }
    const Node& n = require(kFOutline);
    if (n.kind != Kind::kArray) {
      fail_type(n, "outline", expectation(kFOutline));
    }
    if (std::string p = session::outline_size_problem(n.items.size()); !p.empty()) {
      fail(n.pos, "outline", p);
    }
    c.points.reserve(n.items.size());
    for (std::size_t i = 0; i < n.items.size(); ++i) {
      std::array<double, 2> v{};
      numbers(n.items[i], json::index_path("outline", i), kFOutline, kVertexExpected, v);
      c.points.push_back({float(v[0]), float(v[1])});
    }
  }

  CommandKind kind_;
  json::Obj obj_;
};

[[noreturn]] void fail_line(const std::string& name, std::size_t line, std::size_t col,
                            const std::string& text) {
  throw core::Error{name + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + text};
}

/// The Command on line `line_no` (neither blank nor a comment, its length checked); `t_pos`
/// is set to where its t stands.
Command read_command(std::string_view text, const std::string& name, std::size_t line_no,
                     json::Pos& t_pos) {
  try {
    const Node root = json::parse_document(text, kLimits);
    if (root.kind != Kind::kObject) {
      fail_type(root, "top level", kLineExpected);
    }
    return LineReader(root, kind_of(root)).read(t_pos);
  } catch (const json::Failure& f) {
    fail_line(name, line_no, f.pos.col, f.text);  // a line is one line of its document
  }
}

bool is_blank_or_comment(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  return first == std::string_view::npos || line[first] == '#';
}

constexpr const char* kTooLong = "line: longer than 1 MiB (1048576 bytes; one command per line)";

/// Reads a stream line by line (parse_command_stream(), load_command_stream(), load_session()).
class StreamReader {
 public:
  explicit StreamReader(std::string name) : name_(std::move(name)) {}

  /// The next line of the file (without its '\n'), its length checked, without a byte order
  /// mark (line 1) and a trailing '\r'. Throws core::Error.
  std::string_view next(std::string_view line) {
    ++line_no_;
    if (line.size() > kMaxCommandLineBytes) {
      fail(1, kTooLong);
    }
    if (line_no_ == 1 && line.substr(0, kBom.size()) == kBom) {
      line.remove_prefix(kBom.size());
    }
    if (!line.empty() && line.back() == '\r') {
      line.remove_suffix(1);
    }
    return line;
  }

  /// Reads the line next() gave, unless it is blank or a comment. Throws core::Error.
  void take(std::string_view line) {
    if (is_blank_or_comment(line)) {
      return;
    }
    json::Pos t_pos;
    Command c = read_command(line, name_, line_no_, t_pos);
    if (!out_.empty()) {
      const std::string previous = "line " + std::to_string(previous_line_);
      if (std::string p = session::order_problem(c.t, out_.back().t, previous); !p.empty()) {
        fail(t_pos.col, "t: " + p);
      }
    }
    previous_line_ = line_no_;
    out_.push_back(std::move(c));
  }

  void feed(std::string_view line) { take(next(line)); }

  [[noreturn]] void fail(std::size_t col, const std::string& text) const {
    fail_line(name_, line_no_, col, text);
  }

  std::size_t line_no() const { return line_no_; }
  std::vector<Command>& commands() { return out_; }

 private:
  std::string name_;
  std::size_t line_no_ = 0;
  std::size_t previous_line_ = 0;
  std::vector<Command> out_;
};

/// Calls feed(line) for every line of the file at `path` (without its '\n'), read in 64 KiB
/// chunks: a file of any size. A line longer than kMaxCommandLineBytes is fed as soon as it
/// is, cut short (feed refuses it). Errors name the file as `name`.
template <class Feed>
core::Status for_each_file_line(const std::string& path, const std::string& name, Feed&& feed) {
  std::string pending;  // the start of a line whose '\n' has not been read yet
  core::Status st = json::read_chunks(path, name, [&](std::string_view chunk) -> core::Status {
    for (std::size_t nl = chunk.find('\n'); nl != std::string_view::npos; nl = chunk.find('\n')) {
      if (pending.empty()) {
        feed(chunk.substr(0, nl));
      } else {
        pending.append(chunk.substr(0, nl));
        feed(std::string_view(pending));
        pending.clear();
      }
      chunk.remove_prefix(nl + 1);
    }
    pending.append(chunk);
    if (pending.size() > kMaxCommandLineBytes) {
      feed(std::string_view(pending));
    }
    return {};
  });
  if (!st) {
    return st;
  }
  if (!pending.empty()) {
    feed(std::string_view(pending));
  }
  return {};
}

/// Calls feed(line) for every line of `text` (without its '\n').
template <class Feed>
void for_each_line(std::string_view text, Feed&& feed) {
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    feed(text.substr(0, nl));
    if (nl == std::string_view::npos) {
      break;
    }
    text.remove_prefix(nl + 1);
  }
}

/// Runs `read`, turning what it throws into one line naming `name`.
template <class T, class Read>
core::Result<T> guarded(const std::string& name, Read&& read) {
  try {
    return read();
  } catch (const core::Error& e) {
    return e;
  } catch (const std::bad_alloc&) {
    return core::Error{name + ": out of memory while reading a command stream"};
  } catch (const std::exception& e) {
    return core::Error{name + ": cannot read: " + json::printable(e.what(), 200)};
  }
}

// ------------------------------------------------------------------------------------------
// Writing.

/// Whether plain digits read better than an exponent: everyday magnitudes (0.0001, 2.5, 3600).
template <class T>
bool plain_magnitude(T v) {
  const T a = std::fabs(v);
  return a == T(0) || (a >= T(1e-4) && a < T(1e15));
}

/// The float that a reader makes of the JSON number `text`: read as a double, then rounded.
bool reads_back_as(const char* first, const char* last, float f) {
  double d = 0.0;
  const auto r = std::from_chars(first, last, d);
  return r.ec == std::errc() && r.ptr == last &&
         std::bit_cast<std::uint32_t>(static_cast<float>(d)) == std::bit_cast<std::uint32_t>(f);
}

/// JSON text of a number that reads back (as a double, and for a float then rounded to a
/// float) to the same bits: the shortest form, plain digits for everyday magnitudes; for a
/// float whose shortest form does not survive the double step (the decimal can lie just next
/// to a midpoint between two floats), 9 significant digits (always enough). -0 is "-0.0",
/// which no reader takes for the integer 0.
template <class T>
std::string json_number(T v) {
  if (!std::isfinite(v)) {
    return "null";
  }
  if (v == T(0) && std::signbit(v)) {
    return "-0.0";
  }
  std::array<char, 64> buf{};
  char* const first = buf.data();
  char* const last = buf.data() + buf.size();
  auto r = plain_magnitude(v) ? std::to_chars(first, last, v, std::chars_format::fixed)
                              : std::to_chars(first, last, v);
  if constexpr (std::is_same_v<T, float>) {
    if (!reads_back_as(first, r.ptr, v)) {
      r = std::to_chars(first, last, v, std::chars_format::general, 9);
    }
  }
  return std::string(first, r.ptr);
}

/// The text of a stream file: `text` (a header) followed by every command as to_json_line(),
/// "# action" before those at `action_starts` (increasing). Each command is checked first
/// (validate_command, t not decreasing); a bad one gives "NAME: command <n>: <field>: <what>".
core::Result<std::string> stream_text(const std::string& name, std::string text,
                                      std::span<const Command> commands,
                                      std::span<const std::size_t> action_starts = {}) {
  std::size_t next_start = 0;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    std::string p;
    if (core::Status st = session::validate_command(commands[i]); !st) {
      p = st.error().message;
    } else if (i > 0) {
      p = session::order_problem(commands[i].t, commands[i - 1].t, "command " + std::to_string(i));
      p = p.empty() ? p : "t: " + p;
    }
    if (!p.empty()) {
      return core::Error{name + ": command " + std::to_string(i + 1) + ": " + p};
    }
    for (; next_start < action_starts.size() && action_starts[next_start] <= i; ++next_start) {
      if (action_starts[next_start] == i) {
        text += "# action\n";
      }
    }
    text += to_json_line(commands[i]);
    text += '\n';
  }
  return text;
}

core::Status write_text(const std::string& path, const core::Result<std::string>& text) {
  if (!text) {
    return text.error();
  }
  return core::write_file_atomic(path, std::span<const char>(text.value()));
}

}  // namespace

// ------------------------------------------------------------------------------------------

core::Result<Command> parse_command(std::string_view line_text, std::string_view source_name,
                                    std::size_t line_number) {
  const std::string name = json::printable(source_name);
  return guarded<Command>(name, [&]() -> Command {
    std::string_view line = line_text;
    if (!line.empty() && line.back() == '\n') {
      line.remove_suffix(1);
      if (!line.empty() && line.back() == '\r') {
        line.remove_suffix(1);
      }
    }
    if (line.size() > kMaxCommandLineBytes) {
      fail_line(name, line_number, 1, kTooLong);
    }
    if (const std::size_t nl = line.find('\n'); nl != std::string_view::npos) {
      const auto col = std::count_if(line.begin(), line.begin() + std::ptrdiff_t(nl), [](char c) {
        return (static_cast<unsigned char>(c) & 0xC0) != 0x80;  // code points, as the reader
      });
      fail_line(name, line_number, std::size_t(col) + 1,
                "line: holds a line break (expected one command on one line)");
    }
    if (is_blank_or_comment(line)) {
      fail_line(name, line_number, 1,
                "line: is blank or a comment (expected a command {\"t\": ..., \"cmd\": ...})");
    }
    json::Pos t_pos;
    return read_command(line, name, line_number, t_pos);
  });
}

core::Result<std::vector<Command>> parse_command_stream(std::string_view text,
                                                        std::string_view source_name) {
  const std::string name = json::printable(source_name);
  return guarded<std::vector<Command>>(name, [&] {
    StreamReader r(name);
    for_each_line(text, [&](std::string_view line) { r.feed(line); });
    return std::move(r.commands());
  });
}

core::Result<std::vector<Command>> load_command_stream(const std::string& path) {
  const std::string name = json::printable(path);
  return guarded<std::vector<Command>>(name, [&]() -> core::Result<std::vector<Command>> {
    StreamReader r(name);
    if (core::Status st = for_each_file_line(path, name, [&](std::string_view l) { r.feed(l); });
        !st) {
      return st.error();
    }
    return std::move(r.commands());
  });
}

std::string to_json_line(const Command& c) {
  std::string s = "{\"t\": " + json_number(c.t) + ", \"cmd\": ";
  json::put_string(s, core::to_string(c.kind));
  const unsigned live = session::live_fields(c);
  const auto vec = [](std::span<const float> v) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      out += (i == 0 ? "" : ", ") + json_number(v[i]);
    }
    return out + "]";
  };
  const std::array<float, 3> pos = {c.position.x, c.position.y, c.position.z};
  const std::array<float, 3> dir = {c.direction.x, c.direction.y, c.direction.z};
  const std::array<float, 2> joy = {c.joystick.x, c.joystick.y};
  // The optional fields only when not the default in bits (-0.0 is written).
  const auto is_default = [](float v) { return std::bit_cast<std::uint32_t>(v) == 0u; };
  const bool joy_default = is_default(c.joystick.x) && is_default(c.joystick.y);
  const bool audio_default = std::all_of(c.audio.begin(), c.audio.end(), is_default);
  for (const auto& [f, name] : session::kFieldNames) {
    if (!(live & f) || (f == kFJoy && joy_default) || (f == kFPressure && is_default(c.pressure)) ||
        (f == kFColor && c.rgba == 0) || (f == kFHand && c.hand == 0) ||
        (f == kFMirror && c.mirror == 0) || (f == kFAudio && audio_default)) {
      continue;
    }
    s += ", ";
    json::put_string(s, name);
    s += ": ";
    switch (f) {
      case kFTarget:
        json::put_string(s, core::to_string(c.target));
        break;
      case kFName:
        json::put_string(s, c.name);
        break;
      case kFX:
        s += json_number(c.point.x);
        break;
      case kFY:
        s += json_number(c.point.y);
        break;
      case kFOn:
        s += c.on ? "true" : "false";
        break;
      case kFValue:
        s += json_number(c.value);
        break;
      case kFOutline:
        s += "[";
        for (std::size_t i = 0; i < c.points.size(); ++i) {
          s += (i == 0 ? "" : ", ") + vec(std::array<float, 2>{c.points[i].x, c.points[i].y});
        }
        s += "]";
        break;
      case kFPos:
        s += vec(pos);
        break;
      case kFDir:
        s += vec(std::span<const float>(dir.data(), session::dir_size(c.kind)));
        break;
      case kFJoy:
        s += vec(joy);
        break;
      case kFPressure:
        s += json_number(c.pressure);
        break;
      case kFWidth:
        s += json_number(c.width);
        break;
      case kFColor:
        s += json::color_text(core::Rgba8::unpack(c.rgba));
        break;
      case kFHand:
        s += std::to_string(unsigned(c.hand));
        break;
      case kFMirror:
        json::put_string(s, session::mirror_text(c.mirror));
        break;
      case kFAudio:
        s += vec(c.audio);
        break;
      case kFHsb:
        s += vec(std::array<float, 3>{c.hsb.x, c.hsb.y, c.hsb.z});
        break;
    }
  }
  s += "}";
  return s;
}

core::Status save_command_stream(const std::string& path, std::span<const Command> commands) {
  const std::string name = json::printable(path);
  return write_text(path,
                    guarded<std::string>(name, [&] { return stream_text(name, "", commands); }));
}

core::Status save_session(const std::string& path, const session::Session& s) {
  const std::string name = json::printable(path);
  if (s.scene_path.empty() || s.scene_path.find('\n') != std::string::npos) {
    return core::Error{name + ": scene: a scene file name on one line is needed"};
  }
  std::array<char, 64> time{};
  std::snprintf(time.data(), time.size(), "# time: %.17g\n", s.time);
  const std::string header = "# scene: " + s.scene_path + "\n" + time.data();
  return write_text(path, guarded<std::string>(name, [&] {
                      return stream_text(name, header, s.commands, s.action_starts);
                    }));
}

core::Result<session::Session> load_session(const std::string& path) {
  const std::string name = json::printable(path);
  return guarded<session::Session>(name, [&]() -> core::Result<session::Session> {
    constexpr std::string_view kScene = "# scene: ";
    constexpr std::string_view kTime = "# time: ";
    const std::string scene_expected = "scene: expected '# scene: <file>' as the first line";
    const std::string time_expected =
        "time: expected '# time: <seconds>' (a number >= 0) as the second line";
    session::Session s;
    StreamReader r(name);
    const auto feed = [&](std::string_view raw) {
      const std::string_view line = r.next(raw);
      if (r.line_no() == 1) {
        if (line.substr(0, kScene.size()) != kScene || line.size() == kScene.size()) {
          r.fail(1, scene_expected);
        }
        s.scene_path = std::string(line.substr(kScene.size()));
      } else if (r.line_no() == 2) {
        const std::string_view value = line.substr(std::min(line.size(), kTime.size()));
        double t = -1.0;
        const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), t);
        if (line.substr(0, kTime.size()) != kTime || ec != std::errc() ||
            end != value.data() + value.size() || !(t >= 0.0) || !std::isfinite(t)) {
          r.fail(1, time_expected);
        }
        s.time = t;
      } else if (const std::size_t b = line.find_first_not_of(" \t");
                 b != std::string_view::npos && line.substr(b) == "# action") {
        // Repeated marks before one Command mean one action.
        if (s.action_starts.empty() || s.action_starts.back() != r.commands().size()) {
          s.action_starts.push_back(r.commands().size());
        }
      }
      r.take(line);
    };
    if (core::Status st = for_each_file_line(path, name, feed); !st) {
      return st.error();
    }
    if (r.line_no() < 2) {
      fail_line(name, r.line_no() + 1, 1, r.line_no() == 0 ? scene_expected : time_expected);
    }
    s.commands = std::move(r.commands());
    if (!s.action_starts.empty() && s.action_starts.back() == s.commands.size()) {
      s.action_starts.pop_back();  // a mark after the last Command starts nothing
    }
    return s;
  });
}

}  // namespace flowsculpt::io
