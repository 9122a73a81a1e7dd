#include "session/command_stream.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>
#include <utility>

#include "io/atomic_file.hpp"
#include "core/json_reader.hpp"
#include "io/nlohmann_text.hpp"

// Each line is parsed by nlohmann::json (3.11: iterative parser, iterative destructor) and the
// resulting object is checked field by field. Syntax errors give a column from nlohmann's
// parse_error::byte. Internally a failure is thrown as `Failure` and caught in parse_line();
// that and every nlohmann or allocation exception end there: none leaves this file.

namespace flowsculpt::session {
namespace {

using core::Command;
using core::CommandKind;
using core::CommandTarget;
using core::Vec2;
using core::Vec3;
using json = nlohmann::json;

struct Failure {
  std::string message;
};

// ------------------------------------------------------------------------------------------
// Text for messages: whatever echoes input is made printable and short, so that a message
// stays one line.

/// Length of the valid UTF-8 sequence starting at s[i], or 0 if it is not one.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    cp = c & 0x1Fu;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    cp = c & 0x0Fu;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    cp = c & 0x07u;
  } else {
    return 0;
  }
  if (i + n > s.size()) {
    return 0;
  }
  for (std::size_t k = 1; k < n; ++k) {
    const auto d = static_cast<unsigned char>(s[i + k]);
    if ((d & 0xC0) != 0x80) {
      return 0;
    }
    cp = (cp << 6) | (d & 0x3Fu);
  }
  const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
  const bool bad = overlong || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF);
  return bad ? 0 : n;
}

/// Escapes control characters and invalid UTF-8 (as \n, \t, \xNN) and shortens the result
/// to about `max_len` bytes, marking a cut with "...".
std::string printable(std::string_view s, std::size_t max_len = 120) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(std::min(s.size(), max_len) + 8);
  for (std::size_t i = 0; i < s.size();) {
    if (out.size() >= max_len) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      const std::size_t n = utf8_length(s, i);
      if (n > 0) {
        out.append(s.substr(i, n));
        i += n;
        continue;
      }
    }
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c >= 0x7F) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
    ++i;
  }
  return out;
}

/// `s` in double quotes, printable.
std::string in_quotes(std::string_view s) {
  std::string out(1, '"');  // appended, not "\"" + ...: g++ 12 warns wrongly (-Wrestrict)
  out += printable(s, 80);
  out += '"';
  return out;
}

/// A key as a field name in a message: bare when it is a plain identifier, else quoted.
std::string key_text(std::string_view key) {
  bool plain = !key.empty() && key.size() <= 64;
  for (char c : key) {
    plain = plain && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '_');
  }
  return plain ? std::string(key) : in_quotes(key);
}

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

/// Whether plain digits read better than an exponent: everyday magnitudes (0.0001, 2.5, 3600).
template <class T>
bool plain_magnitude(T v) {
  const T a = std::fabs(v);
  return a == T(0) || (a >= T(1e-4) && a < T(1e15));
}

/// Shortest text that reads back to `v`: plain digits for everyday magnitudes, an exponent
/// beyond them (1e-50, 1e+300); "nan" and "inf" as they are. For messages and JSON.
template <class T>
std::string number_text(T v) {
  std::array<char, 64> buf{};
  const auto r =
      plain_magnitude(v) && std::isfinite(v)
          ? std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed)
          : std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

/// The float that the reader makes of the JSON number `text`: nlohmann reads it as a double
/// (an integer first when it fits 64 bits, which converts to the same double) and the field
/// is then rounded to float.
bool reads_back_as(const char* first, const char* last, float f) {
  double d = 0.0;
  const auto r = std::from_chars(first, last, d);
  return r.ec == std::errc() && r.ptr == last &&
         std::bit_cast<std::uint32_t>(static_cast<float>(d)) == std::bit_cast<std::uint32_t>(f);
}

/// JSON text of a double that parses back to the same bits.
std::string json_number(double v) {
  if (!std::isfinite(v)) {
    return "null";
  }
  if (v == 0.0 && std::signbit(v)) {
    return "-0.0";  // "-0" would read as the integer 0
  }
  return number_text(v);
}

/// JSON text of a float that parses (as a double, then rounded to float) back to the same
/// bits: the shortest form (as number_text()) when that survives the double step (it may
/// not: the decimal can lie just next to a midpoint between two floats), else 9 significant
/// digits
/// (always enough: a 9-digit decimal lies far inside the float's rounding interval).
std::string json_number(float v) {
  if (!std::isfinite(v)) {
    return "null";
  }
  if (v == 0.0f && std::signbit(v)) {
    return "-0.0";
  }
  std::array<char, 64> buf{};
  char* const first = buf.data();
  char* const last = buf.data() + buf.size();
  auto r = plain_magnitude(v) ? std::to_chars(first, last, v, std::chars_format::fixed)
                              : std::to_chars(first, last, v);
  if (!reads_back_as(first, r.ptr, v)) {
    r = std::to_chars(first, last, v, std::chars_format::general, 9);
  }
  return std::string(first, r.ptr);
}

void put_string(std::string& out, std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  out += '"';
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      out += "\\u00";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += ch;
    }
  }
  out += '"';
}

// ------------------------------------------------------------------------------------------
// The format: which fields each kind has, and their ranges.

enum Field : unsigned {
  kFTarget = 1u << 0,
  kFName = 1u << 1,
  kFX = 1u << 2,
  kFY = 1u << 3,
  kFOn = 1u << 4,
  kFValue = 1u << 5,
  kFOutline = 1u << 6,
  kFPos = 1u << 7,        ///< "pos": Command::position
  kFDir = 1u << 8,        ///< "dir": Command::direction
  kFJoy = 1u << 9,        ///< "joy": Command::joystick (optional, default [0, 0])
  kFPressure = 1u << 10,  ///< "pressure": Command::pressure (optional, default 0)
  kFWidth = 1u << 11,     ///< "width": Command::width
  kFColor = 1u << 12,     ///< "color": Command::rgba (optional, default 0: the scene's colour)
};

/// Every field in the order it is written and checked.
constexpr std::array<std::pair<Field, std::string_view>, 13> kFieldNames = {{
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
}};

/// The fields that may be left out (they then read as their default, and are written only
/// when they differ from it in bits).
constexpr unsigned kOptionalFields = kFJoy | kFPressure | kFColor;

