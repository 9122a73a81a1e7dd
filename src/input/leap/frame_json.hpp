#pragma once
/// Internal to flowsculpt_leap: the frame parser on an already parsed JSON value (a recording
/// file is parsed once as a whole, then frame by frame).
#include <nlohmann/json.hpp>

#include "input/leap/frame.hpp"

namespace flowsculpt::input::leap::detail {

/// parse_frame() after the JSON text was parsed; `limits.max_message_bytes` and `max_depth`
/// are the caller's business.
ParseResult parse_frame_value(const nlohmann::json& j, const FrameLimits& limits);

/// Deepest nesting of arrays / objects in `text` (strings skipped), stopping early once it
/// exceeds `stop_above`. Linear, no allocation: guards the JSON parser against nesting bombs.
int json_depth(std::string_view text, int stop_above);

}  // namespace flowsculpt::input::leap::detail
