#pragma once
/// Lane types for the sketch3d kernels, which are written once as templates over F = float (one
/// point), core::simd::f8 (8 lanes: AVX2 or two SSE registers) and f16 (16 lanes: one AVX-512
/// register). Every operation is lane-wise, so the lane count changes the speed and nothing
/// else: all instantiations give the same bits (no contraction, see the top CMakeLists).
/// Comparisons give bool for float and a lane mask for vectors; `m ? a : b` selects in both.
/// Internal to sketch3d (noise.cpp, engine.cpp).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "core/simd.hpp"

namespace flowsculpt::sketch3d::lanes {

using core::simd::f8;
using core::simd::i8;
using u8 = std::uint32_t __attribute__((vector_size(32)));
using f16 = float __attribute__((vector_size(64)));  ///< 16 float lanes (not half precision)
using i16 = std::int32_t __attribute__((vector_size(64)));
using u16 = std::uint32_t __attribute__((vector_size(64)));

template <class F>
struct Lanes;
template <>
struct Lanes<float> {
  using I = std::int32_t;
  using U = std::uint32_t;
  static constexpr std::size_t kCount = 1;
};
template <>
struct Lanes<f8> {
  using I = i8;
  using U = u8;
  using Bytes = std::uint8_t __attribute__((vector_size(8)));
  static constexpr std::size_t kCount = 8;
};
template <>
struct Lanes<f16> {
  using I = i16;
  using U = u16;
  using Bytes = std::uint8_t __attribute__((vector_size(16)));
  static constexpr std::size_t kCount = 16;
};
template <class F>
inline constexpr std::size_t kLanes = Lanes<F>::kCount;

template <class F>
FS_INLINE F to_float(typename Lanes<F>::I v) {
  if constexpr (std::is_same_v<F, float>)
    return float(v);
  else
    return __builtin_convertvector(v, F);
}
/// Truncation toward zero, for |v| < 2³¹.
template <class F>
FS_INLINE typename Lanes<F>::I trunc_int(F v) {
  using I = typename Lanes<F>::I;
  if constexpr (std::is_same_v<F, float>)
    return I(v);
  else
    return __builtin_convertvector(v, I);
}
/// Largest integer <= v, for |v| < 2³¹ (truncate, then step down below negative non-integers).
template <class F>
FS_INLINE typename Lanes<F>::I floor_int(F v) {
  const auto t = trunc_int(v);
  return to_float<F>(t) > v ? t - 1 : t;
}

/// Lane-wise square root (sqrtps with -fno-math-errno).
template <class F>
FS_INLINE F sqrt(F v) {
  if constexpr (std::is_same_v<F, float>) {
    return std::sqrt(v);
  } else {
    F r;
    for (std::size_t k = 0; k < kLanes<F>; ++k) r[k] = __builtin_sqrtf(v[k]);
    return r;
  }
}

/// Whether any lane of a comparison mask (or any bit of an int vector) is set.
FS_INLINE bool any(i8 mask) {
  using W = std::uint64_t __attribute__((vector_size(32)));
  const W w = (W)mask;
  return ((w[0] | w[1]) | (w[2] | w[3])) != 0;
}
FS_INLINE bool any(i16 mask) {
  using W = std::uint64_t __attribute__((vector_size(64)));
  const W w = (W)mask;
  return (((w[0] | w[1]) | (w[2] | w[3])) | ((w[4] | w[5]) | (w[6] | w[7]))) != 0;
}

/// `count` floats from p as a vector, zero-padded, and back (count <= lanes).
template <class F>
FS_INLINE F load(const float* p, std::size_t count = kLanes<F>) {
  F v{};
  if (count == kLanes<F>)
    std::memcpy(&v, p, sizeof v);
  else
    std::memcpy(&v, p, count * sizeof(float));
  return v;
}
template <class F>
FS_INLINE void store(float* p, F v, std::size_t count = kLanes<F>) {
  if (count == kLanes<F>)
    std::memcpy(p, &v, sizeof v);
  else
    std::memcpy(p, &v, count * sizeof(float));
}
/// `count` bytes widened to int lanes (zero-padded), and narrowed back.
template <class F>
FS_INLINE typename Lanes<F>::I load_bytes(const std::uint8_t* p, std::size_t count) {
  typename Lanes<F>::Bytes b{};
  if (count == kLanes<F>)
    std::memcpy(&b, p, sizeof b);
  else
    std::memcpy(&b, p, count);
  return __builtin_convertvector(b, typename Lanes<F>::I);
}
template <class F>
FS_INLINE void store_bytes(std::uint8_t* p, typename Lanes<F>::I v, std::size_t count) {
  const auto b = __builtin_convertvector(v, typename Lanes<F>::Bytes);
  if (count == kLanes<F>)
    std::memcpy(p, &b, sizeof b);
  else
    std::memcpy(p, &b, count);
}

}  // namespace flowsculpt::sketch3d::lanes
