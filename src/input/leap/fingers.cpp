#include "input/leap/fingers.hpp"

#include <cmath>

namespace flowsculpt::input::leap {

using core::Vec3;

namespace {

Vec3 unit(Vec3 v) {
  const float n = length(v);
  return n > 0.0f ? v * (1.0f / n) : Vec3{};
}

}  // namespace

HandGeometry measure(const LeapHand& hand, const FingerOptions& o) {
  HandGeometry g;
  g.palm = hand.palm;
  g.dir = unit(hand.direction);
  g.down = unit(hand.normal);
  // s points to the thumb's side: d × n for a right hand (d forward, n down → s to the left
  // of a palm-down right hand, where its thumb is), the mirror for a left hand.
  g.side = unit(cross(g.dir, g.down));
  if (hand.type == HandType::kLeft) g.side = g.side * -1.0f;

  const LeapFinger& mid = hand.fingers[finger::kMiddle];
  float h = length(mid.mcp - hand.palm) + length(mid.pip - mid.mcp) + length(mid.dip - mid.pip) +
            length(mid.tip - mid.dip);
  if (!(h >= 1.0f)) h = 1.0f;  // also NaN: never divide by ~0
  g.size_mm = h;
  g.pinch_mm = length(hand.fingers[finger::kThumb].tip - hand.fingers[finger::kIndex].tip);
  g.pinch = g.pinch_mm / h;

  // Thumb ([seed000 §3]: palm → tip against the reference vectors).
  const Vec3 vt = hand.fingers[finger::kThumb].tip - hand.palm;
  g.score[finger::kThumb] =
      (o.thumb[0] * dot(vt, g.side) + o.thumb[1] * dot(vt, g.dir)) / h - o.thumb[2];
  for (int f = finger::kIndex; f < finger::kCount; ++f) {
    const LeapFinger& fg = hand.fingers[std::size_t(f)];
    if (o.method == FingerMethod::kChord) {
      g.score[std::size_t(f)] =
          dot(unit(fg.tip - fg.pip), g.dir) - o.chord_threshold[std::size_t(f)];
    } else {
      const Vec3 v = fg.tip - hand.palm;
      const auto& c = o.palm_tip[std::size_t(f)];
      g.score[std::size_t(f)] = (c[0] * dot(v, g.dir) + c[1] * dot(v, g.down)) / h - c[2];
    }
  }
  return g;
}

std::array<bool, finger::kCount> FingerTracker::update(const HandGeometry& g) {
  for (std::size_t f = 0; f < up_.size(); ++f) {
    const float s = g.score[f];
    if (!has_) {
      up_[f] = s > 0.0f;
    } else if (up_[f]) {
      up_[f] = !(s < -opts_.hysteresis);
    } else {
      up_[f] = s > opts_.hysteresis;
    }
  }
  has_ = true;
  return up_;
}

}  // namespace flowsculpt::input::leap
