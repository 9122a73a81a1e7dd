#include "sketch3d/noise.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/simd.hpp"

namespace flowsculpt::sketch3d {
namespace {

namespace simd = core::simd;

using simd::f16;
using simd::f8;
using simd::floor_int;
using simd::to_float;

// Skew and unskew factors of the 4D simplex lattice: F = (√5 − 1)/4, G = (5 − √5)/20.
constexpr float kSkew = 0.309016994f;
constexpr float kUnskew = 0.138196601f;
// Squared kernel radius. 0.5 is the squared distance from any point to the nearest lattice
// point that is not a corner of its simplex, so every kernel has died out before its lattice
// point drops out of the sum: N is continuous with 3 continuous derivatives. (The often-quoted
// 0.6 leaves small jumps in N and large ones in ∇N.)
constexpr float kRadius2 = 0.5f;
// Σ_corners (0.5 − r²)⁴ · max over the 32 gradients of g·d peaks at 0.0159292 (found by
// sampling the simplex and refining the maximum), so with this factor |N| <= 0.988 for every
// point and every hash.
constexpr float kNormalize = 62.0f;

// Hash of a lattice point (i, j, k, l): mix(i·Px + j·Py + k·Pz + mix(l)). The spatial part is
// linear so that the three potential components, which sit at constant lattice offsets, add a
// constant before the final mix; mixing l first keeps the field from repeating along any
// space-time lattice vector. Only the top 6 bits of the result are used.
constexpr std::uint32_t kPrimeX = 0x8da6b343u, kPrimeY = 0xd8163841u, kPrimeZ = 0xcb1ab31fu;

template <class U>
FS_INLINE U mix(U h) {
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  return h;
}

/// The simplex that contains a point, with everything that does not depend on the gradients.
template <class F>
struct Simplex {
  using U = simd::uint_of<F>;
  F d[5][4];  ///< point minus corner c, in unskewed coordinates
  F t4[5];    ///< (0.5 − |d|²)⁴, zero outside the kernel
  F t3x8[5];  ///< 8 (0.5 − |d|²)³, zero outside the kernel
  U hash[5];  ///< corner hash before the final mix (add a component offset, then mix)
};

template <class F>
FS_INLINE void locate(F x, F y, F z, F w, Simplex<F>& s) {
  using I = simd::int_of<F>;
  using U = simd::uint_of<F>;
  // Skew to the lattice of hypercubes, whose cells split into 24 simplices.
  const F skew = (((x + y) + z) + w) * kSkew;
  const I i = floor_int(x + skew), j = floor_int(y + skew), k = floor_int(z + skew),
          l = floor_int(w + skew);
  const F unskew = to_float<F>(((i + j) + k) + l) * kUnskew;
  const F x0[4] = {(x - to_float<F>(i)) + unskew, (y - to_float<F>(j)) + unskew,
                   (z - to_float<F>(k)) + unskew, (w - to_float<F>(l)) + unskew};
  // Rank the offset coordinates: the simplex walks from corner 0 along the largest first.
  I rank[4] = {I{}, I{}, I{}, I{}};
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      const auto greater = x0[a] > x0[b];
      rank[a] = greater ? rank[a] + 1 : rank[a];
      rank[b] = greater ? rank[b] : rank[b] + 1;
    }
  const U linear = (std::bit_cast<U>(i) * kPrimeX + std::bit_cast<U>(j) * kPrimeY) +
                   std::bit_cast<U>(k) * kPrimeZ;
  const U time0 = mix(std::bit_cast<U>(l)), time1 = mix(std::bit_cast<U>(l + 1));
  const std::uint32_t prime[3] = {kPrimeX, kPrimeY, kPrimeZ};
  for (int c = 0; c < 5; ++c) {
    // Corner c = c steps along the ranked axes; its unskewed offset adds c·G per coordinate.
    U h = linear;
    F r2{};
    for (int a = 0; a < 4; ++a) {
      const auto step = rank[a] >= 4 - c;  // all false for c = 0, all true for c = 4
      const F da = (step ? x0[a] - 1.0f : x0[a]) + float(c) * kUnskew;
      s.d[c][a] = da;
      r2 = a == 0 ? da * da : r2 + da * da;
      if (a < 3) h = step ? h + prime[a] : h;
    }
    s.hash[c] = h + (rank[3] >= 4 - c ? time1 : time0);
    F t = kRadius2 - r2;
    t = t > 0.0f ? t : F{};
    const F t2 = t * t;
    s.t4[c] = t2 * t2;
    s.t3x8[c] = (t2 * t) * 8.0f;
  }
}

/// One of the 32 gradients (permutations of (±1, ±1, ±1, 0)), picked by the top 6 bits of a
/// mixed hash: bits 31..28 give the signs, bits 27..26 the zero coordinate. Held as bit masks
/// so that g·v is a sign flip and a mask per coordinate.
template <class F>
struct Gradient {
  using U = simd::uint_of<F>;
  U sign[4];
  U keep[4];
  FS_INLINE explicit Gradient(U h) {
    const U zero_axis = (h << 4) >> 30;
    for (int a = 0; a < 4; ++a) {
      sign[a] = (h << a) & 0x80000000u;
      keep[a] = zero_axis != std::uint32_t(a) ? ~U{} : U{};
    }
  }
  /// g_a · v
  FS_INLINE F times(int a, F v) const {
    return std::bit_cast<F>((std::bit_cast<U>(v) ^ sign[a]) & keep[a]);
  }
  FS_INLINE F dot(const F (&v)[4]) const {
    return ((times(0, v[0]) + times(1, v[1])) + times(2, v[2])) + times(3, v[3]);
  }
};

/// N and ∇N (before normalization) at the located point.
template <class F>
FS_INLINE F simplex_value(const Simplex<F>& s, F (&grad)[4]) {
  F n{};
  for (int a = 0; a < 4; ++a) grad[a] = F{};
  for (int c = 0; c < 5; ++c) {
    const Gradient<F> g(mix(s.hash[c]));
    const F gd = g.dot(s.d[c]);
    n += s.t4[c] * gd;
    // ∂/∂d of t⁴ (g·d) with t = 0.5 − |d|²: t⁴ g − 8 t³ (g·d) d.
    const F q = s.t3x8[c] * gd;
    for (int a = 0; a < 4; ++a) grad[a] += g.times(a, s.t4[c]) - q * s.d[c][a];
  }
  return n;
}

template <class F>
FS_INLINE F simplex4_impl(F x, F y, F z, F w, F (&grad)[4]) {
  Simplex<F> s;
  locate(x, y, z, w, s);
  const F n = simplex_value(s, grad);
  for (int a = 0; a < 4; ++a) grad[a] *= kNormalize;
  return n * kNormalize;
}

// ---------------------------------------------------------------------------------------------
// Curl noise ([seed001 eq.1]).

// Lattice offsets (a, b, c, 0) of the three potential components. Moving the point by the
// constant Δ_c = (a, b, c, 0) − (a + b + c)·G·(1, 1, 1, 1) moves its skewed coordinates by
// exactly (a, b, c, 0): same simplex shape and corner distances, corner hashes shifted by the
// constant a·Px + b·Py + c·Pz. So N_c(x) = N(x + Δ_c) shares all the lattice work of N.
constexpr int kComponentLattice[3][3] = {{0, 0, 0}, {311, 167, 97}, {-233, 389, -151}};
constexpr std::uint32_t component_hash(int c) {
  return std::uint32_t(kComponentLattice[c][0]) * kPrimeX +
         std::uint32_t(kComponentLattice[c][1]) * kPrimeY +
         std::uint32_t(kComponentLattice[c][2]) * kPrimeZ;
}
constexpr std::uint32_t kComponentHash[3] = {component_hash(0), component_hash(1),
                                             component_hash(2)};
// Per-octave offsets of space (lattice units) and time, so that the octaves' lattice points
// (where every octave's N vanishes) do not line up at the origin.
constexpr float kOctaveShift[3] = {0.371f, 0.619f, 0.173f};
constexpr float kOctaveTimeShift = 0.437f;
// RMS of |∇×ψ| for one octave of the normalized noise, measured over 2²⁰ points of space and
// time; dividing by it and by √(Σ p^2i) (octaves are independent) makes the RMS speed `speed`.
constexpr float kCurlRms = 2.666f;
constexpr int kMaxOctaves = 8;

/// Octave frequencies l^i/L, weights p^i and the output factor, computed once per call in a
/// fixed order so that the scalar and batch paths see the same floats.
struct CurlSetup {
  int octaves;
  float frequency[kMaxOctaves];
  float weight[kMaxOctaves];
  float gain;
  float time[kMaxOctaves];
};

CurlSetup make_setup(const CurlParams& p, float t) {
  CurlSetup s{};
  s.octaves = p.octaves;
  float f = 1.0f / p.scale, wgt = 1.0f, power = 0.0f;
  for (int i = 0; i < p.octaves; ++i) {
    s.frequency[i] = f;
    s.weight[i] = wgt;
    s.time[i] = t + float(i) * kOctaveTimeShift;
    power += wgt * wgt;
    f *= p.lacunarity;
    wgt *= p.persistence;
  }
  s.gain = p.speed * kNormalize / (kCurlRms * std::sqrt(power));
  return s;
}

/// v = gain · ∇×ψ at (x, y, z), [seed001 eq.1]. Only the six partials the curl needs are
/// summed: ∂y,∂z of ψ₀; ∂x,∂z of ψ₁; ∂x,∂y of ψ₂.
template <class F>
FS_INLINE void curl_impl(const CurlSetup& cs, F x, F y, F z, F& vx, F& vy, F& vz) {
  // The axis pair whose partials each component contributes.
  constexpr int kAxes[3][2] = {{1, 2}, {0, 2}, {0, 1}};
  F total[3][2] = {};
  for (int o = 0; o < cs.octaves; ++o) {
    const float f = cs.frequency[o];
    Simplex<F> s;
    locate(x * f + kOctaveShift[0] * float(o), y * f + kOctaveShift[1] * float(o),
           z * f + kOctaveShift[2] * float(o), F{} + cs.time[o], s);
    F part[3][2] = {};
    for (int c = 0; c < 5; ++c) {
      for (int comp = 0; comp < 3; ++comp) {
        const Gradient<F> g(mix(s.hash[c] + kComponentHash[comp]));
        const F q = s.t3x8[c] * g.dot(s.d[c]);
        for (int k = 0; k < 2; ++k) {
          const int a = kAxes[comp][k];
          part[comp][k] += g.times(a, s.t4[c]) - q * s.d[c][a];
        }
      }
    }
    for (int comp = 0; comp < 3; ++comp)
      for (int k = 0; k < 2; ++k) total[comp][k] += cs.weight[o] * part[comp][k];
  }
  // ∇×ψ = (∂yψ₂ − ∂zψ₁, ∂zψ₀ − ∂xψ₂, ∂xψ₁ − ∂yψ₀)
  vx = (total[2][1] - total[1][1]) * cs.gain;
  vy = (total[0][1] - total[2][0]) * cs.gain;
  vz = (total[1][0] - total[0][0]) * cs.gain;
}

template <class F>
FS_INLINE void simplex4_blocks(const float* x, const float* y, const float* z, const float* w,
                               std::size_t n, float* value, float* const (&grad)[4]) {
  constexpr std::size_t kWidth = std::size_t(simd::kWidth<F>);
  for (std::size_t i = 0; i < n; i += kWidth) {
    const std::size_t count = n - i < kWidth ? n - i : kWidth;  // the last block may be partial
    F g[4];
    const F v = simplex4_impl(simd::load_first<F>(x + i, count), simd::load_first<F>(y + i, count),
                              simd::load_first<F>(z + i, count), simd::load_first<F>(w + i, count), g);
    simd::store_first(value + i, v, count);
    for (int a = 0; a < 4; ++a)
      if (grad[a]) simd::store_first(grad[a] + i, g[a], count);
  }
}

template <class F>
FS_INLINE void curl_blocks(const CurlSetup& cs, const float* x, const float* y, const float* z,
                           std::size_t n, float* vx, float* vy, float* vz) {
  constexpr std::size_t kWidth = std::size_t(simd::kWidth<F>);
  for (std::size_t i = 0; i < n; i += kWidth) {
    const std::size_t count = n - i < kWidth ? n - i : kWidth;  // the last block may be partial
    F u, v, w;
    curl_impl(cs, simd::load_first<F>(x + i, count), simd::load_first<F>(y + i, count),
              simd::load_first<F>(z + i, count), u, v, w);
    simd::store_first(vx + i, u, count);
    simd::store_first(vy + i, v, count);
    simd::store_first(vz + i, w, count);
  }
}

// One entry point per lane width: 16 lanes need AVX-512 (x86-64-v4); 8 lanes run as AVX2 or
// as pairs of SSE registers on baseline x86-64.
__attribute__((target("arch=x86-64-v4"))) void simplex4_x16(const float* x, const float* y,
                                                            const float* z, const float* w,
                                                            std::size_t n, float* value,
                                                            float* const (&grad)[4]) {
  simplex4_blocks<f16>(x, y, z, w, n, value, grad);
}
__attribute__((target_clones("avx2", "default"))) void simplex4_x8(const float* x, const float* y,
                                                                   const float* z, const float* w,
                                                                   std::size_t n, float* value,
                                                                   float* const (&grad)[4]) {
  simplex4_blocks<f8>(x, y, z, w, n, value, grad);
}
__attribute__((target("arch=x86-64-v4"))) void curl_x16(const CurlSetup& cs, const float* x,
                                                        const float* y, const float* z,
                                                        std::size_t n, float* vx, float* vy,
                                                        float* vz) {
  curl_blocks<f16>(cs, x, y, z, n, vx, vy, vz);
}
__attribute__((target_clones("avx2", "default"))) void curl_x8(const CurlSetup& cs, const float* x,
                                                               const float* y, const float* z,
                                                               std::size_t n, float* vx, float* vy,
                                                               float* vz) {
  curl_blocks<f8>(cs, x, y, z, n, vx, vy, vz);
}

/// x86-64-v4: AVX-512 F, BW, CD, DQ and VL (spelled out: clang knows no "x86-64-v4" here).
bool has_x86_64_v4() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
}

