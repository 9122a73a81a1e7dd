#pragma once
/// SPH smoothing kernel: the cubic B-spline of Monaghan (1992) in 2D, support radius 2h.
/// W(r,h) of [seed000 eq.2] and [seed000 eq.3] is this kernel; ∫W dA = 1 (tested).
///
/// The spline is written once, here, as templates over the value type (float or a lane vector
/// of core/simd.hpp): every solver pass, the control field and CubicSpline2D's scalar W and
/// dW/dr evaluate these same expressions, so the kernel tests check what the solvers run.
#include <numbers>

namespace flowsculpt::sph2d {

/// W / σ at q = r/h for 0 ≤ q < 2 (the caller masks q ≥ 2).
template <class V>
inline V spline_shape(V q) {
  const V t = 2.0f - q;
  return q < 1.0f ? 1.0f - 1.5f * q * q + 0.75f * q * q * q : 0.25f * t * t * t;
}

/// Constants of the spline's gradient for one smoothing length: (dW/dr)/r =
/// g1 (−3 + 2.25 q) for q < 1 and g2 (2 − q)²/r for 1 ≤ q < 2.
struct SplineGrad {
  float inv_h, g1, g2;
  SplineGrad(float h, float sigma)
      : inv_h(1.0f / h), g1(sigma / (h * h)), g2(-0.75f * sigma / h) {}
  /// (dW/dr)/r at r = √r2, for 0 < r < 2h (the caller masks the rest): ∇W(r⃗) = that · r⃗.
  template <class V>
  inline V over_r(V r2) const;
};

struct CubicSpline2D {
  float h = 1.0f;      ///< smoothing length [m]; support radius is 2h
  float sigma = 0.0f;  ///< 10 / (7 π h²), the 2D normalization

  explicit CubicSpline2D(float smoothing_length)
      : h(smoothing_length), sigma(10.0f / (7.0f * std::numbers::pi_v<float> * h * h)) {}

  float support() const { return 2.0f * h; }
  SplineGrad grad() const { return {h, sigma}; }

  /// W(r) [1/m²].
  float W(float r) const {
    const float q = r / h;
    return q < 2.0f ? sigma * spline_shape(q) : 0.0f;
  }
  /// dW/dr [1/m³] (≤ 0). ∇W(r⃗) = dW/dr · r⃗/|r⃗|.
  float dWdr(float r) const { return r > 0.0f && r < 2.0f * h ? grad().over_r(r * r) * r : 0.0f; }
};

}  // namespace flowsculpt::sph2d

// SplineGrad::over_r needs a lane-wise sqrt for vectors and std::sqrt for float.
#include "core/simd.hpp"

namespace flowsculpt::sph2d {

template <class V>
inline V SplineGrad::over_r(V r2) const {
  const V r = core::simd::sqrt(r2);
  const V q = r * inv_h, t = 2.0f - q;
  return q < 1.0f ? g1 * (-3.0f + 2.25f * q) : g2 * t * t / r;
}

}  // namespace flowsculpt::sph2d
