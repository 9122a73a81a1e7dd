#pragma once
/// Curl noise of [seed001 §3]: a time-varying, divergence-free velocity field built from the
/// curl of a vector potential whose three components are fBm sums of 4D simplex noise ([seed001 eq.1]).
///
/// Everything here is deterministic and has no state: the same inputs give the same bits on
/// every ISA clone and thread count. The batch functions run 8 points at a time
/// (core::simd::f8) and give, lane by lane, exactly the bits of the one-point functions.
#include <cstddef>

#include "core/error.hpp"
#include "core/math.hpp"

namespace flowsculpt::sketch3d {

/// Lane width of the batch functions. All widths give the same bits; `best` picks 16 lanes
/// (one AVX-512 register) where the CPU has x86-64-v4, else 8 (AVX2 or baseline SSE).
enum class SimdWidth { best, x8, x16 };

/// Whether the CPU can run the batch functions at `width`.
bool simd_width_available(SimdWidth width);

/// 4D simplex noise N(x, y, z, w) (Perlin's simplex lattice, 5 corners, radial falloff
/// (0.5 − r²)⁴, one of 32 gradients per lattice point picked by an integer hash). The value
/// lies in [−1, 1] for every point; its mean is 0. `grad` receives the analytic partial
/// derivatives ∂N/∂x, ∂N/∂y, ∂N/∂z, ∂N/∂w (exact up to float rounding: N is C³ in every
/// coordinate). Coordinates are in lattice units. Floats resolve a coordinate x to about
/// |x|·6e-8, so derivatives stay smooth for |x| up to ~10⁴.
float simplex4(float x, float y, float z, float w, float grad[4]);

/// simplex4 for n points (structure of arrays), 8 or 16 at a time: value[i] and grad_k[i] equal
/// the one-point results bit for bit. Any output pointer but `value` may be null.
void simplex4_batch(const float* x, const float* y, const float* z, const float* w, std::size_t n,
                    float* value, float* grad_x, float* grad_y, float* grad_z, float* grad_w,
                    SimdWidth width = SimdWidth::best);

/// Parameters of the curl-noise field ([seed001 eq.1] and [seed001 §4.3]).
struct CurlParams {
  int octaves = 3;           ///< O, number of fBm octaves, [1, 8]; seed 001 uses 3
  float lacunarity = 2.0f;   ///< l, frequency factor between octaves, [1, 8]; seed 001 uses 2
  float persistence = 0.5f;  ///< p, amplitude factor between octaves, [0, 1] ("turbulence")
  float scale = 0.5f;        ///< L, length scale of the largest vortices [m], > 0 ("vorticity")
  float speed = 0.1f;        ///< amplitude of the velocity [m/s], >= 0 ("diffusion speed")
};

/// Checks the ranges documented on CurlParams; the error names the field.
core::Status validate(const CurlParams& params);

/// Velocity of the curl-noise field at position p [m] and noise time t (the fourth noise
/// coordinate, in lattice units: the field decorrelates over Δt ≈ 1):
///   v = speed · K · ∇×ψ,  ∇ψ_c = Σ_{i<O} p^i ∇N_c(x·l^i/L + o_i, t + τ_i)   ([seed001 eq.1])
/// where N_c = N(· + Δ_c) are three copies of simplex4 decorrelated by constant offsets Δ_c,
/// o_i, τ_i are constant per-octave offsets (so the octaves' lattices do not line up) and K
/// normalizes: the RMS speed over space and time is `speed` (octaves add in quadrature).
/// Divergence-free up to float rounding, because each ∇ψ_c is the exact gradient of a potential.
core::Vec3 curl(const CurlParams& params, core::Vec3 p, float t);

/// curl() for n positions (structure of arrays), 8 or 16 at a time, bit-identical to curl()
/// lane by lane: the particle engine's hot loop. Outputs may not alias inputs.
void curl_batch(const CurlParams& params, float t, const float* x, const float* y, const float* z,
                std::size_t n, float* vx, float* vy, float* vz, SimdWidth width = SimdWidth::best);

}  // namespace flowsculpt::sketch3d