constexpr std::array<CommandKind, 22> kAllKinds = {
    CommandKind::kStrokeBegin, CommandKind::kStrokeExtend,   CommandKind::kStrokeEnd,
    CommandKind::kAttract,     CommandKind::kFlow,           CommandKind::kSelect,
    CommandKind::kScale,       CommandKind::kViscosityBegin, CommandKind::kViscosity,
    CommandKind::kTouch,       CommandKind::kReset,          CommandKind::kSetParam,
    CommandKind::kBrushBegin,  CommandKind::kBrushExtend,    CommandKind::kBrushEnd,
    CommandKind::kHand,        CommandKind::kBlow,           CommandKind::kErase,
    CommandKind::kFreeze,      CommandKind::kPause,          CommandKind::kPreset,
    CommandKind::kEmit,
};

bool known_kind(CommandKind kind) {
  for (CommandKind k : kAllKinds) {
    if (k == kind) {
      return true;
    }
  }
  return false;
}

unsigned fields_of(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStrokeBegin:
      return kFTarget | kFX | kFY;
    case CommandKind::kStrokeExtend:
      return kFX | kFY;
    case CommandKind::kStrokeEnd:
      return 0;
    case CommandKind::kAttract:
      return kFOn;
    case CommandKind::kFlow:
      return kFValue;
    case CommandKind::kSelect:
      return kFTarget;
    case CommandKind::kScale:
      return kFOn;
    case CommandKind::kViscosityBegin:
    case CommandKind::kViscosity:
      return kFValue;
    case CommandKind::kTouch:
      return kFOn | kFOutline;
    case CommandKind::kReset:
      return 0;
    case CommandKind::kSetParam:
      return kFName | kFValue;
    case CommandKind::kBrushBegin:
    case CommandKind::kBrushExtend:
      return kFPos | kFDir | kFJoy | kFPressure;
    case CommandKind::kBrushEnd:
      return 0;
    case CommandKind::kHand:
    case CommandKind::kErase:
      return kFOn | kFPos;
    case CommandKind::kBlow:
      return kFValue | kFPos | kFDir;
    case CommandKind::kFreeze:
    case CommandKind::kPause:
      return kFOn;
    case CommandKind::kPreset:
      return kFName;
    case CommandKind::kEmit:
      return kFX | kFY | kFOn | kFValue | kFDir | kFWidth | kFColor;
  }
  return 0;
}

/// The fields of the kind that `c` carries. A kind with "on" has its other fields (touch:
/// outline; hand, erase: pos; emit: x, y, value, dir, width, color) only while "on" is true:
/// when it is false they must be absent and normalize away.
unsigned live_fields(const Command& c) {
  const unsigned f = fields_of(c.kind);
  return (f & kFOn) && !c.on ? kFOn : f;
}

/// How many components "dir" has: [x, y] for the 2D emitter, [x, y, z] for the 3D kinds.
std::size_t dir_size(CommandKind kind) { return kind == CommandKind::kEmit ? 2 : 3; }

std::string kind_list() {
  std::string s;
  for (CommandKind k : kAllKinds) {
    s += s.empty() ? "" : ", ";
    s += core::to_string(k);
  }
  return s;
}

/// "t, cmd, pos, dir; optional joy, pressure".
std::string expected_keys(CommandKind kind) {
  std::string s = "t, cmd";
  std::string optional;
  for (const auto& [f, name] : kFieldNames) {
    if (fields_of(kind) & f) {
      std::string& to = (kOptionalFields & f) ? optional : s;
      to += to.empty() ? "" : ", ";
      to += name;
    }
  }
  return optional.empty() ? s : s + "; optional " + optional;
}

/// The two targets a kind accepts (stroke_begin: control, lasso; select: fluid, control).
std::array<CommandTarget, 2> targets_of(CommandKind kind) {
  if (kind == CommandKind::kSelect) {
    return {CommandTarget::kFluid, CommandTarget::kControl};
  }
  return {CommandTarget::kControl, CommandTarget::kLasso};
}

std::string target_expectation(CommandKind kind) {
  const auto t = targets_of(kind);
  return in_quotes(core::to_string(t[0])) + " or " + in_quotes(core::to_string(t[1]));
}

std::string for_kind(CommandKind kind) { return " for " + in_quotes(core::to_string(kind)); }

/// What "value" means for a kind, for "missing" and "wrong type" messages.
std::string value_expectation(CommandKind kind) {
  switch (kind) {
    case CommandKind::kFlow:
      return "hand speed in m/s, 0..100";
    case CommandKind::kViscosityBegin:
      return "nu_max in m^2/s, (0, 1]";
    case CommandKind::kViscosity:
      return "normalized finger distance, 0..1";
    case CommandKind::kBlow:
      return "blow level 0..100, 0 stops";
    case CommandKind::kEmit:
      return "speed in m/s along dir, (0, 100]";
    default:
      return "a finite number";
  }
}

std::string field_expectation(Field f, CommandKind kind) {
  switch (f) {
    case kFTarget:
      return target_expectation(kind);
    case kFName:
      return kind == CommandKind::kPreset
                 ? "a preset name matching [a-z_][a-z0-9_-]*, at most 64 characters: "
                   "presets/<name>.json"
                 : "a parameter name matching [a-z_][a-z0-9_]*, at most 64 characters";
    case kFX:
    case kFY:
      return "a coordinate in metres, -10000..10000";
    case kFOn:
      return "true or false";
    case kFValue:
      return value_expectation(kind);
    case kFOutline:
      return "[[x, y], ...] in metres with 3..4096 vertices";
    case kFPos:
      return "[x, y, z] in metres, each -10000..10000";
    case kFDir:
      return kind == CommandKind::kEmit ? "a direction [x, y], not both zero, each -10000..10000"
                                        : "a direction [x, y, z], not all zero, each -10000..10000";
    case kFJoy:
      return "[jx, jy], each -1..1";
    case kFPressure:
      return "pen pressure, 0..1";
    case kFWidth:
      return "nozzle width in metres, (0, 1000]";
    case kFColor:
      return "\"#rrggbb\" or \"#rrggbbaa\" in hex, alpha > 0";
  }
  return "?";
}

/// Why `v` (finite) is not in (0, hi] (`range` spells it) also once rounded to a float, or "".
template <class T>
std::string positive_problem(CommandKind kind, T v, float hi, std::string_view range) {
  const std::string n = number_text(v) + " is out of range " + std::string(range) + for_kind(kind);
  if (!(v > 0.0 && v <= hi)) {
    return n;
  }
  if (!(static_cast<float>(v) > 0.0f)) {
    return n + " (it rounds to 0 as a float)";
  }
  return "";
}

