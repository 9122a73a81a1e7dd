#pragma once
/// Pen (graphics tablet) input: the pressure reading → the brush's pen-pressure modulation
/// source ([seed001 §4.4] sources; 0 = no pressure). The device side is the studio's
/// (apps/studio/pen_tablet.cpp: XInput 2 raw events on X11).
#include <algorithm>
#include <cmath>

namespace flowsculpt::input {

/// A pressure valuator's value → [0, 1]: (v − lo) / (hi − lo), clamped; 0 for an empty or
/// reversed range or any value that is not finite.
inline float normalize_pressure(double value, double lo, double hi) {
  if (!std::isfinite(value) || !std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return 0.0f;
  return float(std::clamp((value - lo) / (hi - lo), 0.0, 1.0));
}

}  // namespace flowsculpt::input
