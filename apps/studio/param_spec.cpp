// The panel's view of a parameter-table row, without ImGui (param_panel.hpp): what the
// studio_params test checks against the table.
#include <string>

#include "core/json_reader.hpp"
#include "param_panel.hpp"

namespace flowsculpt::studio {

namespace {
/// Units this long or longer ("(particles/m)^(1/3)") stay in the tooltip, not in the slider.
constexpr std::size_t kMaxUnitInSlider = 6;
}  // namespace

SliderSpec slider_spec(const core::ParamInfo& p) {
  SliderSpec s;
  s.lo = p.lo_open ? p.lo + 1e-4f * (p.hi - p.lo) : p.lo;
  s.hi = p.hi;
  s.log = p.log;
  core::ParamInfo shown = p;
  if (p.unit.size() >= kMaxUnitInSlider) shown.unit = {};
  s.format = core::slider_format(shown);
  return s;
}

std::string tooltip_text(const core::ParamInfo& p) {
  std::string t(p.tooltip);
  t += "\n\nRange " + core::range_text(p) + ", default " +
       (p.kind == core::ParamKind::kToggle ? std::string(p.def != 0.0f ? "on" : "off")
                                           : core::json::fmt(p.def)) +
       ".  Command line: --set " + std::string(p.name) + "=VALUE";
  return t;
}

}  // namespace flowsculpt::studio