/// Why `v` is not a valid "value" for `kind`, or "" when it is. T: double as read, or float
/// as held in a Command (so that messages show the number as it was given).
template <class T>
std::string value_problem(CommandKind kind, T v) {
  if (!std::isfinite(v)) {
    return number_text(v) + " is not a finite number";
  }
  const std::string n = number_text(v);
  switch (kind) {
    case CommandKind::kFlow:
      return v >= 0.0 && v <= kMaxFlowSpeed ? "" : n + " is out of range 0..100" + for_kind(kind);
    case CommandKind::kViscosity:
      return v >= 0.0 && v <= 1.0 ? "" : n + " is out of range 0..1" + for_kind(kind);
    case CommandKind::kBlow:
      return v >= 0.0 && v <= kMaxBlowLevel ? "" : n + " is out of range 0..100" + for_kind(kind);
    case CommandKind::kViscosityBegin:
      return positive_problem(kind, v, kMaxViscosity, "(0, 1]");
    case CommandKind::kEmit:
      return positive_problem(kind, v, kMaxEmitSpeed, "(0, 100]");
    default:
      // Below (2 - 2^-24) * 2^127 a double rounds to a finite float (at most FLT_MAX).
      return std::fabs(v) < 0x1.ffffffp+127
                 ? ""
                 : n + " is out of range for a float (|value| <= 3.40282347e+38)";
  }
}

/// Why `v` is not a valid coordinate, or "" when it is (T as for value_problem()).
template <class T>
std::string coordinate_problem(CommandKind kind, T v) {
  if (!std::isfinite(v)) {
    return number_text(v) + " is not a finite number";
  }
  if (std::fabs(v) > double(kMaxCoordinate)) {
    return number_text(v) + " is out of range -10000..10000" + for_kind(kind);
  }
  return "";
}

/// Why `v` is not a valid joystick component (T as for value_problem()), or "".
template <class T>
std::string joystick_problem(CommandKind kind, T v) {
  if (!std::isfinite(v)) {
    return number_text(v) + " is not a finite number";
  }
  if (!(v >= -1.0 && v <= 1.0)) {
    return number_text(v) + " is out of range -1..1" + for_kind(kind);
  }
  return "";
}

/// Why `v` is not a valid pen pressure (T as for value_problem()), or "".
template <class T>
std::string pressure_problem(CommandKind kind, T v) {
  if (!std::isfinite(v)) {
    return number_text(v) + " is not a finite number";
  }
  if (!(v >= 0.0 && v <= 1.0)) {
    return number_text(v) + " is out of range 0..1" + for_kind(kind);
  }
  return "";
}

/// Why a direction ([x, y] or [x, y, z]) whose components are each finite and in range is not
/// one, or "": all zero, as given (T as for value_problem()) or once rounded to floats (1e-50
/// is 0 there).
template <class T>
std::string direction_problem(std::span<const T> d) {
  std::string text = "[";
  bool zero = true, zero_as_float = true;
  for (std::size_t i = 0; i < d.size(); ++i) {
    text += (i == 0 ? "" : ", ") + number_text(d[i]);
    zero = zero && d[i] == T(0);
    zero_as_float = zero_as_float && static_cast<float>(d[i]) == 0.0f;
  }
  text += "]";
  const std::string expected = d.size() == 2 ? " (expected a direction [x, y], not both zero)"
                                             : " (expected a direction [x, y, z], not all zero)";
  if (zero) {
    return text + " is the zero vector" + expected;
  }
  if (zero_as_float) {
    return text + " is the zero vector once rounded to floats" + expected;
  }
  return "";
}

/// Why `v` is not a valid nozzle width [m] (T as for value_problem()), or "".
template <class T>
std::string width_problem(CommandKind kind, T v) {
  if (!std::isfinite(v)) {
    return number_text(v) + " is not a finite number";
  }
  return positive_problem(kind, v, kMaxEmitWidth, "(0, 1000]");
}

/// Why a colour given as a Command's packed rgba is not one, or "": alpha 0 would be
/// invisible (and 0 itself is the default, "the scene's colour").
std::string color_problem(std::uint32_t rgba) {
  if (rgba != 0 && (rgba >> 24) == 0) {
    return "alpha 0 is invisible (expected " + field_expectation(kFColor, CommandKind::kEmit) + ")";
  }
  return "";
}

/// "<name>[<i>]", the field name of an array element in messages.
std::string element_field(std::string_view name, std::size_t i) {
  return std::string(name) + "[" + std::to_string(i) + "]";
}

std::string time_problem(double t) {
  if (!std::isfinite(t)) {
    return number_text(t) + " is not a finite number";
  }
  if (t < 0.0) {
    return number_text(t) + " is negative (expected simulated time in seconds >= 0)";
  }
  return "";
}

/// Parameter names ("set"): [a-z_][a-z0-9_]*; preset names ("preset") also allow '-' after
/// the first character. Both at most 64 bytes; neither can hold a '/' or a '.', so a preset
/// name is always one file name under presets/.
bool valid_name(CommandKind kind, std::string_view s) {
  const bool preset = kind == CommandKind::kPreset;
  if (s.empty() || s.size() > (preset ? kMaxPresetNameBytes : kMaxParamNameBytes)) {
    return false;
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool ok = (c >= 'a' && c <= 'z') || c == '_' ||
                    (i > 0 && ((c >= '0' && c <= '9') || (preset && c == '-')));
    if (!ok) {
      return false;
    }
  }
  return true;
}

std::string name_problem(CommandKind kind, std::string_view s) {
  if (valid_name(kind, s)) {
    return "";
  }
  return in_quotes(s) +
         (kind == CommandKind::kPreset ? " is not a valid preset name (expected "
                                       : " is not a valid parameter name (expected ") +
         field_expectation(kFName, kind) + ")";
}

std::string outline_size_problem(std::size_t n) {
  if (n < 3) {
    return std::to_string(n) + " vertices are too few (expected 3..4096 when \"on\" is true)";
  }
  if (n > kMaxOutlinePoints) {
    return std::to_string(n) + " vertices are too many (expected 3..4096)";
  }
  return "";
}

