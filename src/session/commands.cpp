#include "session/commands.hpp"

#include <cmath>
#include <limits>
#include <type_traits>

#include "core/json_reader.hpp"
#include "core/symmetry.hpp"

namespace flowsculpt::session {
namespace {

using core::Command;
using core::CommandKind;
using core::CommandTarget;

/// A number for messages: a double that is a float is shown as that float (100.3, not
/// 100.30000305175781), any other as the double (1e+300, 1e-50).
std::string shown(double v) {
  const bool is_float = std::fabs(v) <= double(std::numeric_limits<float>::max()) &&
                        double(static_cast<float>(v)) == v;
  return is_float ? core::json::fmt(static_cast<float>(v)) : core::json::fmt(v);
}

/// `s` in double quotes, printable and short.
std::string quoted(std::string_view s) {
  std::string out(1, '"');  // appended, not "\"" + ...: g++ 12 warns wrongly (-Wrestrict)
  out += core::json::printable(s, 80);
  out += '"';
  return out;
}

std::string for_kind(CommandKind kind) { return " for " + quoted(core::to_string(kind)); }

/// The two targets a kind accepts (stroke_begin: control, lasso; select: fluid, control).
std::array<CommandTarget, 2> targets_of(CommandKind kind) {
  if (kind == CommandKind::kSelect) {
    return {CommandTarget::kFluid, CommandTarget::kControl};
  }
  return {CommandTarget::kControl, CommandTarget::kLasso};
}

std::string target_expectation(CommandKind kind) {
  const auto t = targets_of(kind);
  return quoted(core::to_string(t[0])) + " or " + quoted(core::to_string(t[1]));
}

/// Why `v` (finite) is not in (0, hi] (`range` spells it) also once rounded to a float, or "".
std::string positive_problem(CommandKind kind, double v, float hi, std::string_view range) {
  const std::string n = shown(v) + " is out of range " + std::string(range) + for_kind(kind);
  if (!(v > 0.0 && v <= hi)) {
    return n;
  }
  if (!(static_cast<float>(v) > 0.0f)) {
    return n + " (it rounds to 0 as a float)";
  }
  return "";
}

/// Why `v` (finite) is not in [lo, hi] (`range` spells it), or "".
std::string range_problem(CommandKind kind, double v, double lo, double hi,
                          std::string_view range) {
  return v >= lo && v <= hi ? ""
                            : shown(v) + " is out of range " + std::string(range) + for_kind(kind);
}

/// Why `v` (finite) is not a whole number in [lo, hi] (`range` spells it), or "".
std::string integer_problem(CommandKind kind, double v, int hi, std::string_view range,
                            int lo = 1) {
  if (std::string p = range_problem(kind, v, lo, hi, range); !p.empty()) return p;
  return v == std::floor(v) ? "" : shown(v) + " is not a whole number" + for_kind(kind);
}

std::string value_problem(CommandKind kind, double v) {
  switch (kind) {
    case CommandKind::kFlow:
      return range_problem(kind, v, 0.0, kMaxFlowSpeed, "0..100");
    case CommandKind::kViscosity:
      return range_problem(kind, v, 0.0, 1.0, "0..1");
    case CommandKind::kBlow:
      return range_problem(kind, v, 0.0, kMaxBlowLevel, "0..100");
    case CommandKind::kRecolor:
      return range_problem(kind, v, 0.0, 1.0, "0..1");
    case CommandKind::kViscosityBegin:
      return positive_problem(kind, v, kMaxViscosity, "(0, 1]");
    case CommandKind::kEmit:
      return positive_problem(kind, v, kMaxEmitSpeed, "(0, 100]");
    case CommandKind::kSymmetry:
      return integer_problem(kind, v, core::kMaxRadialOrder, "1..24");
    default:
      // Below (2 - 2^-24) * 2^127 a double rounds to a finite float (at most FLT_MAX).
      return std::fabs(v) < 0x1.ffffffp+127
                 ? ""
                 : shown(v) + " is out of range for a float (|value| <= 3.40282347e+38)";
  }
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

std::string command_problem(const Command& c) {
  if (!core::in_table(core::kCommandKindNames, c.kind)) {
    return "cmd: unknown kind " + std::to_string(unsigned(c.kind)) + " (expected one of " +
           kind_list() + ")";
  }
  if (std::string p = time_problem(c.t); !p.empty()) {
    return "t: " + p;
  }
  const unsigned live = live_fields(c);
  const auto named = [](std::string field, std::string p) {
    return p.empty() ? p : field + ": " + p;
  };
  const auto number = [&](Field f, const char* field, double v) {
    return (live & f) ? named(field, number_problem(c.kind, f, v)) : "";
  };
  const auto numbers = [&](Field f, const char* field, std::span<const double> v) {
    for (std::size_t i = 0; (live & f) && i < v.size(); ++i) {
      if (std::string p = number_problem(c.kind, f, v[i]); !p.empty()) {
        return core::json::index_path(field, i) + ": " + p;
      }
    }
    return (live & f) && f == kFDir ? named(field, direction_problem(v)) : "";
  };
  const auto outline = [&]() -> std::string {
    if (!(live & kFOutline)) {
      return "";
    }
    if (std::string p = outline_size_problem(c.points.size()); !p.empty()) {
      return "outline: " + p;
    }
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const std::array<double, 2> v = {c.points[i].x, c.points[i].y};
      if (std::string p = numbers(kFOutline, "", v); !p.empty()) {
        return core::json::index_path("outline", i) + p;  // p: "[axis]: what"
      }
    }
    return "";
  };
  const std::array<double, 3> pos = {c.position.x, c.position.y, c.position.z};
  const std::array<double, 3> dir = {c.direction.x, c.direction.y, c.direction.z};
  const std::array<double, 2> joy = {c.joystick.x, c.joystick.y};
  const std::array<double, 4> audio = {c.audio[0], c.audio[1], c.audio[2], c.audio[3]};
  const std::array<double, 3> hsb = {c.hsb.x, c.hsb.y, c.hsb.z};
  const auto hsb_numbers = [&]() -> std::string {
    if (std::string p = numbers(kFHsb, "hsb", hsb); !p.empty()) return p;
    for (std::size_t i = 0; (live & kFHsb) && i < hsb.size(); ++i) {
      if (std::string p = hsb_problem(i, hsb[i]); !p.empty()) {
        return core::json::index_path("hsb", i) + ": " + p;
      }
    }
    return "";
  };
  // In the order of kFieldNames.
  for (const std::string& p : {
           (live & kFTarget) ? named("target", target_problem(c.kind, core::to_string(c.target)))
                             : "",
           (live & kFName) ? named("name", name_problem(c.kind, c.name)) : "",
           number(kFX, "x", c.point.x),
           number(kFY, "y", c.point.y),
           number(kFValue, "value", c.value),
           outline(),
           numbers(kFPos, "pos", pos),
           numbers(kFDir, "dir", std::span<const double>(dir.data(), dir_size(c.kind))),
           numbers(kFJoy, "joy", joy),
           number(kFPressure, "pressure", c.pressure),
           number(kFWidth, "width", c.width),
           (live & kFColor) ? named("color", color_problem(c.rgba)) : "",
           number(kFHand, "hand", c.hand),
           (live & kFMirror) ? named("mirror", mirror_problem(c.mirror)) : "",
           numbers(kFAudio, "audio", audio),
           hsb_numbers(),
       }) {
    if (!p.empty()) {
      return p;
    }
  }
  return "";
}

}  // namespace

unsigned fields_of(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStrokeBegin:
      return kFTarget | kFX | kFY;
    case CommandKind::kStrokeExtend:
      return kFX | kFY;
    case CommandKind::kSelect:
      return kFTarget;
    case CommandKind::kAttract:
    case CommandKind::kScale:
    case CommandKind::kFreeze:
    case CommandKind::kPause:
      return kFOn;
    case CommandKind::kFlow:
    case CommandKind::kViscosityBegin:
    case CommandKind::kViscosity:
      return kFValue;
    case CommandKind::kTouch:
      return kFOn | kFOutline | kFHand;
    case CommandKind::kSetParam:
      return kFName | kFValue;
    case CommandKind::kBrushBegin:
    case CommandKind::kBrushExtend:
      return kFPos | kFDir | kFJoy | kFPressure | kFAudio;
    case CommandKind::kHand:
      return kFOn | kFPos | kFHand;
    case CommandKind::kErase:
      return kFOn | kFPos;
    case CommandKind::kBlow:
      return kFValue | kFPos | kFDir | kFJoy | kFPressure | kFAudio;
    case CommandKind::kModulate:
      return kFName | kFValue | kFColor;
    case CommandKind::kRecolor:
      return kFOn | kFPos | kFValue;
    case CommandKind::kAdjustColor:
      return kFHsb;
    case CommandKind::kPreset:
      return kFName;
    case CommandKind::kEmit:
      return kFX | kFY | kFOn | kFValue | kFDir | kFWidth | kFColor;
    case CommandKind::kSymmetry:
      return kFValue | kFPos | kFDir | kFMirror;
    case CommandKind::kStrokeEnd:
    case CommandKind::kReset:
    case CommandKind::kBrushEnd:
      return 0;
  }
  return 0;
}

