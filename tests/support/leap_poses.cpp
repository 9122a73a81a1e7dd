#include "support/leap_poses.hpp"

#include <cmath>

namespace flowsculpt::test {

leap::LeapHand build_hand(leap::HandType type, Vec3 palm, const Pose& pose, std::int64_t id) {
  const Vec3 d{0, 0, -1}, n{0, -1, 0};
  const Vec3 s = type == leap::HandType::kRight ? Vec3{-1, 0, 0} : Vec3{1, 0, 0};
  leap::LeapHand h;
  h.id = id;
  h.type = type;
  h.palm = palm;
  h.direction = d;
  h.normal = n;
  const float side[5] = {30, 22, 3, -15, -32};
  for (int f = 1; f < 5; ++f) {
    leap::LeapFinger& g = h.fingers[std::size_t(f)];
    g.mcp = palm + d * 40.0f + s * side[f];
    if (pose.fingers[std::size_t(f)] != '.') {
      g.pip = g.mcp + d * 40.0f;
      g.dip = g.pip + d * 25.0f;
      g.tip = g.dip + d * 20.0f;
    } else {  // curled under the palm; the same bone lengths (40, 25, 20 mm)
      g.pip = g.mcp + n * 39.0f + d * 9.0f;
      g.dip = g.pip - d * 24.0f + n * 7.0f;
      g.tip = g.dip - d * 16.0f - n * 12.0f;
    }
  }
  leap::LeapFinger& t = h.fingers[finger::kThumb];
  t.mcp = palm + s * 30.0f + d * 5.0f;
  if (pose.fingers[0] != '.') {
    t.pip = palm + s * 55.0f + d * 20.0f;
    t.dip = palm + s * 72.0f + d * 30.0f;
    t.tip = palm + s * 88.0f + d * 38.0f;
  } else {  // folded across the palm
    t.pip = palm + s * 20.0f + d * 25.0f + n * 10.0f;
    t.dip = palm + s * 10.0f + d * 38.0f + n * 18.0f;
    t.tip = palm + s * 5.0f + d * 45.0f + n * 25.0f;
  }
  if (pose.pinch_gap >= 0.0f) {  // TI... with the tips meeting beside the hand
    leap::LeapFinger& i = h.fingers[finger::kIndex];
    i.pip = palm + d * 55.0f + s * 47.0f;
    i.dip = palm + d * 60.0f + s * 62.0f;
    i.tip = palm + d * 64.0f + s * 75.0f;
    t.tip = i.tip - d * pose.pinch_gap;  // toward the wrist
    t.dip = t.tip - s * 14.0f - d * 6.0f;
    t.pip = t.dip - s * 16.0f - d * 6.0f;
  }
  return h;
}

std::string frame_text(std::int64_t index, double fps, const Hands& h) {
  leap::LeapFrame f;
  f.id = index;
  f.timestamp_us = 1'000'000 + std::int64_t(std::llround(double(index) * 1e6 / fps));
  if (h.left) f.hands.push_back(build_hand(leap::HandType::kLeft, h.left_palm, h.left_pose, 1));
  if (h.right) {
    f.hands.push_back(build_hand(leap::HandType::kRight, h.right_palm, h.right_pose, 2));
  }
  return leap::to_json_text(f);
}

}  // namespace flowsculpt::test