std::string vertex_field(std::size_t i, int axis) {
  return "outline[" + std::to_string(i) + "][" + std::to_string(axis) + "]";
}

// ------------------------------------------------------------------------------------------
// Checks of an in-memory Command (validate_command, save, record): "<field>: <what>".

/// The problems of the vector fields of a Command: pos, dir, joy (in-memory checks).
std::string vector_problem(const Command& c, unsigned live) {
  if (live & kFPos) {
    const std::array<float, 3> p = {c.position.x, c.position.y, c.position.z};
    for (std::size_t i = 0; i < 3; ++i) {
      if (std::string why = coordinate_problem(c.kind, p[i]); !why.empty()) {
        return element_field("pos", i) + ": " + why;
      }
    }
  }
  if (live & kFDir) {
    const std::array<float, 3> d3 = {c.direction.x, c.direction.y, c.direction.z};
    const std::span<const float> d(d3.data(), dir_size(c.kind));
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (std::string why = coordinate_problem(c.kind, d[i]); !why.empty()) {
        return element_field("dir", i) + ": " + why;
      }
    }
    if (std::string why = direction_problem(d); !why.empty()) {
      return "dir: " + why;
    }
  }
  if (live & kFJoy) {
    const std::array<float, 2> j = {c.joystick.x, c.joystick.y};
    for (std::size_t i = 0; i < 2; ++i) {
      if (std::string why = joystick_problem(c.kind, j[i]); !why.empty()) {
        return element_field("joy", i) + ": " + why;
      }
    }
  }
  return "";
}

/// The first problem of the scalar fields of a Command among `live` (x, y, value, pressure,
/// width, color), in the order of kFieldNames: "<field>: <what>", or "".
std::string scalar_problem(const Command& c, unsigned live) {
  const auto problem = [&c](Field f) -> std::string {
    if (f == kFX) return coordinate_problem(c.kind, c.point.x);
    if (f == kFY) return coordinate_problem(c.kind, c.point.y);
    if (f == kFValue) return value_problem(c.kind, c.value);
    if (f == kFPressure) return pressure_problem(c.kind, c.pressure);
    if (f == kFWidth) return width_problem(c.kind, c.width);
    if (f == kFColor) return color_problem(c.rgba);
    return "";
  };
  for (const auto& [f, name] : kFieldNames) {
    if (std::string why = (live & f) ? problem(f) : ""; !why.empty()) {
      return std::string(name) + ": " + why;
    }
  }
  return "";
}

std::string command_problem(const Command& c) {
  if (!known_kind(c.kind)) {
    return "cmd: unknown kind " + std::to_string(unsigned(c.kind)) + " (expected one of " +
           kind_list() + ")";
  }
  if (std::string p = time_problem(c.t); !p.empty()) {
    return "t: " + p;
  }
  const unsigned live = live_fields(c);
  if (live & kFTarget) {
    const auto allowed = targets_of(c.kind);
    if (c.target != allowed[0] && c.target != allowed[1]) {
      return "target: " + in_quotes(core::to_string(c.target)) + " is not allowed" +
             for_kind(c.kind) + " (expected " + target_expectation(c.kind) + ")";
    }
  }
  if (live & kFName) {
    if (std::string p = name_problem(c.kind, c.name); !p.empty()) {
      return "name: " + p;
    }
  }
  if (std::string p = scalar_problem(c, live & (kFX | kFY | kFValue)); !p.empty()) {
    return p;
  }
  if (live & kFOutline) {
    if (std::string p = outline_size_problem(c.points.size()); !p.empty()) {
      return "outline: " + p;
    }
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      for (int axis = 0; axis < 2; ++axis) {
        const float v = axis == 0 ? c.points[i].x : c.points[i].y;
        if (std::string p = coordinate_problem(c.kind, v); !p.empty()) {
          return vertex_field(i, axis) + ": " + p;
        }
      }
    }
  }
  if (std::string p = vector_problem(c, live); !p.empty()) {
    return p;
  }
  return scalar_problem(c, live & (kFPressure | kFWidth | kFColor));
}

/// Why a time is out of order ("t: " is left to the caller).
std::string order_problem(double t, double previous_t, const std::string& previous) {
  return number_text(t) + " is earlier than " + number_text(previous_t) + " on " + previous +
         " (t must not decrease)";
}

// ------------------------------------------------------------------------------------------
// One line of JSON → one Command.

std::string_view type_of(const json& j) { return io::json_type_name(j); }

/// 1-based column of the first '[' or '{' nested deeper than kMaxCommandJsonDepth outside
/// strings, or 0.
std::size_t too_deep_column(std::string_view s) {
  int depth = 0;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxCommandJsonDepth) {
        return i + 1;
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return 0;
}

/// 1-based column of the number token `token` outside strings, or 0.
std::size_t number_column(std::string_view s, std::string_view token) {
  bool in_string = false;
  bool escaped = false;
  const auto in_number = [](char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t j = i;
      while (j < s.size() && in_number(s[j])) {
        ++j;
      }
      if (s.substr(i, j - i) == token) {
        return i + 1;
      }
      i = j - 1;
    }
  }
  return 0;
}

/// nlohmann's "... parse error at line 1, column 4: syntax error while parsing value -
/// unexpected ']'; expected ..." → "unexpected ']'; expected ...".
std::string syntax_detail(const char* what) {
  std::string_view w(what);
  if (const std::size_t col = w.find("column "); col != std::string_view::npos) {
    if (const std::size_t colon = w.find(": ", col); colon != std::string_view::npos) {
      w.remove_prefix(colon + 2);
    }
  }
  constexpr std::string_view kWhile = "syntax error while parsing ";
  if (w.substr(0, kWhile.size()) == kWhile) {
    if (const std::size_t dash = w.find(" - "); dash != std::string_view::npos) {
      w.remove_prefix(dash + 3);
    }
  }
  return printable(w, 200);
}

class LineParser {
 public:
  LineParser(std::string_view source, std::size_t line, std::size_t column_offset)
      : prefix_(printable(source, 4096) + ":" + std::to_string(line) + ":"),
        column_offset_(column_offset) {}

