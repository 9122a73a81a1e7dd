#pragma once
/// Reading a parameter-table row's value from a file (core/param_table.hpp, core/json_reader.hpp):
/// the preset and scene readers share it, so a file takes exactly what the table allows.
#include <string>

#include "core/json_reader.hpp"
#include "core/param_table.hpp"

namespace flowsculpt::core::json {

/// The value of row `p` at `n`: a number in the row's range, and the float nearest to the
/// text in it too (1e-50 is > 0 but 0 in single precision); a toggle row takes true or false
/// (1 or 0). Fails with "FILE:LINE:COL: FIELD: must be in RANGE, got TEXT".
float param_value(const Node& n, const std::string& field, const ParamInfo& p);

}  // namespace flowsculpt::core::json
