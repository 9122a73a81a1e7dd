#pragma once
/// How often the recognized finger states agree with the tracking service's own `extended`
/// labels: an evaluation for tests and `flowsculpt hands --agreement`, never an input of the
/// rules (docs/hand-tracking.md).
#include <array>
#include <cstdint>
#include <string>

#include "input/hand_state.hpp"
#include "input/leap/tracker.hpp"

namespace flowsculpt::input::leap {

/// Per-finger counts over every hand of the frames added.
struct LabelAgreement {
  std::array<std::int64_t, finger::kCount> agree{};  ///< hands whose finger equals its label
  std::int64_t hands = 0;
  /// Counts each hand `t` holds (its states against its source's labels).
  void add(const TrackedFrame& t);
  /// Fractions in [0, 1]; 0 before any hand.
  double finger(int f) const { return hands ? double(agree[std::size_t(f)]) / double(hands) : 0.0; }
  double all() const;
  double worst() const;
  /// "374 hands: thumb 99.5 %, index 100.0 %, middle 99.2 %, ring 99.7 %, pinky 98.7 %, all
  /// 99.4 %".
  std::string summary() const;
};

}  // namespace flowsculpt::input::leap