  /// Parses one non-blank, non-comment line (its length already checked).
  Command parse(std::string_view text) {
    if (const std::size_t col = too_deep_column(text); col != 0) {
      syntax_fail(col, "nesting deeper than " + std::to_string(kMaxCommandJsonDepth) + " levels");
    }
    std::set<std::string> keys;
    std::string duplicate;
    const json::parser_callback_t on_event = [&](int depth, json::parse_event_t event,
                                                 json& parsed) {
      if (event == json::parse_event_t::key && depth == 1 && duplicate.empty() &&
          parsed.is_string()) {
        const std::string& k = parsed.get_ref<const std::string&>();
        if (!keys.insert(k).second) {
          duplicate = k;
        }
      }
      return true;
    };
    json root;
    try {
      root = json::parse(text.begin(), text.end(), on_event, /*allow_exceptions=*/true,
                         /*ignore_comments=*/false);
    } catch (const json::parse_error& e) {
      syntax_fail(e.byte == 0 ? 1 : e.byte, syntax_detail(e.what()));
    } catch (const json::out_of_range& e) {
      // 406: a number too large for a double ("number overflow parsing '1e400'").
      std::string_view w(e.what());
      const std::size_t open = w.find('\'');
      const std::size_t close = w.rfind('\'');
      const std::string_view token = open != std::string_view::npos && close > open
                                         ? w.substr(open + 1, close - open - 1)
                                         : std::string_view();
      const std::string what =
          "number " + printable(token, 60) + " is too large (expected a finite number)";
      const std::size_t col = token.empty() ? 0 : number_column(text, token);
      if (col == 0) {
        throw Failure{prefix_ + " syntax error: " + what};
      }
      syntax_fail(col, what);
    }
    if (!root.is_object()) {
      fail("top level", "wrong type: got " + std::string(type_of(root)) +
                            " (expected an object {\"t\": ..., \"cmd\": ..., ...})");
    }
    if (!duplicate.empty()) {
      fail(key_text(duplicate), "duplicate key");
    }
    return command_of(root);
  }

  [[noreturn]] void fail(std::string_view field, std::string_view what) const {
    throw Failure{prefix_ + " " + std::string(field) + ": " + std::string(what)};
  }

 private:
  [[noreturn]] void syntax_fail(std::size_t col, std::string_view what) const {
    throw Failure{prefix_ + std::to_string(col + column_offset_) +
                  ": syntax error: " + std::string(what)};
  }

  CommandKind kind_of(const json& obj) const {
    const auto it = obj.find("cmd");
    if (it == obj.end()) {
      fail("cmd", "missing required key (expected one of " + kind_list() + ")");
    }
    if (!it->is_string()) {
      fail("cmd", "wrong type: got " + std::string(type_of(*it)) + " (expected one of " +
                      kind_list() + ")");
    }
    const std::string& s = it->get_ref<const std::string&>();
    for (CommandKind k : kAllKinds) {
      if (core::to_string(k) == s) {
        return k;
      }
    }
    fail("cmd", "unknown command " + in_quotes(s) + " (expected one of " + kind_list() + ")");
  }

  /// The value of a required field; fails when it is missing.
  const json& required(const json& obj, Field f, std::string_view name, CommandKind kind) const {
    const auto it = obj.find(name);
    if (it == obj.end()) {
      const bool when_on = f != kFOn && (fields_of(kind) & kFOn);
      fail(name, "missing required key" + for_kind(kind) + (when_on ? " when \"on\" is true" : "") +
                     " (expected " + field_expectation(f, kind) + ")");
    }
    return *it;
  }

  [[noreturn]] void wrong_type(std::string_view name, const json& j,
                               std::string_view expected) const {
    fail(name, "wrong type: got " + std::string(type_of(j)) + " (expected " +
                   std::string(expected) + ")");
  }

  double number(const json& j, std::string_view name, Field f, CommandKind kind) const {
    if (!j.is_number()) {
      if (f == kFX || f == kFY || f == kFOutline || f == kFPos || f == kFDir || f == kFWidth) {
        wrong_type(name, j, "a number in metres");
      }
      wrong_type(name, j, f == kFJoy ? "a number, -1..1" : field_expectation(f, kind));
    }
    return j.get<double>();
  }

  float coordinate(const json& j, const std::string& name, CommandKind kind) const {
    const double v = number(j, name, kFX, kind);
    if (std::string p = coordinate_problem(kind, v); !p.empty()) {
      fail(name, p);
    }
    return static_cast<float>(v);
  }

  Command command_of(const json& obj) const {
    Command c;
    c.kind = kind_of(obj);
    check_keys(obj, c.kind);
    c.t = read_time(obj);
    const unsigned fields = fields_of(c.kind);
    if (fields & kFOn) {
      const json& j = required(obj, kFOn, "on", c.kind);
      if (!j.is_boolean()) {
        wrong_type("on", j, "true or false");
      }
      c.on = j.get<bool>();
    }
    const unsigned live = live_fields(c);
    check_absent(obj, c.kind, fields & ~live);
    read_words(obj, c, live);
    if (live & kFX) {
      c.point.x = coordinate(required(obj, kFX, "x", c.kind), "x", c.kind);
    }
    if (live & kFY) {
      c.point.y = coordinate(required(obj, kFY, "y", c.kind), "y", c.kind);
    }
    if (live & kFValue) {
      const double v = number(required(obj, kFValue, "value", c.kind), "value", kFValue, c.kind);
      if (std::string p = value_problem(c.kind, v); !p.empty()) {
        fail("value", p);
      }
      c.value = static_cast<float>(v);
    }
    if (fields & kFOutline) {
      read_outline(obj, c);
    }
    if (live & kFPos) {
      read_position(obj, c);
    }
    if (live & kFDir) {
      read_direction(obj, c);
    }
    read_tail(obj, c, live);
    return c;
  }

  /// Every key must be one of the kind's fields (or t, cmd).
  void check_keys(const json& obj, CommandKind kind) const {
    const unsigned fields = fields_of(kind);
    for (const auto& [key, value] : obj.items()) {
      if (key == "t" || key == "cmd") {
        continue;
      }
      bool known = false;
      for (const auto& [f, name] : kFieldNames) {
        known = known || ((fields & f) && key == name);
      }
      if (!known) {
        fail(key_text(key),
             "unknown key" + for_kind(kind) + " (expected " + expected_keys(kind) + ")");
      }
    }
  }

  double read_time(const json& obj) const {
    const auto t_it = obj.find("t");
    if (t_it == obj.end()) {
      fail("t", "missing required key (expected simulated time in seconds >= 0)");
    }
    if (!t_it->is_number()) {
      wrong_type("t", *t_it, "simulated time in seconds >= 0");
    }
    const double t = t_it->get<double>();
    if (std::string p = time_problem(t); !p.empty()) {
      fail("t", p);
    }
    return t;
  }

