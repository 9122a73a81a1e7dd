#pragma once
/// Synthetic Leap v6 frames built from hand poses, for tests (test_leap_gestures, test_studio).
#include <cstdint>
#include <string>

#include "core/math.hpp"
#include "input/hand_state.hpp"
#include "input/leap/frame.hpp"

namespace flowsculpt::test {

namespace leap = flowsculpt::input::leap;
namespace finger = flowsculpt::input::finger;
using flowsculpt::core::Vec3;

// ---------------------------------------------------------------------------------------------
// A pose builder: a flat hand over the device, palm down (n = −y), pointing away from the
// user (d = −z); the thumb side s is −x for the right hand, +x for the left. Millimetres.

/// The fingers up and an optional pinch of one hand.
struct Pose {
  std::string fingers = ".....";  // thumb..pinky, a letter = up
  float pinch_gap = -1.0f;        // ≥ 0: thumb and index meet at the side, tips this far apart
};

/// A hand of `type` with its palm at `palm` [mm] in `pose`, as the service reports it.
leap::LeapHand build_hand(leap::HandType type, Vec3 palm, const Pose& pose, std::int64_t id);

/// Which hands a frame holds, their palms [mm] and their poses.
struct Hands {
  bool left = false, right = false;
  Vec3 left_palm{-80, 200, 0}, right_palm{60, 200, 0};
  Pose left_pose, right_pose;
};

/// Frame `index` at `fps` with the hands `h`, in text as the service would send it (parsed back
/// by the code under test).
std::string frame_text(std::int64_t index, double fps, const Hands& h);

}  // namespace flowsculpt::test
