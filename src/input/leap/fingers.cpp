#include "input/leap/fingers.hpp"

#include <algorithm>
#include <cmath>

namespace flowsculpt::input::leap {

using core::Vec3;

namespace {

Vec3 unit(Vec3 v) {
  const float n = length(v);
  return n > 0.0f ? v * (1.0f / n) : Vec3{};
}

/// The sum of a finger's bone chords mcp → pip → dip → tip [mm].
float chord_length(const LeapFinger& f) {
  return length(f.pip - f.mcp) + length(f.dip - f.pip) + length(f.tip - f.dip);
}

}  // namespace

float ThumbBand::half_band(float confidence) const {
  return base + per_doubt * (1.0f - std::clamp(confidence, 0.0f, 1.0f));
}

FingerOptions FingerOptions::palm_thumb() {
  FingerOptions o;
  o.thumb_method = ThumbMethod::kPalmTip;
  o.thumb_band = {o.hysteresis, 0.0f, 0.0f};
  return o;
}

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
  float h = length(mid.mcp - hand.palm) + chord_length(mid);
  if (!(h >= 1.0f)) h = 1.0f;  // also NaN: never divide by ~0
  g.size_mm = h;
  const LeapFinger& thumb = hand.fingers[finger::kThumb];
  float lt = chord_length(thumb);
  if (!(lt >= 1.0f)) lt = 1.0f;
  g.thumb_mm = lt;
  g.confidence = std::isfinite(hand.confidence) ? std::clamp(hand.confidence, 0.0f, 1.0f) : 0.0f;
  g.pinch_mm = length(thumb.tip - hand.fingers[finger::kIndex].tip);
  g.pinch = g.pinch_mm / h;

  if (o.thumb_method == ThumbMethod::kJoints) {
    // The tip's reach past the index knuckle, in thumb lengths.
    const Vec3 vt = thumb.tip - hand.fingers[finger::kIndex].mcp;
    const auto& c = o.thumb_joints;
    g.score[finger::kThumb] = (c[0] * dot(vt, g.side) + c[1] * dot(vt, g.dir)) / lt - c[2];
  } else {
    // [seed000 §3]: palm → tip against the reference vectors.
    const Vec3 vt = thumb.tip - hand.palm;
    g.score[finger::kThumb] =
        (o.thumb[0] * dot(vt, g.side) + o.thumb[1] * dot(vt, g.dir)) / h - o.thumb[2];
  }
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
    float band = opts_.hysteresis;
    if (f == finger::kThumb) {
      // A hand the tracker barely sees keeps its thumb; otherwise the band widens with doubt.
      if (has_ && g.confidence < opts_.thumb_band.hold_below) continue;
      band = opts_.thumb_band.half_band(g.confidence);
    }
    if (!has_) {
      up_[f] = s > 0.0f;
    } else if (up_[f]) {
      up_[f] = !(s < -band);
    } else {
      up_[f] = s > band;
    }
  }
  has_ = true;
  return up_;
}

}  // namespace flowsculpt::input::leap