  /// The fields `absent` (those of a kind with "on" while it is false) must not be given;
  /// touch's outline may also be [] (read_outline checks it).
  void check_absent(const json& obj, CommandKind kind, unsigned absent) const {
    for (const auto& [f, name] : kFieldNames) {
      if ((absent & f) && f != kFOutline && obj.contains(name)) {
        fail(name, "must be absent" + for_kind(kind) + " when \"on\" is false");
      }
    }
  }

  /// "target" and "name".
  void read_words(const json& obj, Command& c, unsigned live) const {
    if (live & kFTarget) {
      const json& j = required(obj, kFTarget, "target", c.kind);
      if (!j.is_string()) {
        wrong_type("target", j, target_expectation(c.kind));
      }
      const std::string& s = j.get_ref<const std::string&>();
      for (CommandTarget t : targets_of(c.kind)) {
        if (core::to_string(t) == s) {
          c.target = t;
        }
      }
      if (c.target == CommandTarget::kNone) {
        fail("target", in_quotes(s) + " is not allowed" + for_kind(c.kind) + " (expected " +
                           target_expectation(c.kind) + ")");
      }
    }
    if (live & kFName) {
      const json& j = required(obj, kFName, "name", c.kind);
      if (!j.is_string()) {
        wrong_type("name", j, field_expectation(kFName, c.kind));
      }
      c.name = j.get<std::string>();
      if (std::string p = name_problem(c.kind, c.name); !p.empty()) {
        fail("name", p);
      }
    }
  }

  /// "dir": [x, y, z], or [x, y] for emit (z = 0).
  void read_direction(const json& obj, Command& c) const {
    const json& j = required(obj, kFDir, "dir", c.kind);
    std::array<double, 3> d{};
    if (dir_size(c.kind) == 2) {
      const auto d2 = numbers<2>(j, "dir", kFDir, c.kind);
      d = {d2[0], d2[1], 0.0};
    } else {
      d = numbers<3>(j, "dir", kFDir, c.kind);
    }
    const std::span<const double> given(d.data(), dir_size(c.kind));
    for (std::size_t i = 0; i < given.size(); ++i) {
      if (std::string p = coordinate_problem(c.kind, given[i]); !p.empty()) {
        fail(element_field("dir", i), p);
      }
    }
    if (std::string p = direction_problem(given); !p.empty()) {
      fail("dir", p);
    }
    c.direction = {static_cast<float>(d[0]), static_cast<float>(d[1]), static_cast<float>(d[2])};
  }

  /// The fields after "dir": the optional "joy", "pressure" and "color", and "width".
  void read_tail(const json& obj, Command& c, unsigned live) const {
    if (const auto it = obj.find("joy"); (live & kFJoy) && it != obj.end()) {
      const auto j = numbers<2>(*it, "joy", kFJoy, c.kind);
      for (std::size_t i = 0; i < 2; ++i) {
        if (std::string p = joystick_problem(c.kind, j[i]); !p.empty()) {
          fail(element_field("joy", i), p);
        }
      }
      c.joystick = {static_cast<float>(j[0]), static_cast<float>(j[1])};
    }
    if (const auto it = obj.find("pressure"); (live & kFPressure) && it != obj.end()) {
      const double v = number(*it, "pressure", kFPressure, c.kind);
      if (std::string p = pressure_problem(c.kind, v); !p.empty()) {
        fail("pressure", p);
      }
      c.pressure = static_cast<float>(v);
    }
    if (live & kFWidth) {
      const double v = number(required(obj, kFWidth, "width", c.kind), "width", kFWidth, c.kind);
      if (std::string p = width_problem(c.kind, v); !p.empty()) {
        fail("width", p);
      }
      c.width = static_cast<float>(v);
    }
    if (const auto it = obj.find("color"); (live & kFColor) && it != obj.end()) {
      const std::string expected = field_expectation(kFColor, c.kind);
      if (!it->is_string()) {
        wrong_type("color", *it, expected);
      }
      const std::string& text = it->get_ref<const std::string&>();
      core::Rgba8 rgba;
      if (!core::json::hex_color(text, rgba)) {
        fail("color", "invalid colour " + in_quotes(text) + " (expected " + expected + ")");
      }
      if (rgba.a == 0) {
        fail("color",
             in_quotes(text) + " has alpha 0, which is invisible (expected " + expected + ")");
      }
      c.rgba = rgba.packed();
    }
  }

  /// The N numbers of an array field ("pos", "dir": 3, "joy": 2) as read, not yet checked
  /// for range.
  template <std::size_t N>
  std::array<double, N> numbers(const json& j, std::string_view name, Field f,
                                CommandKind kind) const {
    if (!j.is_array()) {
      wrong_type(name, j, field_expectation(f, kind));
    }
    if (j.size() != N) {
      fail(name, "has " + std::to_string(j.size()) + (j.size() == 1 ? " number" : " numbers") +
                     " (expected " + field_expectation(f, kind) + ")");
    }
    std::array<double, N> v{};
    for (std::size_t i = 0; i < N; ++i) {
      v[i] = number(j[i], element_field(name, i), f, kind);
    }
    return v;
  }

