#pragma once
/// One description of an engine parameter (STYLE.md: "one parameter description drives the GUI
/// panel, the preset file and the CLI flag"). Each engine keeps one table of these rows
/// (sph2d::shape_params(), sketch3d::float_params()); the studio panel, the file readers, the
/// "set" Command, validate() and `--set NAME=VALUE` all read it, so a parameter is added by
/// one row and the consumers cannot disagree about its range.
#include <algorithm>
#include <span>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace flowsculpt::core {

/// A slider (any value in the range) or an on/off switch (0 or 1, a checkbox; files say
/// true/false).
enum class ParamKind : unsigned char { kFloat, kToggle };

/// What a person and a program need to know about one scalar parameter.
struct ParamInfo {
  std::string_view name;     ///< the key of the "set" Command and of --set ("attraction")
  std::string_view label;    ///< what the panel shows ("Pull strength")
  std::string_view unit;     ///< for labels and messages ("m/s^2"; "" for factors)
  float lo = 0.0f;           ///< lower bound
  bool lo_open = false;      ///< lower bound excluded: the range is (lo, hi]
  float hi = 1.0f;           ///< upper bound (always included)
  float def = 0.0f;          ///< the default (the engine struct's initializer; a test checks)
  float step = 0.0f;         ///< the panel's resolution, shown digits follow it (0: 3 digits)
  bool log = false;          ///< a logarithmic slider (the range spans decades)
  std::string_view tooltip;  ///< what the value does to the picture, in an artist's words
  std::string_view group;    ///< the panel's collapsing header
  ParamKind kind = ParamKind::kFloat;
};

/// v in the row's range (false for NaN; a toggle takes exactly 0 or 1).
bool in_range(const ParamInfo& p, float v);
/// "[-1000, 1000] m/s^2", "(0, 1] m", "0 or 1": the range for messages, docs and tooltips.
std::string range_text(const ParamInfo& p);
/// Ok when in range, else "FIELD: must be in RANGE, got V" (FIELD: p.name unless given).
Status check(const ParamInfo& p, float v, std::string_view field = {});
/// "a, b, c": every row's name, for "unknown parameter" messages. Row: ParamInfo or a struct
/// derived from it (an engine's row adds where the value lives).
template <class Row>
std::string name_list(std::span<const Row> rows) {
  std::string names;
  for (const ParamInfo& r : rows) names.append(names.empty() ? "" : ", ").append(r.name);
  return names;
}
/// The row called `name`, or nullptr.
template <class Row>
const Row* find(std::span<const Row> rows, std::string_view name) {
  const auto it = std::find_if(rows.begin(), rows.end(),
                               [&](const ParamInfo& r) { return r.name == name; });
  return it == rows.end() ? nullptr : &*it;
}
/// "unknown parameter "x" (expected a, b, c)".
Error unknown_param(std::string_view name, const std::string& expected);
/// The panel's printf format for the row: digits after the step, then the unit ("%.2f m/s").
std::string slider_format(const ParamInfo& p);

/// "NAME=VALUE" of a command-line --set: the name and the value read as a float. The error
/// says what was expected ("expected NAME=VALUE, e.g. attraction=50").
struct Assignment {
  std::string name;
  float value = 0.0f;
};
Result<Assignment> parse_assignment(std::string_view text);

}  // namespace flowsculpt::core
