#pragma once
/// Fixed-width 8-lane float vectors (GCC/Clang vector extensions). The width is fixed at 8 on
/// every ISA — two SSE registers on baseline x86-64, one AVX register in AVX2 clones — so sums
/// run in the same order everywhere and results are bit-identical across ISAs and threads.
#include <cstdint>
#include <cstring>

namespace flowsculpt::core::simd {

using f8 = float __attribute__((vector_size(32)));
using i8 = std::int32_t __attribute__((vector_size(32)));

#define FS_INLINE inline __attribute__((always_inline))

FS_INLINE f8 load(const float* p) {
  f8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
FS_INLINE f8 splat(float s) { return f8{} + s; }
FS_INLINE i8 lane_index() { return i8{0, 1, 2, 3, 4, 5, 6, 7}; }
/// Lane-wise sqrt (compiles to sqrtps with -fno-math-errno).
FS_INLINE f8 sqrt(f8 v) {
  f8 r;
  for (int k = 0; k < 8; ++k) r[k] = __builtin_sqrtf(v[k]);
  return r;
}
/// Keeps lanes where mask is all-ones, zeroes the rest.
FS_INLINE f8 keep(i8 mask, f8 v) { return (f8)(mask & (i8)v); }
FS_INLINE f8 max(f8 a, f8 b) { return a > b ? a : b; }
/// Lane l of the result is lane idx[l] of v (idx in 0..7): vpermps in AVX2 code.
template <class V>
FS_INLINE V permute(V v, i8 idx) {
#if defined(__clang__)
  V r;
  for (int k = 0; k < 8; ++k) r[k] = v[idx[k] & 7];
  return r;
#else
  return __builtin_shuffle(v, idx);
#endif
}
/// Bit l set where lane l of mask is all-ones.
FS_INLINE unsigned bits(i8 mask) {
  unsigned m = 0;
  for (int l = 0; l < 8; ++l) m |= unsigned(mask[l] & 1) << l;
  return m;
}
/// Horizontal sum in a fixed order (lane 0 first).
FS_INLINE float sum(f8 v) {
  float s = v[0];
  for (int k = 1; k < 8; ++k) s += v[k];
  return s;
}

}  // namespace flowsculpt::core::simd