unsigned live_fields(const Command& c) {
  const unsigned f = fields_of(c.kind);
  return (f & kFOn) && !c.on ? (kFOn | (f & kFHand)) : f;
}

std::size_t dir_size(CommandKind kind) { return kind == CommandKind::kEmit ? 2 : 3; }

std::string kind_list() { return core::name_list(core::kCommandKindNames); }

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
        case CommandKind::kSymmetry:
          return "radial order, a whole number 1..24 (1: no rotation)";
        case CommandKind::kRecolor:
          return "strength 0..1";
        case CommandKind::kModulate:
          return "the binding's amount: offset A_m, or the weight 0..1 for color (0 removes it)";
        default:
          return "a finite number";
      }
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
    case kFHand:
      return "hand id, 0 or 1 (0: the first hand)";
    case kFMirror:
      return "mirror planes, each of \"x\", \"y\", \"z\" at most once, e.g. \"xz\"";
    case kFAudio:
      return "[level, low, mid, high], each 0..1";
    case kFHsb:
      return "[hue degrees -180..180, saturation -1..1, brightness -1..1]";
  }
  return "?";
}

CommandTarget target_named(CommandKind kind, std::string_view name) {
  for (CommandTarget t : targets_of(kind)) {
    if (core::to_string(t) == name) {
      return t;
    }
  }
  return CommandTarget::kNone;
}

