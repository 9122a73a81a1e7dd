#pragma once
/// Internal to flowsculpt_leap: the one definition of a valid v6 frame, read from the JSON tree
/// of core/json_reader.hpp. A live message is parsed alone (parse_frame); a recording file is
/// parsed as a whole and each entry of its "frames" array read from the tree (parse_recording).
/// Both go through read_frame(), so a message the Recorder keeps is a frame its file reads back.
#include <string>
#include <string_view>

#include "core/json_reader.hpp"
#include "input/leap/frame.hpp"

namespace flowsculpt::input::leap::detail {

/// Why a frame object was refused; thrown by read_frame().
struct FrameRefusal {
  DropReason reason = DropReason::kMalformedJson;
  core::json::Pos pos;  ///< of the offending value, or of the object that lacks a key
  std::string field;    ///< in the frame: "hands[0].palmPosition"; "" for the frame itself
  std::string what;     ///< "not finite"

  /// "FIELD: what" ("what" for the frame itself).
  std::string message() const { return field.empty() ? what : field + ": " + what; }
};

/// The value of `key` in the object `obj`, or nullptr. A key given twice counts once, the last
/// time, as nlohmann::json (which read frames and recordings before) keeps it.
const core::json::Node* member(const core::json::Node& obj, std::string_view key);

/// The frame in `value`, or throws FrameRefusal. `limits.max_message_bytes` and `max_depth`
/// are the parser's business.
LeapFrame read_frame(const core::json::Node& value, const FrameLimits& limits);

}  // namespace flowsculpt::input::leap::detail
