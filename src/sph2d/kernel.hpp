#pragma once
/// SPH smoothing kernel: the cubic B-spline of Monaghan (1992) in 2D, support radius 2h.
/// W(r,h) of seed 000 eq. 2 and eq. 3 is this kernel; ∫W dA = 1 (tested).
#include <numbers>

namespace flowsculpt::sph2d {

struct CubicSpline2D {
  float h = 1.0f;      ///< smoothing length [m]; support radius is 2h
  float sigma = 0.0f;  ///< 10 / (7 π h²), the 2D normalization

  explicit CubicSpline2D(float smoothing_length)
      : h(smoothing_length), sigma(10.0f / (7.0f * std::numbers::pi_v<float> * h * h)) {}

  float support() const { return 2.0f * h; }

  /// W(r) [1/m²].
  float W(float r) const {
    const float q = r / h;
    if (q < 1.0f) return sigma * (1.0f - 1.5f * q * q + 0.75f * q * q * q);
    if (q < 2.0f) {
      const float t = 2.0f - q;
      return sigma * 0.25f * t * t * t;
    }
    return 0.0f;
  }
  /// dW/dr [1/m³] (≤ 0). ∇W(r⃗) = dW/dr · r⃗/|r⃗|.
  float dWdr(float r) const {
    const float q = r / h;
    if (q < 1.0f) return sigma / h * (-3.0f * q + 2.25f * q * q);
    if (q < 2.0f) {
      const float t = 2.0f - q;
      return -0.75f * sigma / h * t * t;
    }
    return 0.0f;
  }
};

}  // namespace flowsculpt::sph2d
