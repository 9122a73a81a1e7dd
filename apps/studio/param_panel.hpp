#pragma once
/// The settings panel drawn from an engine's parameter table (core/param_table.hpp): one
/// collapsing header per group, a label column as wide as the longest label (labels go above
/// the sliders when the panel is too narrow for both), the unit in the slider, the table's
/// tooltip with the range and default, a checkbox for a toggle row. The ranges are the
/// table's, so the panel cannot disagree with the files, the "set" Command or --set.
#include <cstddef>
#include <functional>
#include <span>
#include <string>

#include "core/param_table.hpp"

namespace flowsculpt::studio {

/// How a row's slider is set up: the table's range (an open lower bound "(0, 1]" starts just
/// inside it, 1e-4 of the range up), logarithmic or not, and the printf format.
struct SliderSpec {
  float lo = 0.0f, hi = 1.0f;
  bool log = false;
  std::string format;
};
SliderSpec slider_spec(const core::ParamInfo& p);

/// The tooltip of a row: the table's words, then "Range ... · default ... · set name=...".
std::string tooltip_text(const core::ParamInfo& p);

/// One row to draw and its current value (written back when the person changes it).
struct PanelRow {
  const core::ParamInfo* info = nullptr;
  float value = 0.0f;
};

/// Draws the picture of row i into its open tooltip, above the text (tip_preview.hpp).
using RowPicture = std::function<void(std::size_t row)>;

/// Draws `rows` (grouped by info->group in the order groups first appear); returns the index
/// of the row the person changed this frame (its new value in rows[i].value), or -1. With
/// `picture`, a row's tooltip shows it above the text.
int param_panel(std::span<PanelRow> rows, const RowPicture& picture = {});

}  // namespace flowsculpt::studio
