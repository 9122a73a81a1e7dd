#pragma once
/// Fixed-width float vectors (GCC/Clang vector extensions), templated over the lane count W.
/// Kernels are written once as templates over W: W = 8 is the vectorized path (two SSE registers
/// on baseline x86-64, one AVX register in AVX2 clones), W = 1 the scalar reference path. The
/// width never depends on the ISA, so sums run in the same order everywhere and results are
/// bit-identical across ISAs and thread counts.
#include <cstdint>
#include <cstring>

namespace flowsculpt::core::simd {

/// W = 1 is plain float and int32 (a one-lane vector type is the scalar type itself): the
/// helpers below take both, and a mask is 0 / all-ones in vectors, 0 / 1 in scalars.
template <int W>
struct Lanes {
  static_assert(W == 4 || W == 8 || W == 16, "lane counts are powers of two");
  // typedef, not using: GCC drops a vector_size attribute on a dependent alias declaration.
  typedef float f __attribute__((vector_size(W * sizeof(float))));
  typedef std::int32_t i __attribute__((vector_size(W * sizeof(std::int32_t))));
};
template <>
struct Lanes<1> {
  using f = float;
  using i = std::int32_t;
};
template <int W>
using fv = typename Lanes<W>::f;
template <int W>
using iv = typename Lanes<W>::i;

using f8 = fv<8>;
using i8 = iv<8>;

#define FS_INLINE inline __attribute__((always_inline))

/// Number of lanes of a vector type (1 for float and int32).
template <class V>
inline constexpr int kWidth = int(sizeof(V) / sizeof(float));
template <class V>
inline constexpr bool kScalar = kWidth<V> == 1;

template <int W = 8>
FS_INLINE fv<W> load(const float* p) {
  fv<W> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <int W = 8>
FS_INLINE void store(float* p, fv<W> v) {
  std::memcpy(p, &v, sizeof v);
}
/// Lane l of the result is a[j[l]].
template <int W = 8>
FS_INLINE fv<W> gather(const float* a, iv<W> j) {
  if constexpr (W == 1) {
    return a[j];
  } else {
    fv<W> v;
    for (int l = 0; l < W; ++l) v[l] = a[j[l]];
    return v;
  }
}
template <int W = 8>
FS_INLINE fv<W> splat(float s) {
  return fv<W>{} + s;
}
template <int W = 8>
FS_INLINE iv<W> lane_index() {
  if constexpr (W == 1) {
    return 0;
  } else {
    iv<W> v;
    for (int k = 0; k < W; ++k) v[k] = k;
    return v;
  }
}
/// Lane-wise sqrt (compiles to sqrtps with -fno-math-errno).
template <class V>
FS_INLINE V sqrt(V v) {
  if constexpr (kScalar<V>) {
    return __builtin_sqrtf(v);
  } else {
    V r;
    for (int k = 0; k < kWidth<V>; ++k) r[k] = __builtin_sqrtf(v[k]);
    return r;
  }
}
/// Keeps lanes where mask is set, zeroes the rest.
template <class V, class M>
FS_INLINE V keep(M mask, V v) {
  if constexpr (kScalar<V>) {
    return mask ? v : 0.0f;
  } else {
    return (V)(mask & (M)v);
  }
}
template <class V>
FS_INLINE V max(V a, V b) {
  return a > b ? a : b;
}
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
/// Bit l set where lane l of mask is set.
template <class M>
FS_INLINE unsigned bits(M mask) {
  if constexpr (kScalar<M>) {
    return mask ? 1u : 0u;
  } else {
    unsigned m = 0;
    for (int l = 0; l < kWidth<M>; ++l) m |= unsigned(mask[l] & 1) << l;
    return m;
  }
}
/// Horizontal sum in a fixed order (lane 0 first).
template <class V>
FS_INLINE float sum(V v) {
  if constexpr (kScalar<V>) {
    return v;
  } else {
    float s = v[0];
    for (int k = 1; k < kWidth<V>; ++k) s += v[k];
    return s;
  }
}

}  // namespace flowsculpt::core::simd
