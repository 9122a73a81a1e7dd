#pragma once
/// A detector's strength track as kBlow Commands, so that a sound file drives a headless
/// render or a replay exactly as the live microphone drives the studio (STYLE.md: every way a
/// person acts becomes the same timestamped Commands).
#include <span>
#include <vector>

#include "core/command.hpp"
#include "input/audio/blow_detector.hpp"

namespace flowsculpt::input::audio {

/// Where the cone is and how densely the strength is sampled.
struct BlowCommandOptions {
  core::Vec3 apex{0.0f, 1.6f, 2.0f};   ///< cone apex (the mouth) [m]; Shape mode reads x, y
  core::Vec3 axis{0.0f, 0.0f, -1.0f};  ///< blowing direction (any length > 0)
  double min_interval_s = 1.0 / 60.0;  ///< at most one Command per this interval [s]
  float min_change = 0.01f;            ///< smaller strength changes are not sent
  double t_offset = 0.0;               ///< added to every Command time [s]
};

/// kBlow Commands with value = frame strength: one when the strength first differs from the
/// last sent by ≥ min_change (at most one per min_interval_s), and a value 0 as soon as it
/// reaches 0, and a final value 0 at the last block when the clip ends mid-blow. Times are
/// the frames' block ends plus t_offset, non-decreasing.
std::vector<core::Command> blow_commands(std::span<const BlowFrame> frames,
                                         const BlowCommandOptions& options = {});

}  // namespace flowsculpt::input::audio