bool use_16_lanes(SimdWidth width) {
  static const bool kAvx512 = has_x86_64_v4();
  FS_ASSERT(width != SimdWidth::x16 || kAvx512, "16 lanes need an AVX-512 (x86-64-v4) CPU");
  return width == SimdWidth::x16 || (width == SimdWidth::best && kAvx512);
}

}  // namespace

bool simd_width_available(SimdWidth width) {
  return width != SimdWidth::x16 || has_x86_64_v4();
}

float simplex4(float x, float y, float z, float w, float grad[4]) {
  float g[4];
  const float n = simplex4_impl(x, y, z, w, g);
  for (int a = 0; a < 4; ++a) grad[a] = g[a];
  return n;
}

void simplex4_batch(const float* x, const float* y, const float* z, const float* w, std::size_t n,
                    float* value, float* grad_x, float* grad_y, float* grad_z, float* grad_w,
                    SimdWidth width) {
  float* const grad[4] = {grad_x, grad_y, grad_z, grad_w};
  if (use_16_lanes(width))
    simplex4_x16(x, y, z, w, n, value, grad);
  else
    simplex4_x8(x, y, z, w, n, value, grad);
}

core::Status validate(const CurlParams& p) {
  const auto bad = [](const char* field, const char* range) {
    return core::Error{std::string("curl noise: ") + field + " must be " + range};
  };
  if (!(p.octaves >= 1 && p.octaves <= kMaxOctaves)) return bad("octaves", "in [1, 8]");
  if (!(p.lacunarity >= 1.0f && p.lacunarity <= 8.0f)) return bad("lacunarity", "in [1, 8]");
  if (!(p.persistence >= 0.0f && p.persistence <= 1.0f)) return bad("persistence", "in [0, 1]");
  if (!(p.scale > 0.0f && std::isfinite(p.scale))) return bad("scale", "a positive length [m]");
  if (!(p.speed >= 0.0f && std::isfinite(p.speed))) return bad("speed", ">= 0 [m/s]");
  return {};
}

core::Vec3 curl(const CurlParams& params, core::Vec3 p, float t) {
  const CurlSetup cs = make_setup(params, t);
  core::Vec3 v;
  curl_impl(cs, p.x, p.y, p.z, v.x, v.y, v.z);
  return v;
}

void curl_batch(const CurlParams& params, float t, const float* x, const float* y, const float* z,
                std::size_t n, float* vx, float* vy, float* vz, SimdWidth width) {
  const CurlSetup cs = make_setup(params, t);
  if (use_16_lanes(width))
    curl_x16(cs, x, y, z, n, vx, vy, vz);
  else
    curl_x8(cs, x, y, z, n, vx, vy, vz);
}

}  // namespace flowsculpt::sketch3d
