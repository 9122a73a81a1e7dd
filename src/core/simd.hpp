#pragma once
/// Fixed-width float vectors (GCC/Clang vector extensions): the one SIMD vocabulary of the
/// engines. Kernels are written once as templates over the lane count W (sph2d) or the vector
/// type V = float, f8, f16 (sketch3d): W = 8 is the vectorized path (two SSE registers on
/// baseline x86-64, one AVX register in AVX2 clones), W = 16 one AVX-512 register, W = 1 the
/// scalar reference path. Every operation is lane-wise and the width never depends on the
/// ISA, so sums run in the same order everywhere and results are bit-identical across ISAs,
/// lane counts and thread counts (no contraction: see the top CMakeLists).
/// Comparisons give bool for float and a lane mask for vectors; `m ? a : b` selects in both.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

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
using f16 = fv<16>;  ///< 16 float lanes (not half precision)
using i16 = iv<16>;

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

// --- Helpers keyed by the vector type V (float, f8, f16) ---------------------------------

/// The int32 lanes, unsigned lanes and byte lanes that go with V.
template <class V>
using int_of = iv<kWidth<V>>;
template <class V>
struct UnsignedLanes {
  typedef std::uint32_t u __attribute__((vector_size(kWidth<V> * sizeof(std::uint32_t))));
  typedef std::uint8_t bytes __attribute__((vector_size(kWidth<V>)));
};
template <>
struct UnsignedLanes<float> {
  using u = std::uint32_t;
};
template <class V>
using uint_of = typename UnsignedLanes<V>::u;

template <class V>
FS_INLINE V to_float(int_of<V> v) {
  if constexpr (kScalar<V>)
    return float(v);
  else
    return __builtin_convertvector(v, V);
}
/// Truncation toward zero, for |v| < 2³¹.
template <class V>
FS_INLINE int_of<V> trunc_int(V v) {
  if constexpr (kScalar<V>)
    return int_of<V>(v);
  else
    return __builtin_convertvector(v, int_of<V>);
}
/// Largest integer <= v, for |v| < 2³¹ (truncate, then step down below negative non-integers).
template <class V>
FS_INLINE int_of<V> floor_int(V v) {
  const auto t = trunc_int(v);
  return to_float<V>(t) > v ? t - 1 : t;
}

/// Whether any lane of a comparison mask (or any bit of an int vector) is set.
FS_INLINE bool any(i8 mask) {
  using Q = std::uint64_t __attribute__((vector_size(32)));
  const Q w = (Q)mask;
  return ((w[0] | w[1]) | (w[2] | w[3])) != 0;
}
FS_INLINE bool any(i16 mask) {
  using Q = std::uint64_t __attribute__((vector_size(64)));
  const Q w = (Q)mask;
  return (((w[0] | w[1]) | (w[2] | w[3])) | ((w[4] | w[5]) | (w[6] | w[7]))) != 0;
}

/// The first `count` floats at p as a V, zero-padded (count <= lanes), and back: the tail of
/// an array that does not fill a vector.
/// (The full-width branch is a separate memcpy of constant size: that one compiles to a vector
/// load or store; one memcpy of a computed size would be a library call.)
template <class V>
FS_INLINE V load_first(const float* p, std::size_t count = kWidth<V>) {
  V v{};
  if (count == std::size_t(kWidth<V>))
    std::memcpy(&v, p, sizeof v);
  else
    std::memcpy(&v, p, count * sizeof(float));
  return v;
}
template <class V>
FS_INLINE void store_first(float* p, V v, std::size_t count = kWidth<V>) {
  if (count == std::size_t(kWidth<V>))
    std::memcpy(p, &v, sizeof v);
  else
    std::memcpy(p, &v, count * sizeof(float));
}
/// The first `count` bytes at p widened to int lanes (zero-padded), and narrowed back.
template <class V>
FS_INLINE int_of<V> load_bytes(const std::uint8_t* p, std::size_t count) {
  typename UnsignedLanes<V>::bytes b{};
  if (count == std::size_t(kWidth<V>))
    std::memcpy(&b, p, sizeof b);
  else
    std::memcpy(&b, p, count);
  return __builtin_convertvector(b, int_of<V>);
}
template <class V>
FS_INLINE void store_bytes(std::uint8_t* p, int_of<V> v, std::size_t count) {
  const auto b = __builtin_convertvector(v, typename UnsignedLanes<V>::bytes);
  if (count == std::size_t(kWidth<V>))
    std::memcpy(p, &b, sizeof b);
  else
    std::memcpy(p, &b, count);
}

}  // namespace flowsculpt::core::simd