std::string time_problem(double t) {
  if (!std::isfinite(t)) {
    return core::json::fmt(t) + " is not a finite number";
  }
  if (t < 0.0) {
    return core::json::fmt(t) + " is negative (expected simulated time in seconds >= 0)";
  }
  return "";
}

std::string number_problem(CommandKind kind, Field f, double v) {
  if (!std::isfinite(v)) {
    return shown(v) + " is not a finite number";
  }
  switch (f) {
    case kFValue:
      return value_problem(kind, v);
    case kFJoy:
      return range_problem(kind, v, -1.0, 1.0, "-1..1");
    case kFPressure:
      return range_problem(kind, v, 0.0, 1.0, "0..1");
    case kFWidth:
      return positive_problem(kind, v, kMaxEmitWidth, "(0, 1000]");
    case kFHand:
      return integer_problem(kind, v, int(core::kMaxHands) - 1, "0..1", 0);
    case kFAudio:
      return range_problem(kind, v, 0.0, 1.0, "0..1");
    case kFHsb:
      return range_problem(kind, v, -180.0, 180.0, "-180..180");
    default:  // x, y and the components of outline, pos and dir
      return range_problem(kind, v, -kMaxCoordinate, kMaxCoordinate, "-10000..10000");
  }
}

std::string direction_problem(std::span<const double> d) {
  std::string text = "[";
  bool zero = true, zero_as_float = true;
  for (std::size_t i = 0; i < d.size(); ++i) {
    text += (i == 0 ? "" : ", ") + shown(d[i]);
    zero = zero && d[i] == 0.0;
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

std::string hsb_problem(std::size_t i, double v) {
  if (i == 0 || (v >= -1.0 && v <= 1.0)) {
    return "";
  }
  return shown(v) + " is out of range -1..1" + for_kind(CommandKind::kAdjustColor) + " (" +
         (i == 1 ? "saturation" : "brightness") + ")";
}

std::string target_problem(CommandKind kind, std::string_view name) {
  if (target_named(kind, name) != CommandTarget::kNone) {
    return "";
  }
  return quoted(name) + " is not allowed" + for_kind(kind) + " (expected " +
         target_expectation(kind) + ")";
}

std::string name_problem(CommandKind kind, std::string_view name) {
  if (valid_name(kind, name)) {
    return "";
  }
  return quoted(name) +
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

std::string color_problem(std::uint32_t rgba) {
  if (rgba != 0 && (rgba >> 24) == 0) {
    return "alpha 0 is invisible (expected " + field_expectation(kFColor, CommandKind::kEmit) + ")";
  }
  return "";
}

std::string mirror_problem(unsigned mirror) {
  if ((mirror & ~unsigned(core::kMirrorAll)) == 0) return "";
  return "bits " + std::to_string(mirror) + " are not mirror planes (expected " +
         field_expectation(kFMirror, CommandKind::kSymmetry) + ")";
}

std::string mirror_text(std::uint8_t mirror) {
  std::string s;
  for (int i = 0; i < 3; ++i)
    if (mirror & (1u << i)) s += "xyz"[i];
  return s;
}

bool mirror_from_text(std::string_view text, std::uint8_t& mirror) {
  mirror = 0;
  for (char ch : text) {
    const std::size_t i = std::string_view("xyz").find(ch);
    if (i == std::string_view::npos || (mirror & (1u << i))) return false;
    mirror = std::uint8_t(mirror | (1u << i));
  }
  return true;
}

std::string order_problem(double t, double previous_t, const std::string& previous) {
  if (!(t < previous_t)) {
    return "";
  }
  return core::json::fmt(t) + " is earlier than " + core::json::fmt(previous_t) + " on " +
         previous + " (t must not decrease)";
}

core::Status validate_command(const Command& command) {
  std::string p = command_problem(command);
  if (p.empty()) {
    return {};
  }
  return core::Error{std::move(p)};
}

Command normalized(const Command& command) {
  const unsigned live = live_fields(command);
  const auto keep = [live](Field f, const auto& v) {
    return (live & f) ? v : std::remove_cvref_t<decltype(v)>{};
  };
  Command n;
  n.t = command.t;
  n.kind = command.kind;
  n.target = keep(kFTarget, command.target);
  n.name = keep(kFName, command.name);
  n.point = {keep(kFX, command.point.x), keep(kFY, command.point.y)};
  n.on = keep(kFOn, command.on);
  n.value = keep(kFValue, command.value);
  n.points = keep(kFOutline, command.points);
  n.position = keep(kFPos, command.position);
  n.direction = keep(kFDir, command.direction);
  if (dir_size(command.kind) == 2) {
    n.direction.z = 0.0f;
  }
  n.joystick = keep(kFJoy, command.joystick);
  n.pressure = keep(kFPressure, command.pressure);
  n.width = keep(kFWidth, command.width);
  n.rgba = keep(kFColor, command.rgba);
  n.hand = keep(kFHand, command.hand);
  n.mirror = keep(kFMirror, command.mirror);
  n.audio = keep(kFAudio, command.audio);
  n.hsb = keep(kFHsb, command.hsb);
  return n;
}

core::Status CommandRecorder::record(const Command& command) {
  std::string p = command_problem(command);
  if (p.empty() && !commands_.empty()) {
    if (std::string o = order_problem(command.t, commands_.back().t,
                                      "command " + std::to_string(commands_.size()));
        !o.empty()) {
      p = "t: " + o;
    }
  }
  if (!p.empty()) {
    return core::Error{"command " + std::to_string(commands_.size() + 1) + ": " + p};
  }
  commands_.push_back(normalized(command));
  return {};
}

std::vector<std::vector<core::Vec2>> strokes(std::span<const Command> commands,
                                             CommandTarget target) {
  std::vector<std::vector<core::Vec2>> out;
  bool open = false;
  for (const Command& c : commands) {
    const bool begins = c.kind == CommandKind::kStrokeBegin;
    if (open && (c.kind == CommandKind::kStrokeEnd || begins)) open = false;  // as the engine
    if (begins && c.target == target) {
      out.emplace_back(1, c.point);
      open = true;
    } else if (open && c.kind == CommandKind::kStrokeExtend) {
      out.back().push_back(c.point);
    }
  }
  return out;
}

std::vector<core::Vec2> first_stroke(std::span<const Command> commands, CommandTarget target) {
  auto all = strokes(commands, target);
  return all.empty() ? std::vector<core::Vec2>{} : std::move(all.front());
}

}  // namespace flowsculpt::session