  /// "pos": required (for a kind with "on", hand and erase, while it is true; check_absent()
  /// refuses it while it is false, as touch's outline).
  void read_position(const json& obj, Command& c) const {
    const auto p = numbers<3>(required(obj, kFPos, "pos", c.kind), "pos", kFPos, c.kind);
    for (std::size_t i = 0; i < 3; ++i) {
      if (std::string why = coordinate_problem(c.kind, p[i]); !why.empty()) {
        fail(element_field("pos", i), why);
      }
    }
    c.position = {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
  }

  void read_outline(const json& obj, Command& c) const {
    const auto it = obj.find("outline");
    if (!c.on) {
      if (it != obj.end() && !(it->is_array() && it->empty())) {
        if (!it->is_array()) {
          wrong_type("outline", *it, "absent or [] when \"on\" is false");
        }
        fail("outline", "must be absent or [] when \"on\" is false (got " +
                            std::to_string(it->size()) + " vertices)");
      }
      return;
    }
    if (it == obj.end()) {
      fail("outline", "missing required key for \"touch\" when \"on\" is true (expected " +
                          field_expectation(kFOutline, c.kind) + ")");
    }
    if (!it->is_array()) {
      wrong_type("outline", *it, field_expectation(kFOutline, c.kind));
    }
    if (std::string p = outline_size_problem(it->size()); !p.empty()) {
      fail("outline", p);
    }
    c.points.reserve(it->size());
    std::size_t i = 0;
    for (const json& v : *it) {
      const std::string field = "outline[" + std::to_string(i) + "]";
      if (!v.is_array()) {
        wrong_type(field, v, "a vertex [x, y] in metres");
      }
      if (v.size() != 2) {
        fail(field,
             "has " + std::to_string(v.size()) + " numbers (expected a vertex [x, y] in metres)");
      }
      Vec2 p;
      p.x = coordinate(v[0], vertex_field(i, 0), c.kind);
      p.y = coordinate(v[1], vertex_field(i, 1), c.kind);
      c.points.push_back(p);
      ++i;
    }
  }

  std::string prefix_;
  std::size_t column_offset_;
};

constexpr std::string_view kBom = "\xEF\xBB\xBF";

bool is_blank_or_comment(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  return first == std::string_view::npos || line[first] == '#';
}

/// Parses a stream line by line; shared by parse_command_stream() and load_command_stream().
class StreamParser {
 public:
  explicit StreamParser(std::string_view source) : source_(source) {}

  /// Takes the next line (without its '\n'). Throws Failure on an error.
  void feed(std::string_view line) {
    ++line_no_;
    if (line.size() > kMaxCommandLineBytes) {
      too_long();
    }
    std::size_t column_offset = 0;
    if (line_no_ == 1 && line.substr(0, kBom.size()) == kBom) {
      line.remove_prefix(kBom.size());
      column_offset = kBom.size();
    }
    if (!line.empty() && line.back() == '\r') {
      line.remove_suffix(1);
    }
    if (is_blank_or_comment(line)) {
      return;
    }
    LineParser p(source_, line_no_, column_offset);
    Command c = p.parse(line);
    if (!out_.empty() && c.t < out_.back().t) {
      p.fail("t", order_problem(c.t, out_.back().t, "line " + std::to_string(prev_line_)));
    }
    prev_line_ = line_no_;
    out_.push_back(std::move(c));
  }

  /// The line being read grew past the limit (the next line's number is line_no_ + 1).
  [[noreturn]] void too_long_next() {
    ++line_no_;
    too_long();
  }

  std::vector<Command>& commands() { return out_; }

 private:
  [[noreturn]] void too_long() const {
    LineParser(source_, line_no_, 0)
        .fail("line", "longer than 1 MiB (" + std::to_string(kMaxCommandLineBytes) +
                          " bytes; one command per line)");
  }

  std::string_view source_;
  std::size_t line_no_ = 0;
  std::size_t prev_line_ = 0;
  std::vector<Command> out_;
};

std::string what_of(const std::exception& e) {
  if (dynamic_cast<const std::bad_alloc*>(&e) != nullptr) {
    return "out of memory";
  }
  return printable(e.what(), 200);
}

}  // namespace

// ------------------------------------------------------------------------------------------

core::Result<Command> parse_command(std::string_view line_text, std::string_view source_name,
                                    std::size_t line_number) {
  try {
    std::string_view line = line_text;
    if (!line.empty() && line.back() == '\n') {
      line.remove_suffix(1);
      if (!line.empty() && line.back() == '\r') {
        line.remove_suffix(1);
      }
    }
    LineParser p(source_name, line_number, 0);
    if (line.size() > kMaxCommandLineBytes) {
      p.fail("line", "longer than 1 MiB (" + std::to_string(kMaxCommandLineBytes) +
                         " bytes; one command per line)");
    }
    if (line.find('\n') != std::string_view::npos) {
      p.fail("line", "holds a line break (expected one command on one line)");
    }
    if (is_blank_or_comment(line)) {
      p.fail("line", "is blank or a comment (expected a command {\"t\": ..., \"cmd\": ...})");
    }
    return p.parse(line);
  } catch (const Failure& f) {
    return core::Error{f.message};
  } catch (const std::exception& e) {
    return core::Error{printable(source_name, 4096) + ":" + std::to_string(line_number) +
                       ": cannot parse: " + what_of(e)};
  } catch (...) {
    return core::Error{printable(source_name, 4096) + ":" + std::to_string(line_number) +
                       ": cannot parse: unknown error"};
  }
}

core::Result<std::vector<Command>> parse_command_stream(std::string_view text,
                                                        std::string_view source_name) {
  try {
    StreamParser p(source_name);
    while (!text.empty()) {
      const std::size_t nl = text.find('\n');
      const std::string_view line = text.substr(0, nl);
      p.feed(line);
      if (nl == std::string_view::npos) {
        break;
      }
      text.remove_prefix(nl + 1);
    }
    return std::move(p.commands());
  } catch (const Failure& f) {
    return core::Error{f.message};
  } catch (const std::exception& e) {
    return core::Error{printable(source_name, 4096) + ": cannot parse: " + what_of(e)};
  } catch (...) {
    return core::Error{printable(source_name, 4096) + ": cannot parse: unknown error"};
  }
}

core::Result<std::vector<Command>> load_command_stream(const std::string& path) {
  const std::string name = printable(path, 4096);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return core::Error{name + ": cannot open: " + errno_text(errno)};
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  try {
    StreamParser p(path);
    std::string pending;  // the start of a line whose '\n' has not been read yet
    std::array<char, 1 << 16> buf{};
    for (;;) {
      const ssize_t got = ::read(fd, buf.data(), buf.size());
      if (got < 0) {
        if (errno == EINTR) {
          continue;
        }
        return core::Error{name + ": cannot read: " + errno_text(errno)};
      }
      if (got == 0) {
        break;
      }
      std::string_view chunk(buf.data(), std::size_t(got));
      for (;;) {
        const std::size_t nl = chunk.find('\n');
        if (nl == std::string_view::npos) {
          if (pending.size() + chunk.size() > kMaxCommandLineBytes) {
            p.too_long_next();
          }
          pending.append(chunk);
          break;
        }
        if (pending.empty()) {
          p.feed(chunk.substr(0, nl));
        } else {
          pending.append(chunk.substr(0, nl));
          p.feed(pending);
          pending.clear();
        }
        chunk.remove_prefix(nl + 1);
      }
    }
    if (!pending.empty()) {
      p.feed(pending);
    }
    return std::move(p.commands());
  } catch (const Failure& f) {
    return core::Error{f.message};
  } catch (const std::exception& e) {
    return core::Error{name + ": cannot read: " + what_of(e)};
  } catch (...) {
    return core::Error{name + ": cannot read: unknown error"};
  }
}

