#include "core/param_table.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/json_reader.hpp"
#include "core/param_json.hpp"

namespace flowsculpt::core {

bool in_range(const ParamInfo& p, float v) {
  if (p.kind == ParamKind::kToggle) return v == 0.0f || v == 1.0f;
  return (p.lo_open ? v > p.lo : v >= p.lo) && v <= p.hi;  // false for NaN
}

std::string range_text(const ParamInfo& p) {
  if (p.kind == ParamKind::kToggle) return "0 or 1";
  std::string s = std::string(p.lo_open ? "(" : "[") + json::fmt(p.lo) + ", " + json::fmt(p.hi) + "]";
  if (!p.unit.empty()) s.append(" ").append(p.unit);
  return s;
}

Status check(const ParamInfo& p, float v, std::string_view field) {
  if (in_range(p, v)) return {};
  return Error{std::string(field.empty() ? p.name : field) + ": must be " +
               (p.kind == ParamKind::kToggle ? "" : "in ") + range_text(p) + ", got " +
               json::fmt(v)};
}

Error unknown_param(std::string_view name, const std::string& expected) {
  return Error{"unknown parameter \"" + json::printable(name, 64) + "\" (expected " + expected + ")"};
}

std::string slider_format(const ParamInfo& p) {
  // Digits after the point: enough to show one step (0.05 → 2, 1 → 0); 3 without a step.
  int digits = 3;
  if (p.step > 0.0f) digits = std::clamp(int(std::ceil(-std::log10(p.step) - 1e-4)), 0, 6);
  std::string f = p.log ? std::string("%.3g") : "%." + std::to_string(digits) + "f";
  if (!p.unit.empty()) f.append(" ").append(p.unit);
  return f;
}

Result<Assignment> parse_assignment(std::string_view text) {
  const std::string expected = "expected NAME=VALUE, e.g. attraction=50, got \"" +
                               json::printable(text, 64) + "\"";
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) return Error{expected};
  Assignment a{std::string(text.substr(0, eq)), 0.0f};
  const std::string_view v = text.substr(eq + 1);
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), a.value);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size() || !std::isfinite(a.value))
    return Error{"the value of " + a.name + " must be a number, got \"" + json::printable(v, 32) + "\""};
  return a;
}

float json::param_value(const Node& n, const std::string& field, const ParamInfo& p) {
  if (p.kind == ParamKind::kToggle) return boolean(n, field) ? 1.0f : 0.0f;
  const std::string range = range_text(p);
  const Num v = number(n, field, "a number in " + range);
  const auto in = [&](double x) { return (p.lo_open ? x > p.lo : x >= p.lo) && x <= p.hi; };
  const std::string got = ", got " + printable(n.raw, 32);
  if (!in(v.d)) fail(n.pos, field, "must be in " + range + got);
  if (!in(v.f)) fail(n.pos, field, "must be in " + range + got + " (" + fmt(v.f) + " in single precision)");
  return v.f;
}

}  // namespace flowsculpt::core
