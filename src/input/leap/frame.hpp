#pragma once
/// Leap Motion tracking frames (WebSocket protocol v6, the JSON that LeapJS playback records):
/// the parsed, validated subset that finger recognition needs.
///
/// Every frame is untrusted input. parse_frame() never crashes and never allocates more than a
/// bounded amount: a message over FrameLimits::max_message_bytes, nested deeper than
/// max_depth, with more than max_hands hands or max_pointables pointables, with a missing or
/// mistyped field, a non-finite or absurd coordinate or a zero direction is refused with an
/// error that names the field, and a DropReason for counting (DropCounter) so a flood of bad
/// messages gives one summary line per reason instead of one warning per message.
///
/// Messages are parsed by core/json_reader (the strict reader of every user-written file) and
/// read by the one frame reader that recordings use too (frame_json.hpp).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/math.hpp"
#include "input/hand_state.hpp"

namespace flowsculpt::input::leap {

/// The device's measurement volume [mm], device coordinates (origin at the device, +y up).
struct InteractionBox {
  core::Vec3 center{0.0f, 200.0f, 0.0f};
  core::Vec3 size{235.0f, 235.0f, 147.0f};  ///< each > 0
  bool operator==(const InteractionBox&) const = default;
};

/// One finger of a hand: joint positions [mm], from the knuckle (mcp) to the tip.
struct LeapFinger {
  core::Vec3 mcp, pip, dip, tip;
  /// The tracking service's own "extended" flag. A reference label for tests and the
  /// `hands` tool only: finger recognition never reads it ([seed000 §3] decides from positions).
  bool extended = false;
  bool operator==(const LeapFinger&) const = default;
};

/// Which hand the tracker says a hand is.
enum class HandType : std::uint8_t { kLeft, kRight };

/// One tracked hand. Positions [mm]; directions as sent (non-zero, about unit length).
struct LeapHand {
  std::int64_t id = 0;
  HandType type = HandType::kRight;
  core::Vec3 palm;       ///< palm centre
  core::Vec3 direction;  ///< palm → fingers ([seed000 §3]: "the direction the hand is pointing")
  core::Vec3 normal;     ///< out of the palm, downward for a flat hand ("vertically downward")
  /// Thumb..pinky (finger::kThumb..kPinky).
  std::array<LeapFinger, finger::kCount> fingers{};
  /// The service's pinch/grab strengths in [0, 1]: reference labels only, never input.
  float pinch_strength = 0.0f;
  float grab_strength = 0.0f;
  /// The service's confidence in this hand's pose, as sent (about [0, 1]; 1 when the frame has
  /// none). Not a label: the thumb's hysteresis widens as it falls (fingers.hpp).
  float confidence = 1.0f;
  bool operator==(const LeapHand&) const = default;
};

/// One frame: what the tracker saw at `timestamp_us`.
struct LeapFrame {
  std::int64_t id = 0;
  std::int64_t timestamp_us = 0;  ///< device time [µs], ≥ 0
  InteractionBox box;             ///< the default box when the frame has none
  std::vector<LeapHand> hands;    ///< at most FrameLimits::max_hands
  bool operator==(const LeapFrame&) const = default;
};

/// Bounds on one message; frames beyond them are refused (DropReason).
struct FrameLimits {
  std::size_t max_message_bytes = 1u << 20;  ///< 1 MiB; a v6 frame with two hands is ~7 kB
  int max_depth = 16;                        ///< JSON nesting (a v6 frame needs 5)
  int max_hands = 4;                         ///< the service reports at most 2
  int max_pointables = 20;                   ///< 5 per hand (+ tools)
  float max_abs_mm = 10000.0f;               ///< |coordinate| beyond 10 m is absurd
};

/// Why a message was not a usable frame. Counted by DropCounter.
enum class DropReason : std::uint8_t {
  kTooLarge,           ///< over max_message_bytes
  kTooDeep,            ///< nested deeper than max_depth
  kMalformedJson,      ///< not JSON
  kNotAFrame,          ///< JSON, but not a frame object (playback metadata, a status message...)
  kMissingField,       ///< a required field is absent
  kWrongType,          ///< a field has the wrong type or length
  kNotFinite,          ///< a number beyond the double range (1e400), or the float one for a float
  kOutOfRange,         ///< absurd value: coordinate, zero direction, finger type, negative time
  kTooManyHands,       ///< over max_hands
  kTooManyPointables,  ///< over max_pointables
  kIncompleteHand,     ///< a hand without all five fingers, or one finger twice
  kCount_,
};
inline constexpr int kDropReasonCount = int(DropReason::kCount_);

/// The stable spelling of a reason ("malformed_json").
std::string_view to_string(DropReason reason);

/// A refused message: the reason and a one-line message naming the field.
struct FrameError {
  DropReason reason = DropReason::kMalformedJson;
  std::string message;
};

/// Either a frame or why not.
struct ParseResult {
  bool ok() const { return error.message.empty(); }
  LeapFrame frame;
  FrameError error;
};

/// Parses one v6 frame message (one WebSocket text message). Bounded and crash-free on any
/// input. Keys it does not read are ignored; a key given twice counts once, the last time.
ParseResult parse_frame(std::string_view json, const FrameLimits& limits = {});

/// The v6 JSON text of `frame` (the fields LeapFrame holds; pointable ids are hand id × 10 +
/// finger type). parse_frame(to_json_text(f)) == f: floats are written exactly.
std::string to_json_text(const LeapFrame& frame);

/// Counts refused messages per reason; a summary instead of one warning per message.
class DropCounter {
 public:
  /// Counts `error`; remembers the first message of each reason for the summary.
  void add(const FrameError& error);
  std::uint64_t count(DropReason reason) const { return counts_[std::size_t(reason)]; }
  std::uint64_t total() const;
  /// "dropped 3 frames: malformed_json 2 (first: ...), not_finite 1 (first: ...)", or "" when
  /// nothing was dropped.
  std::string summary() const;

 private:
  std::array<std::uint64_t, kDropReasonCount> counts_{};
  std::array<std::string, kDropReasonCount> first_{};
};

}  // namespace flowsculpt::input::leap