core::Status validate_command(const Command& command) {
  std::string p = command_problem(command);
  if (p.empty()) {
    return {};
  }
  return core::Error{std::move(p)};
}

Command normalized(const Command& command) {
  Command n;
  n.t = command.t;
  n.kind = command.kind;
  const unsigned live = live_fields(command);
  if (live & kFTarget) {
    n.target = command.target;
  }
  if (live & kFName) {
    n.name = command.name;
  }
  if (live & kFX) {
    n.point.x = command.point.x;
  }
  if (live & kFY) {
    n.point.y = command.point.y;
  }
  if (live & kFOn) {
    n.on = command.on;
  }
  if (live & kFValue) {
    n.value = command.value;
  }
  if (live & kFOutline) {
    n.points = command.points;
  }
  if (live & kFPos) {
    n.position = command.position;
  }
  if (live & kFDir) {
    n.direction = command.direction;
    if (dir_size(command.kind) == 2) {
      n.direction.z = 0.0f;
    }
  }
  if (live & kFJoy) {
    n.joystick = command.joystick;
  }
  if (live & kFPressure) {
    n.pressure = command.pressure;
  }
  if (live & kFWidth) {
    n.width = command.width;
  }
  if (live & kFColor) {
    n.rgba = command.rgba;
  }
  return n;
}

std::string to_json_line(const Command& c) {
  std::string s = "{\"t\": " + json_number(c.t) + ", \"cmd\": ";
  put_string(s, core::to_string(c.kind));
  const unsigned live = live_fields(c);
  if (live & kFTarget) {
    s += ", \"target\": ";
    put_string(s, core::to_string(c.target));
  }
  if (live & kFName) {
    s += ", \"name\": ";
    put_string(s, c.name);
  }
  if (live & kFX) {
    s += ", \"x\": " + json_number(c.point.x);
  }
  if (live & kFY) {
    s += ", \"y\": " + json_number(c.point.y);
  }
  if (live & kFOn) {
    s += c.on ? ", \"on\": true" : ", \"on\": false";
  }
  if (live & kFValue) {
    s += ", \"value\": " + json_number(c.value);
  }
  if (live & kFOutline) {
    s += ", \"outline\": [";
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      s += i == 0 ? "[" : ", [";
      s += json_number(c.points[i].x) + ", " + json_number(c.points[i].y) + "]";
    }
    s += "]";
  }
  const auto vec3 = [](Vec3 v) {
    return "[" + json_number(v.x) + ", " + json_number(v.y) + ", " + json_number(v.z) + "]";
  };
  if (live & kFPos) {
    s += ", \"pos\": " + vec3(c.position);
  }
  if (live & kFDir) {
    s += ", \"dir\": " + (dir_size(c.kind) == 2 ? "[" + json_number(c.direction.x) + ", " +
                                                      json_number(c.direction.y) + "]"
                                                : vec3(c.direction));
  }
  // Optional fields: only when not the default in bits (-0.0 is written).
  const auto is_default = [](float v) { return std::bit_cast<std::uint32_t>(v) == 0u; };
  if ((live & kFJoy) && !(is_default(c.joystick.x) && is_default(c.joystick.y))) {
    s += ", \"joy\": [" + json_number(c.joystick.x) + ", " + json_number(c.joystick.y) + "]";
  }
  if ((live & kFPressure) && !is_default(c.pressure)) {
    s += ", \"pressure\": " + json_number(c.pressure);
  }
  if (live & kFWidth) {
    s += ", \"width\": " + json_number(c.width);
  }
  if ((live & kFColor) && c.rgba != 0) {
    s += ", \"color\": " + core::json::color_text(core::Rgba8::unpack(c.rgba));
  }
  s += "}";
  return s;
}

core::Status save_command_stream(const std::string& path, std::span<const Command> commands) {
  const std::string name = printable(path, 4096);
  try {
    std::string text;
    for (std::size_t i = 0; i < commands.size(); ++i) {
      std::string p = command_problem(commands[i]);
      if (p.empty() && i > 0 && commands[i].t < commands[i - 1].t) {
        p = "t: ";
        p += order_problem(commands[i].t, commands[i - 1].t, "command " + std::to_string(i));
      }
      if (!p.empty()) {
        return core::Error{name + ": command " + std::to_string(i + 1) + ": " + p};
      }
      text += to_json_line(commands[i]);
      text += '\n';
    }
    return io::write_file_atomic(path, std::span<const char>(text.data(), text.size()));
  } catch (const std::exception& e) {
    return core::Error{name + ": cannot write file: " + what_of(e)};
  }
}

core::Status CommandRecorder::record(const Command& command) {
  const std::string n = std::to_string(commands_.size() + 1);
  std::string p = command_problem(command);
  if (p.empty() && !commands_.empty() && command.t < commands_.back().t) {
    p = "t: " +
        order_problem(command.t, commands_.back().t, "command " + std::to_string(commands_.size()));
  }
  if (!p.empty()) {
    return core::Error{"command " + n + ": " + p};
  }
  commands_.push_back(normalized(command));
  return {};
}

core::Status CommandRecorder::save(const std::string& path) const {
  return save_command_stream(path, commands_);
}

std::vector<std::vector<core::Vec2>> strokes(std::span<const core::Command> commands,
                                             core::CommandTarget target) {
  std::vector<std::vector<core::Vec2>> out;
  bool open = false;
  for (const core::Command& c : commands) {
    const bool begins = c.kind == core::CommandKind::kStrokeBegin;
    if (open && (c.kind == core::CommandKind::kStrokeEnd || begins)) open = false;  // as the engine
    if (begins && c.target == target) {
      out.emplace_back(1, c.point);
      open = true;
    } else if (open && c.kind == core::CommandKind::kStrokeExtend) {
      out.back().push_back(c.point);
    }
  }
  return out;
}

std::vector<core::Vec2> first_stroke(std::span<const core::Command> commands,
                                     core::CommandTarget target) {
  auto all = strokes(commands, target);
  return all.empty() ? std::vector<core::Vec2>{} : std::move(all.front());
}

}  // namespace flowsculpt::session
