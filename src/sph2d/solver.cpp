#include "sph2d/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include <omp.h>

#include "core/hash.hpp"
#include "core/polygon.hpp"
#include "core/simd.hpp"
#include "sph2d/blocks.hpp"
#include "sph2d/neighbours.hpp"

namespace flowsculpt::sph2d {

/// Everything the neighbour kernels read; plain pointers into the solver's arrays.
struct KernelCtx {
  const float *x, *y, *vx, *vy, *rho, *pr;
  const float *bx, *by;
  const core::UniformGrid *grid, *bgrid;
  float support2, sigma, mass;
  SplineGrad grad{1.0f, 1.0f};
  float rho0, tait_b;
  float visc_k;       // 2(d+2) ν m, d = 2
  float wall_visc_k;  // the same against boundary particles (wall friction)
  float eps2;    // 0.01 h², keeps the viscosity term finite at r → 0
  float gx, gy;
  float *out_rho, *out_pr, *ax, *ay;
  // DFSPH: β_i = 1/(|Σ m∇W_ij|² + Σ|m∇W_ij|²) (in pr), κ_i/ρ_i (k), the step's dt and the
  // weight of the density error (1: constant-density solve, 0: divergence solve).
  const float* k;
  float* out_k;
  float *vx_out, *vy_out;
  float* pressure_sum;  // accumulates p/ρ² over both solves of a step
  float dt, density_weight, den_min;
  // DFSPH neighbour lists (null: scan the grid): written by the density/factor pass, read by
  // the pressure solves.
  std::uint32_t* nb_j;
  float *nb_gx, *nb_gy;
  std::uint32_t* nb_count;
  float *gbx, *gby;
  std::uint32_t nb_cap;
};

namespace {

constexpr std::uint32_t kPad = 8;         // SIMD loads may read up to 7 entries past a range
constexpr int kBoundaryLayers = 3;        // covers the 2h = 2dx support with a layer to spare
constexpr float kWallGap = 0.01f;         // guard distance from a solid surface, in spacings

using Ctx = KernelCtx;
namespace simd = core::simd;

/// Pressure over density squared from the Tait equation, p = B((ρ/ρ0)^7 − 1), clamped at 0 so
/// that the free surface does not pull particles together (tensile instability).
FS_INLINE float tait_pr(float rho, float rho0, float b) {
  const float r = rho / rho0;
  const float r2 = r * r, r4 = r2 * r2;
  const float p = b * (r4 * r2 * r - 1.0f);
  return p > 0.0f ? p / (rho * rho) : 0.0f;
}

// ---------------------------------------------------------------------------------------------
// Neighbour passes, each written once as a template over the lane count W on the walker of
// neighbours.hpp and the spline of kernel.hpp: W = 8 is the vectorized path, W = 1 the scalar
// reference (KernelPath::kScalar). Partial sums per lane, combined in lane order, so the 8-lane
// result is identical on every ISA clone and thread count; the two paths differ by rounding.

/// Summation density ρ_i = Σ_j m W_ij over fluid and boundary particles and, for WCSPH, the
/// Tait p/ρ² into out_pr (step 2 of docs/ARCHITECTURE.md).
template <int W>
FS_INLINE void density(const Ctx& c, std::uint32_t begin, std::uint32_t end) {
  using V = simd::fv<W>;
  RowCache fluid_rows{c.grid}, wall_rows{c.bgrid};
  for (std::uint32_t i = begin; i < end; ++i) {
    const float xi = c.x[i], yi = c.y[i];
    V acc{};
    auto add = [&](const Candidates<W>& k) __attribute__((always_inline)) {
      acc += simd::keep(k.in, spline_shape(simd::sqrt(k.r2) * c.grad.inv_h));
    };
    for_each_candidate<W>(fluid_rows.get(xi, yi), c.x, c.y, xi, yi, c.support2, add);
    for_each_candidate<W>(wall_rows.get(xi, yi), c.bx, c.by, xi, yi, c.support2, add);
    const float rho = c.mass * c.sigma * simd::sum(acc);
    c.out_rho[i] = rho;
    c.out_pr[i] = tait_pr(rho, c.rho0, c.tait_b);
  }
}

/// Pressure (WCSPH only: −m (p_i/ρ_i² + p_j/ρ_j²) ∇W_ij, the boundary term −m p_i/ρ_i² ∇W_ib),
/// viscosity (Morris 1997 form, see compute_forces), wall friction against the resting
/// boundary (v_b = 0, ρ_b = ρ_i) and gravity for particles [begin, end).
template <int W, bool kPressure>
FS_INLINE void forces(const Ctx& c, std::uint32_t begin, std::uint32_t end) {
  using V = simd::fv<W>;
  RowCache fluid_rows{c.grid}, wall_rows{c.bgrid};
  for (std::uint32_t i = begin; i < end; ++i) {
    const float xi = c.x[i], yi = c.y[i], vxi = c.vx[i], vyi = c.vy[i];
    const float pri = kPressure ? c.pr[i] : 0.0f;
    V ax{}, ay{}, bax{}, bay{};
    for_each_candidate<W>(
        fluid_rows.get(xi, yi), c.x, c.y, xi, yi, c.support2,
        [&](const Candidates<W>& k) __attribute__((always_inline)) {
          const std::uint32_t j = k.j0;
          const V gw = simd::keep(k.in & (k.r2 > 0.0f), c.grad.over_r(k.r2));
          const V fp = kPressure ? -c.mass * (pri + simd::load<W>(c.pr + j)) * gw : V{};
          const V vdotr =
              (vxi - simd::load<W>(c.vx + j)) * k.dx + (vyi - simd::load<W>(c.vy + j)) * k.dy;
          const V fv = c.visc_k / simd::load<W>(c.rho + j) * vdotr / (k.r2 + c.eps2) * gw;
          ax += (fp + fv) * k.dx;
          ay += (fp + fv) * k.dy;
        });
    const float wall_k = c.wall_visc_k / c.rho[i];
    for_each_candidate<W>(
        wall_rows.get(xi, yi), c.bx, c.by, xi, yi, c.support2,
        [&](const Candidates<W>& k) __attribute__((always_inline)) {
          const V gw = simd::keep(k.in & (k.r2 > 0.0f), c.grad.over_r(k.r2));
          const V fp = kPressure ? -c.mass * pri * gw : V{};
          const V fv = wall_k * (vxi * k.dx + vyi * k.dy) / (k.r2 + c.eps2) * gw;
          bax += (fp + fv) * k.dx;
          bay += (fp + fv) * k.dy;
        });
    c.ax[i] = (simd::sum(ax) + simd::sum(bax)) + c.gx;
    c.ay[i] = (simd::sum(ay) + simd::sum(bay)) + c.gy;
  }
}

// ---------------------------------------------------------------------------------------------
// DFSPH passes (Bender & Koschier 2015, "Divergence-free smoothed particle hydrodynamics").
// Boundary particles are resting neighbours of fluid mass (v_b = 0), as in the WCSPH path.

/// Summation density ρ_i and the DFSPH factor, stored as β_i = α_i/ρ_i =
/// 1 / (|Σ_j m∇W_ij|² + Σ_j |m∇W_ij|²) (B&K eq. 7 with the boundary in the first sum). With
/// lists, also i's fluid neighbours with ∇W_ij and the boundary's Σ_b ∇W_ib.
template <int W>
FS_INLINE void density_factor(const Ctx& c, std::uint32_t begin, std::uint32_t end) {
  using V = simd::fv<W>;
  RowCache fluid_rows{c.grid}, wall_rows{c.bgrid};
  const bool list = c.nb_j != nullptr;
  for (std::uint32_t i = begin; i < end; ++i) {
    const float xi = c.x[i], yi = c.y[i];
    V w_sum{}, gx{}, gy{}, g2{}, wall_gx{}, wall_gy{};
    const std::size_t base = std::size_t(i) * (c.nb_cap + 8);
    std::uint32_t listed = 0;
    for_each_candidate<W>(
        fluid_rows.get(xi, yi), c.x, c.y, xi, yi, c.support2,
        [&](const Candidates<W>& k) __attribute__((always_inline)) {
          w_sum += simd::keep(k.in, spline_shape(simd::sqrt(k.r2) * c.grad.inv_h));
          const simd::iv<W> used = k.in & (k.r2 > 0.0f);
          const V gw = simd::keep(used, c.grad.over_r(k.r2));
          const V gwx = gw * k.dx, gwy = gw * k.dy;
          gx += gwx, gy += gwy, g2 += gw * gw * k.r2;
          if (!list) return;
          // Past cap the stores stay at cap and the count marks the overflow.
          const std::size_t at = base + std::min(listed, c.nb_cap);
          listed += append_lanes<W>(used, k.j0, gwx, gwy, c.nb_j + at, c.nb_gx + at,
                                    c.nb_gy + at);
        });
    for_each_candidate<W>(
        wall_rows.get(xi, yi), c.bx, c.by, xi, yi, c.support2,
        [&](const Candidates<W>& k) __attribute__((always_inline)) {
          w_sum += simd::keep(k.in, spline_shape(simd::sqrt(k.r2) * c.grad.inv_h));
          const V gw = simd::keep(k.in & (k.r2 > 0.0f), c.grad.over_r(k.r2));
          const V gwx = gw * k.dx, gwy = gw * k.dy;
          gx += gwx, gy += gwy, wall_gx += gwx, wall_gy += gwy;
        });
    const float rho = c.mass * c.sigma * simd::sum(w_sum);
    const float sx = simd::sum(gx), sy = simd::sum(gy);
    const float den = c.mass * c.mass * (sx * sx + sy * sy + simd::sum(g2));
    c.out_rho[i] = rho;
    c.out_pr[i] = 1.0f / std::max(den, c.den_min);
    if (list) {
      c.nb_count[i] = listed;
      c.gbx[i] = simd::sum(wall_gx);
      c.gby[i] = simd::sum(wall_gy);
    }
  }
}

/// Whether particle i's neighbour list holds all its neighbours (else its passes scan the grid).
FS_INLINE bool listed(const Ctx& c, std::uint32_t i) {
  return c.nb_j != nullptr && c.nb_count[i] <= c.nb_cap;
}

/// Σ_j (v_i − v_j)·∇W_ij + Σ_b v_i·∇W_ib (resting boundary) for particle i: from its list or
/// by scanning the grid.
template <int W>
FS_INLINE float velocity_flux(const Ctx& c, RowCache& fluid_rows, RowCache& wall_rows,
                              std::uint32_t i) {
  const float vxi = c.vx[i], vyi = c.vy[i];
  if (listed(c, i)) {
    const std::size_t base = std::size_t(i) * (c.nb_cap + 8);
    const std::uint32_t* nj = c.nb_j + base;
    const std::uint32_t n = c.nb_count[i];
    const float *ngx = c.nb_gx + base, *ngy = c.nb_gy + base;
    float acc = vxi * c.gbx[i] + vyi * c.gby[i];
    for (std::uint32_t q = 0; q < n; ++q)
      acc += ngx[q] * (vxi - c.vx[nj[q]]) + ngy[q] * (vyi - c.vy[nj[q]]);
    return acc;
  }
  using V = simd::fv<W>;
  const float xi = c.x[i], yi = c.y[i];
  V acc{};
  for_each_candidate<W>(
      fluid_rows.get(xi, yi), c.x, c.y, xi, yi, c.support2,
      [&](const Candidates<W>& k) __attribute__((always_inline)) {
        const V gw = simd::keep(k.in & (k.r2 > 0.0f), c.grad.over_r(k.r2));
        acc += gw * ((vxi - simd::load<W>(c.vx + k.j0)) * k.dx +
                     (vyi - simd::load<W>(c.vy + k.j0)) * k.dy);
      });
  for_each_candidate<W>(
      wall_rows.get(xi, yi), c.bx, c.by, xi, yi, c.support2,
      [&](const Candidates<W>& k) __attribute__((always_inline)) {
        const V gw = simd::keep(k.in & (k.r2 > 0.0f), c.grad.over_r(k.r2));
        acc += gw * (vxi * k.dx + vyi * k.dy);
      });
  return simd::sum(acc);
}

/// One Jacobi pass of either DFSPH solve. Predicted density change over dt,
/// e_i = w(ρ_i − ρ0) + dt Σ_j m (v_i − v_j)·∇W_ij (B&K eq. 9 for w = 1; eq. 11 for w = 0),
/// clamped at 0 (only compression is corrected: the free surface stays free), and the pressure
/// increment k_i = κ_i/ρ_i = e_i β_i / dt² into out_k. Returns Σ e_i over the range
/// (compression left) and the largest e_i in `peak`.
template <int W>
FS_INLINE float predict_density(const Ctx& c, std::uint32_t begin, std::uint32_t end,
                                float& peak) {
  const float inv_dt2 = 1.0f / (c.dt * c.dt);
  RowCache fluid_rows{c.grid}, wall_rows{c.bgrid};
  float total = 0.0f, largest = 0.0f;
  for (std::uint32_t i = begin; i < end; ++i) {
    const float flux = velocity_flux<W>(c, fluid_rows, wall_rows, i);
    const float err =
        std::max(0.0f, c.density_weight * (c.rho[i] - c.rho0) + c.dt * c.mass * flux);
    c.out_k[i] = err * c.pr[i] * inv_dt2;
    total += err;
    largest = std::max(largest, err);
  }
  peak = largest;
  return total;
}

/// Σ_j (k_i + k_j) ∇W_ij + Σ_b k_i ∇W_ib for particle i into (ax, ay): from its list or by
/// scanning the grid (fluid and boundary sums apart, then added).
template <int W>
FS_INLINE void pressure_sum(const Ctx& c, RowCache& fluid_rows, RowCache& wall_rows,
                            std::uint32_t i, float& ax, float& ay) {
  const float ki = c.k[i];
  if (listed(c, i)) {
    const std::size_t base = std::size_t(i) * (c.nb_cap + 8);
    const std::uint32_t* nj = c.nb_j + base;
    const std::uint32_t n = c.nb_count[i];
    const float *ngx = c.nb_gx + base, *ngy = c.nb_gy + base;
    ax = ki * c.gbx[i], ay = ki * c.gby[i];
    for (std::uint32_t q = 0; q < n; ++q) {
      const float kk = ki + c.k[nj[q]];
      ax += kk * ngx[q];
      ay += kk * ngy[q];
    }
    return;
  }
  using V = simd::fv<W>;
  const float xi = c.x[i], yi = c.y[i];
  V fx{}, fy{}, bx{}, by{};
  for_each_candidate<W>(
      fluid_rows.get(xi, yi), c.x, c.y, xi, yi, c.support2,
      [&](const Candidates<W>& k) __attribute__((always_inline)) {
        const V gw = simd::keep(k.in & (k.r2 > 0.0f), c.grad.over_r(k.r2));
        const V f = (ki + simd::load<W>(c.k + k.j0)) * gw;
        fx += f * k.dx, fy += f * k.dy;
      });
  for_each_candidate<W>(
      wall_rows.get(xi, yi), c.bx, c.by, xi, yi, c.support2,
      [&](const Candidates<W>& k) __attribute__((always_inline)) {
        const V f = ki * simd::keep(k.in & (k.r2 > 0.0f), c.grad.over_r(k.r2));
        bx += f * k.dx, by += f * k.dy;
      });
  ax = simd::sum(fx) + simd::sum(bx);
  ay = simd::sum(fy) + simd::sum(by);
}

/// The pressure velocity update of both solves: v_i −= dt Σ_j m (k_i + k_j) ∇W_ij, with the
/// boundary term −dt Σ_b m k_i ∇W_ib (B&K eq. 12 and Alg. 2/3).
template <int W>
FS_INLINE void pressure_update(const Ctx& c, std::uint32_t begin, std::uint32_t end) {
  RowCache fluid_rows{c.grid}, wall_rows{c.bgrid};
  const float s = c.dt * c.mass;
  for (std::uint32_t i = begin; i < end; ++i) {
    float ax, ay;
    pressure_sum<W>(c, fluid_rows, wall_rows, i, ax, ay);
    c.vx_out[i] -= s * ax;
    c.vy_out[i] -= s * ay;
    if (c.pressure_sum) c.pressure_sum[i] += c.k[i];  // p_i/ρ_i² = Σ k_i over both solves
  }
}

// ---------------------------------------------------------------------------------------------
// The passes on either path: one switch per block of particles. The passes are FS_INLINE so
// that they are compiled into each ISA clone of run_simd (a template left out of line would be
// built for the baseline ISA only).

/// density, forces<W, true>, forces<W, false>, density_factor, predict_density, pressure_update.
enum class Pass { kDensity, kForces, kNonpressureForces, kDensityFactor, kPredict, kUpdate };

template <int W>
FS_INLINE float run_pass(Pass pass, const Ctx& ctx, std::uint32_t lo, std::uint32_t hi,
                         float& peak) {
  // A copy on the stack: no store of a pass can change it, so its constants stay in registers
  // rather than being read again after every store through the arrays.
  const Ctx c = ctx;
  switch (pass) {
    case Pass::kDensity: density<W>(c, lo, hi); break;
    case Pass::kForces: forces<W, true>(c, lo, hi); break;
    case Pass::kNonpressureForces: forces<W, false>(c, lo, hi); break;
    case Pass::kDensityFactor: density_factor<W>(c, lo, hi); break;
    case Pass::kPredict: return predict_density<W>(c, lo, hi, peak);
    case Pass::kUpdate: pressure_update<W>(c, lo, hi); break;
  }
  return 0.0f;
}

__attribute__((target_clones("avx2", "default")))
float run_simd(Pass pass, const Ctx& c, std::uint32_t lo, std::uint32_t hi, float& peak) {
  return run_pass<8>(pass, c, lo, hi, peak);
}
float run_scalar(Pass pass, const Ctx& c, std::uint32_t lo, std::uint32_t hi, float& peak) {
  return run_pass<1>(pass, c, lo, hi, peak);
}

/// Runs `pass` over particles [lo, hi) on `path`. Returns predict_density's Σ e_i (its largest
/// e_i in peak), 0 for the other passes.
float run(KernelPath path, Pass pass, const Ctx& c, std::uint32_t lo, std::uint32_t hi,
          float& peak) {
  return path == KernelPath::kSimd ? run_simd(pass, c, lo, hi, peak)
                                   : run_scalar(pass, c, lo, hi, peak);
}
void run(KernelPath path, Pass pass, const Ctx& c, std::uint32_t lo, std::uint32_t hi) {
  float unused = 0.0f;
  (void)run(path, pass, c, lo, hi, unused);
}


}  // namespace

// -----------------------------------------------------------------------------------------------

Solver::Solver(const SceneDesc& scene, SolverOptions options)
    : scene_(scene), options_(options), physics_(scene.physics), kernel_(options.smoothing_ratio * scene.spacing) {
  FS_ASSERT(validate(scene).ok(), "Solver needs a validated scene");
  const float dx = scene_.spacing;

  // Mass so that a full lattice at spacing dx sums to exactly ρ0.
  float lattice = 0.0f;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) lattice += kernel_.W(dx * std::sqrt(float(i * i + j * j)));
  mass_ = physics_.rest_density / lattice;

  for (const Obstacle& o : scene_.obstacles) {
    obstacle_polys_.push_back(o.points);
    obstacle_bounds_.push_back(core::bounds(o.points));
    obstacle_velocity_.push_back({});
  }

  const float band = (kBoundaryLayers + 1) * dx;
  const Box2 domain{{scene_.container.lo.x - band, scene_.container.lo.y - band},
                    {scene_.container.hi.x + band, scene_.container.hi.y + band}};
  grid_.configure(domain, kernel_.support());
  bgrid_.configure(domain, kernel_.support());

  build_boundary();
  seed_fluid();

  float top = scene_.container.lo.y;
  for (std::uint32_t i = 0; i < n_; ++i) top = std::max(top, y_[i]);
  fluid_height_ = std::max(top - scene_.container.lo.y, dx);
  set_sound_speed();

  for (std::uint32_t i = 0; i < n_; ++i)
    max_speed_ = std::max(max_speed_, std::sqrt(vx_[i] * vx_[i] + vy_[i] * vy_[i]));

  if (physics_.solver != PressureSolver::kWcsph) {
    // The DFSPH factor's (and IISPH diagonal's) denominator for a full lattice neighbourhood; a particle with less
    // than 1% of it (nearly alone) gets no pressure correction rather than a huge one.
    float gx = 0, gy = 0, g2 = 0;
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j) {
        const float r = dx * std::sqrt(float(i * i + j * j));
        if (r <= 0 || r >= kernel_.support()) continue;
        const float dw = kernel_.dWdr(r);
        gx += dw * i / std::sqrt(float(i * i + j * j));
        gy += dw * j / std::sqrt(float(i * i + j * j));
        g2 += dw * dw;
      }
    den_min_ = 0.01f * mass_ * mass_ * (gx * gx + gy * gy + g2);
  }
  if (physics_.solver == PressureSolver::kDfsph) {
    sort_particles();
    compute_density_factor();
  }
}

// Speed of sound from the scene's scale: the fastest expected speed is free fall over the
// fluid's height, or what the user's tools impose; c = 10 v keeps density errors near 1%.
void Solver::set_sound_speed() {
  const float g = std::sqrt(core::dot(physics_.gravity, physics_.gravity));
  const float v_ref =
      std::max({std::sqrt(2.0f * g * fluid_height_), physics_.expected_speed, 0.1f});
  c_ = 10.0f * v_ref;
  tait_b_ = physics_.rest_density * c_ * c_ / 7.0f;
  sound_gravity_ = g;
}

void Solver::build_boundary() {
  const float dx = scene_.spacing;
  const Box2 c = scene_.container;
  // Container: kBoundaryLayers lattice layers outside each wall, corners included. The wall
  // surface lies half a spacing beyond the innermost layer's centres.
  auto axis = [&](float lo, float hi) {
    std::vector<float> v;
    for (int k = kBoundaryLayers - 1; k >= 0; --k) v.push_back(lo - (k + 0.5f) * dx);
    const int inner = int(std::floor((hi - lo) / dx + 1e-3f));  // whole spacings that fit
    for (int k = 0; k < inner; ++k) v.push_back(lo + (k + 0.5f) * dx);
    for (int k = 0; k < kBoundaryLayers; ++k) v.push_back(hi + (k + 0.5f) * dx);
    return v;
  };
  const std::vector<float> xs = axis(c.lo.x, c.hi.x), ys = axis(c.lo.y, c.hi.y);
  std::vector<float> bx, by;
  for (float yy : ys)
    for (float xx : xs)
      if (xx < c.lo.x || xx > c.hi.x || yy < c.lo.y || yy > c.hi.y) {
        bx.push_back(xx);
        by.push_back(yy);
      }
  // Obstacles: lattice points inside within a band of kBoundaryLayers spacings, plus samples on
  // the outline where the lattice misses it (thin features).
  for (const auto& poly : obstacle_polys_) {
    const Box2 b = core::bounds(poly);
    const std::size_t first = bx.size();
    const int i0 = int(std::floor((b.lo.x - c.lo.x) / dx)) - 1;
    const int i1 = int(std::ceil((b.hi.x - c.lo.x) / dx)) + 1;
    const int j0 = int(std::floor((b.lo.y - c.lo.y) / dx)) - 1;
    const int j1 = int(std::ceil((b.hi.y - c.lo.y) / dx)) + 1;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec2 p{c.lo.x + (i + 0.5f) * dx, c.lo.y + (j + 0.5f) * dx};
        if (!core::inside(poly, p)) continue;
        const Vec2 q = core::closest_on_boundary(poly, p);
        if (core::length(p - q) > kBoundaryLayers * dx) continue;
        bx.push_back(p.x);
        by.push_back(p.y);
      }
    for (std::size_t e = 0; e < poly.size(); ++e) {
      const Vec2 a = poly[e], d = poly[(e + 1) % poly.size()] - a;
      const int steps = std::max(1, int(std::ceil(core::length(d) / dx)));
      for (int s = 0; s < steps; ++s) {
        const Vec2 p = a + d * (float(s) / float(steps));
        bool covered = false;
        for (std::size_t k = first; k < bx.size() && !covered; ++k) {
          const float ddx = bx[k] - p.x, ddy = by[k] - p.y;
          covered = ddx * ddx + ddy * ddy < 0.5625f * dx * dx;
        }
        if (!covered) {
          bx.push_back(p.x);
          by.push_back(p.y);
        }
      }
    }
  }
  nb_ = std::uint32_t(bx.size());
  std::vector<std::uint32_t> keys;
  bgrid_.sort(bx.data(), by.data(), nb_, keys);
  bx_.assign(nb_ + kPad, 0.0f);
  by_.assign(nb_ + kPad, 0.0f);
  const auto order = bgrid_.order();
  for (std::uint32_t k = 0; k < nb_; ++k) {
    bx_[k] = bx[order[k]];
    by_[k] = by[order[k]];
  }
}

void Solver::seed_fluid() {
  const float dx = scene_.spacing;
  const Box2 c = scene_.container;
  const float gap = 0.5f * dx;
  std::unordered_set<std::uint64_t> taken;
  std::vector<float> xs, ys;
  std::vector<std::uint32_t> colors;
  auto try_add = [&](int i, int j, Rgba8 color, auto&& accept) {
    const Vec2 p{c.lo.x + (i + 0.5f) * dx, c.lo.y + (j + 0.5f) * dx};
    if (!c.contains(p) || !accept(p)) return;
    for (const auto& poly : obstacle_polys_)
      if (core::inside(poly, p) || core::length(core::closest_on_boundary(poly, p) - p) < gap)
        return;
    if (!taken.insert((std::uint64_t(std::uint32_t(i)) << 32) | std::uint32_t(j)).second) return;
    xs.push_back(p.x);
    ys.push_back(p.y);
    colors.push_back(color.packed());
  };
  auto lattice_range = [&](Box2 b, auto&& accept, Rgba8 color) {
    const int i0 = std::max(0, int(std::floor((b.lo.x - c.lo.x) / dx - 0.5f)));
    const int i1 = int(std::ceil((b.hi.x - c.lo.x) / dx));
    const int j0 = std::max(0, int(std::floor((b.lo.y - c.lo.y) / dx - 0.5f)));
    const int j1 = int(std::ceil((b.hi.y - c.lo.y) / dx));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) try_add(i, j, color, accept);
  };
  for (const FluidBlock& blk : scene_.blocks)
    lattice_range(blk.box, [&](Vec2 p) {
      return p.x >= blk.box.lo.x && p.x < blk.box.hi.x && p.y >= blk.box.lo.y && p.y < blk.box.hi.y;
    }, blk.color);
  for (const FluidPolygon& fp : scene_.polygons)
    lattice_range(core::bounds(fp.points), [&](Vec2 p) { return core::inside(fp.points, p); },
                  fp.color);

  n_ = std::uint32_t(xs.size());
  const std::size_t cap = n_ + kPad;
  x_.assign(cap, 0.0f);
  y_.assign(cap, 0.0f);
  vx_.assign(cap, 0.0f);
  vy_.assign(cap, 0.0f);
  ax_.assign(cap, 0.0f);
  ay_.assign(cap, 0.0f);
  rho_.assign(cap, physics_.rest_density);
  pr_.assign(cap, 0.0f);
  if (physics_.solver == PressureSolver::kDfsph) fy_.assign(cap, 0.0f);
  rgba_.assign(cap, 0u);
  id_.assign(cap, 0u);
  scratch_u32_.assign(cap, 0u);
  for (std::uint32_t i = 0; i < n_; ++i) {
    x_[i] = xs[i];
    y_[i] = ys[i];
    id_[i] = i;
    next_id_ = i + 1;
    rgba_[i] = colors[i];
    if (scene_.stripes.enabled) {
      const auto& sc = scene_.stripes.colors;
      const auto band = std::size_t(std::max(0.0f, (ys[i] - c.lo.y) / scene_.stripes.width));
      rgba_[i] = sc[band % sc.size()].packed();
    }
  }
}

void Solver::write_padding() {
  for (std::uint32_t k = n_; k < n_ + kPad; ++k) {
    x_[k] = y_[k] = vx_[k] = vy_[k] = pr_[k] = 0.0f;
    rho_[k] = physics_.rest_density;
  }
}

void Solver::sort_particles() {
  nbs_.valid = false;  // indices change
  grid_.sort(x_.data(), y_.data(), n_, scratch_u32_);
  const std::uint32_t* order = grid_.order().data();
  const std::int64_t n = n_;
  // Gather each live field through one scratch array (the acceleration ax, which every step
  // recomputes): after the swap the old field's storage is the next scratch.
  auto gather = [&](std::vector<float>& field) {
    float* dst = ax_.data();
    const float* src = field.data();
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) dst[k] = src[order[k]];
    field.swap(ax_);
  };
  gather(x_), gather(y_), gather(vx_), gather(vy_);
  if (physics_.solver == PressureSolver::kDfsph) gather(ay_);  // p/ρ² of the last solve
  if (physics_.solver == PressureSolver::kIisph) gather(pr_);  // p: the next warm start
  if (!vdx_.empty()) gather(vdx_), gather(vdy_);  // the implicit viscosity's warm start
  auto gather_u32 = [&](std::vector<std::uint32_t>& field) {
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n; ++k) scratch_u32_[k] = field[order[k]];
    field.swap(scratch_u32_);
  };
  gather_u32(rgba_), gather_u32(id_);
  write_padding();
}

void Solver::compute_density() {
  Ctx c = pressure_ctx(0.0f, 0.0f);
  c.tait_b = tait_b_;
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    run(options_.path, Pass::kDensity, c, lo, hi);
  });
}

void Solver::compute_forces() {
  const bool dfsph = physics_.solver == PressureSolver::kDfsph;
  Ctx c = pressure_ctx(0.0f, 0.0f);
  // Laminar viscosity (Morris 1997 form): a = 2(d+2) ν Σ m/ρ_j (v_ij·x_ij)/(r² + 0.01h²) ∇W,
  // with ν = user viscosity + artificial viscosity (kinematic_viscosity); 0 here when the
  // implicit solve (viscosity.cpp) takes it.
  const float nu = implicit_viscosity_ ? 0.0f : kinematic_viscosity();
  c.visc_k = 8.0f * nu * mass_;
  c.wall_visc_k = physics_.wall_friction * c.visc_k;
  c.eps2 = 0.01f * kernel_.h * kernel_.h;
  c.gx = physics_.gravity.x, c.gy = physics_.gravity.y;
  // DFSPH keeps p/ρ² of the last solve in ay (pressure() reports it) and β in pr, so the y
  // acceleration goes to fy.
  float* acc_y = dfsph ? fy_.data() : ay_.data();
  c.ax = ax_.data(), c.ay = acc_y;
  const Pass pass = dfsph ? Pass::kNonpressureForces : Pass::kForces;  // DFSPH: from the solves
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    run(options_.path, pass, c, lo, hi);
  });
  finish_forces(acc_y);
}

void Solver::finish_forces(float* acc_y) {
  if (!forces_.empty()) {
    const ForceContext fc{n_,         &grid_,      mass_,       x_.data(), y_.data(),
                          vx_.data(), vy_.data(), rho_.data(), id_.data(), ax_.data(),
                          acc_y,      time_};
    for (auto& [handle, f] : forces_) f(fc);
  }
  // Largest acceleration, per block then in block order.
  const std::uint32_t blocks = (n_ + kBlock - 1) / kBlock;
  block_max_.assign(blocks, 0.0f);
  for_blocks(n_, [&](std::uint32_t b, std::uint32_t lo, std::uint32_t hi) {
    float m = 0.0f;
    for (std::uint32_t i = lo; i < hi; ++i) m = std::max(m, ax_[i] * ax_[i] + acc_y[i] * acc_y[i]);
    block_max_[b] = m;
  });
  float m = 0.0f;
  for (float v : block_max_) m = std::max(m, v);
  max_accel_ = std::sqrt(m);
}

float Solver::kinematic_viscosity() const {
  // The user's ν plus the artificial part α h c / 8 (Monaghan, 2D equivalence).
  return physics_.viscosity + physics_.artificial_viscosity * kernel_.h * c_ / 8.0f;
}

// CFL: WCSPH resolves sound waves; DFSPH and IISPH only the flow (their pressure is implicit).
// The flow speed, or a moving solid's when it is faster (it pushes particles as far), at most
// the speed cap (no particle is faster after a step: a faster solid only moves the particles
// it pushes out of itself, at most by the depth they were inside).
double Solver::flow_dt(float speed) const {
  const float v = std::min(speed, speed_cap());
  const double flow = std::max(v, 1e-6f);
  switch (physics_.solver) {
    case PressureSolver::kDfsph: return options_.dfsph_cfl * scene_.spacing / flow;
    case PressureSolver::kIisph: return options_.iisph_cfl * scene_.spacing / flow;
    case PressureSolver::kWcsph: break;
  }
  return options_.cfl * scene_.spacing / (c_ + v);
}

double Solver::flow_dt() const {
  if (physics_.solver == PressureSolver::kWcsph) return flow_dt(max_speed_);
  float solid = 0.0f;
  for (Vec2 v : obstacle_velocity_) solid = std::max(solid, core::length(v));
  return flow_dt(std::max(max_speed_, solid));
}

// The smallest substep: the CFL step of a particle at the speed cap. A particle moves at most
// speed_cap() dt per step whatever its acceleration, so at this dt none moves more than the
// CFL fraction of a spacing, what the CFL condition allows ordinary flow; a smaller step
// could not make a step safer, only a frame longer. The force condition (a dt² ≤ k² h) may
// ask for less under accelerations of thousands of g (a pressure solve facing overlapping
// particles, a hand put down onto packed liquid): this floor bounds the substeps of a frame
// of length T by ceil(T / min_dt()), e.g. 1,418 for 1/30 s of the soak's 4,000-particle heart
// (dx = 4.7 mm, 100 m/s, CFL 0.5).
double Solver::min_dt() const { return flow_dt(speed_cap()); }

void Solver::decide_viscosity(double max_dt) {
  implicit_viscosity_ = viscosity_is_implicit(max_dt);
  if (!implicit_viscosity_) viscosity_warm_ = false;  // the next solve starts from zero
}

bool Solver::viscosity_is_implicit(double max_dt) const {
  const float nu = kinematic_viscosity();
  switch (options_.viscosity) {
    case ViscosityMode::kExplicit: return false;
    case ViscosityMode::kImplicit: return nu > 0.0f;
    case ViscosityMode::kAuto: break;
  }
  // Implicit where the explicit limit dt ≤ h²/8ν would shrink the step below what the other
  // conditions allow; below that the explicit term is one pass the step makes anyway. The
  // force condition is the last step's (this step's forces come after the choice), with at
  // least gravity (a first step starts from rest).
  return nu > 0.0f && explicit_viscosity_dt(nu) < std::min(max_dt, step_limit(false, true));
}

double Solver::explicit_viscosity_dt(float nu) const {
  return 0.125 * double(kernel_.h) * kernel_.h / nu;
}

double Solver::step_limit(bool explicit_viscosity, bool with_gravity) const {
  const float h = kernel_.h;
  const PressureSolver solver = physics_.solver;
  const double floor = min_dt();
  double dt = flow_dt();
  // Force condition. The implicit solvers limit the compression a step brings before the
  // solve (a dt² ≤ h/100) more tightly than WCSPH (a dt² ≤ h/16); never below the floor.
  const double force_k = solver == PressureSolver::kWcsph ? 0.25 : 0.1;
  const float accel =
      with_gravity ? std::max(max_accel_, core::length(physics_.gravity)) : max_accel_;
  if (accel > 0) dt = std::min(dt, std::max(floor, force_k * std::sqrt(h / accel)));
  // Explicit viscosity is stable for dt ≤ h²/8ν; the implicit solve (viscosity.cpp) at any dt.
  const float nu = kinematic_viscosity();
  if (nu > 0 && explicit_viscosity) dt = std::min(dt, explicit_viscosity_dt(nu));
  // IISPH warm-starts from the last pressure: dt recovers from a slowdown gradually.
  if (solver == PressureSolver::kIisph && last_dt_ > 0)
    dt = std::min(dt, std::max(floor, double(options_.iisph_dt_growth) * last_dt_));
  return dt;
}

double Solver::choose_dt(double max_dt) const {
  const double dt = step_limit(!implicit_viscosity_, false);
  if (dt >= max_dt) return max_dt;
  // Split the remaining interval evenly rather than leaving a sliver at its end.
  const double pieces = std::ceil(max_dt / dt);
  return max_dt / pieces;
}

namespace {

/// One axis of the container guard: a coordinate p past [lo, hi] is mirrored back in at the
/// line it crossed (clamped where the overshoot is larger than the box: a solid's push), and
/// its velocity v keeps only the part away from that wall.
void wall_guard(float& p, float& v, float lo, float hi) {
  if (p < lo) {
    p = std::min(lo + (lo - p), hi);
    v = std::max(v, 0.0f);
  } else if (p > hi) {
    p = std::max(hi - (p - hi), lo);
    v = std::min(v, 0.0f);
  }
}

}  // namespace

void Solver::integrate(float dt, bool kick) {
  nbs_.valid = false;  // positions move
  const Box2 box = scene_.container;
  const float gap = kWallGap * scene_.spacing;
  const Box2 inner{{box.lo.x + gap, box.lo.y + gap}, {box.hi.x - gap, box.hi.y - gap}};
  const std::uint32_t blocks = (n_ + kBlock - 1) / kBlock;
  block_max_.assign(blocks, 0.0f);
  const float keep = damping_tau_ > 0 ? 1.0f / (1.0f + dt / damping_tau_) : 1.0f;
  const float kdt = kick ? dt : 0.0f;
  const float cap2 = speed_cap() * speed_cap();
  for_blocks(n_, [&](std::uint32_t b, std::uint32_t lo, std::uint32_t hi) {
    float vmax2 = 0.0f;
    for (std::uint32_t i = lo; i < hi; ++i) {
      // Symplectic Euler: v ← v + dt a, x ← x + dt v (DFSPH has applied the kick already).
      float vx = vx_[i], vy = vy_[i];
      if (kick) vx = (vx + kdt * ax_[i]) * keep, vy = (vy + kdt * ay_[i]) * keep;
      cap_speed(vx, vy, cap2);
      const Vec2 from{x_[i], y_[i]};
      Vec2 p{from.x + dt * vx, from.y + dt * vy};
      // Obstacles: stop at the first crossing of the path, drop the velocity into the surface.
      for (std::size_t o = 0; o < obstacle_polys_.size(); ++o) {
        const Box2& ob = obstacle_bounds_[o];
        if (std::max(from.x, p.x) < ob.lo.x || std::min(from.x, p.x) > ob.hi.x ||
            std::max(from.y, p.y) < ob.lo.y || std::min(from.y, p.y) > ob.hi.y)
          continue;
        const auto& poly = obstacle_polys_[o];
        // Velocities relative to the solid: static obstacles rest; the moving one carries
        // what it pushes along its normal.
        const Vec2 vs = obstacle_velocity_[o];
        // A particle past the surface is mirrored back in it (plus the guard gap), not put on
        // it: particles reaching one point of a surface, or lying at different depths on one
        // normal of it, would all land on one spot, and coincident particles feel no pressure
        // from each other (∇W = 0 at r = 0), so nothing ever parts them again (the soak's
        // hand put down over packed liquid made such piles, 10-40 ρ0 dense, and the pressure
        // solves then hit their iteration limits in every step).
        if (auto hit = core::first_crossing(poly, from, p)) {
          const Vec2 at = from + (p - from) * hit->t;
          p = p + hit->normal * (2.0f * core::dot(at - p, hit->normal) + gap);
          const float vn = (vx - vs.x) * hit->normal.x + (vy - vs.y) * hit->normal.y;
          if (vn < 0) vx -= vn * hit->normal.x, vy -= vn * hit->normal.y;
        }
        if (core::inside(poly, p)) {  // started inside (contact, or a solid moved onto it)
          const Vec2 q = core::closest_on_boundary(poly, p);
          Vec2 out = q - p;
          const float len = core::length(out);
          out = len > 0 ? out * (1.0f / len) : Vec2{0, 1};
          const Vec2 mirrored = q + out * (len + gap);
          p = core::inside(poly, mirrored) ? q + out * gap : mirrored;  // another lobe: the surface
          const float vn = (vx - vs.x) * out.x + (vy - vs.y) * out.y;
          if (vn < 0) vx -= vn * out.x, vy -= vn * out.y;
        }
      }
      // Container: mirror an overshoot back in at the guard line (clamping put every particle
      // that left through a corner onto the corner point), keep only the velocity away from
      // the wall.
      wall_guard(p.x, vx, inner.lo.x, inner.hi.x);
      wall_guard(p.y, vy, inner.lo.y, inner.hi.y);
      x_[i] = p.x, y_[i] = p.y, vx_[i] = vx, vy_[i] = vy;
      vmax2 = std::max(vmax2, vx * vx + vy * vy);
    }
    block_max_[b] = vmax2;
  });
  float m = 0.0f;
  for (float v : block_max_) m = std::max(m, v);
  max_speed_ = std::sqrt(m);
}

double Solver::step(double max_dt) {
  switch (physics_.solver) {
    case PressureSolver::kDfsph: return step_dfsph(max_dt);
    case PressureSolver::kIisph: return step_iisph(max_dt);
    case PressureSolver::kWcsph: break;
  }
  return step_wcsph(max_dt);
}

double Solver::step_wcsph(double max_dt) {
  // The Tait stiffness follows live gravity (a fixed c lets gravity turned up compress the
  // liquid many times over, until particles overlap).
  if (std::sqrt(core::dot(physics_.gravity, physics_.gravity)) != sound_gravity_)
    set_sound_speed();
  const double t0 = omp_get_wtime();
  sort_particles();
  const double ts = omp_get_wtime();
  compute_density();
  const double t1 = omp_get_wtime();
  decide_viscosity(max_dt);
  compute_forces();
  const double t2 = omp_get_wtime();
  const double dt = choose_dt(max_dt);
  if (implicit_viscosity_) {
    kick(float(dt), ax_.data(), ay_.data(), true);
    viscosity_solve(float(dt));
  }
  integrate(float(dt), !implicit_viscosity_);
  const double t3 = omp_get_wtime();
  times_.sort += ts - t0;
  times_.density += t1 - ts;
  times_.forces += t2 - t1;
  times_.integrate += t3 - t2;
  time_ += dt;
  ++steps_;
  return dt;
}

// [seed000 eq.1], ρ Dv/Dt = F_pressure + F_viscosity + ρg + F_externals, is what every step
// integrates: step 1 below gathers the viscosity, gravity and the hooks' F_externals (the shape
// operators' forces), the pressure solve adds F_pressure.
// DFSPH step (Bender & Koschier 2015, Alg. 1). On entry the particles are sorted, ρ holds for
// the current positions, the velocity is divergence-free and ay holds p/ρ² of the last
// constant-density solve (reported by pressure()).
//   1. non-pressure forces (viscosity, wall friction, gravity, hooks) → a (ax, pr); dt from
//      v_max and a_max
//   2. v* = v + dt a; ρ and β at the current positions (rho, pr) are those of step 5 of the
//      last step (same positions: one neighbour pass per step saved). Where the explicit
//      viscosity limit would bind, step 1 leaves viscosity and wall friction out and the
//      implicit solve (viscosity.cpp) corrects v* over the neighbour lists.
//   3. constant-density solve: correct v* until the mean predicted density error ≤ tolerance
//      (no warm start: restarting from the last step's pressure, with clamped or with relaxed
//      unclamped corrections, destabilised the dam break and the tank; docs/performance.md)
//   4. x ← x + dt v* (with the same collision guard as WCSPH)
//   5. sort, ρ and β at the new positions
//   6. divergence solve: correct v until the mean density change dt·Dρ/Dt ≤ tolerance
void Solver::kick(float dt, const float* ax, const float* ay, bool damp) {
  const float keep = damp && damping_tau_ > 0 ? 1.0f / (1.0f + dt / damping_tau_) : 1.0f;
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    for (std::uint32_t i = lo; i < hi; ++i) {
      vx_[i] = (vx_[i] + dt * ax[i]) * keep;
      vy_[i] = (vy_[i] + dt * ay[i]) * keep;
    }
  });
}

double Solver::step_dfsph(double max_dt) {
  const double t0 = omp_get_wtime();
  decide_viscosity(max_dt);
  compute_forces();
  const double dt = choose_dt(max_dt);
  const float fdt = float(dt);
  kick(fdt, ax_.data(), fy_.data(), true);
  // ρ and β at the current positions (and the neighbour lists) are still those of step 5 of
  // the last step (or the constructor): nothing moves particles between steps, and the force
  // pass writes fy. A copied Solver has no lists yet and rebuilds them (the same ρ and β).
  const double t1 = omp_get_wtime();
  if (options_.dfsph_neighbour_lists && !nbs_.valid) compute_density_factor();
  if (implicit_viscosity_) viscosity_solve(fdt);  // on v*, from the lists
  const double t2 = omp_get_wtime();
  iterations_.density += pressure_solve(fdt, 1.0f, options_.dfsph_density_tolerance, 1);
  const double t3 = omp_get_wtime();
  integrate(fdt, false);
  const double t4 = omp_get_wtime();
  sort_particles();
  const double t5 = omp_get_wtime();
  compute_density_factor();
  const double t6 = omp_get_wtime();
  iterations_.divergence += pressure_solve(fdt, 0.0f, options_.dfsph_divergence_tolerance, 0);
  cap_and_measure_speed();
  const double t7 = omp_get_wtime();
  times_.forces += t1 - t0;
  times_.density += (t2 - t1) + (t6 - t5);
  times_.pressure += (t3 - t2) + (t7 - t6);
  times_.integrate += t4 - t3;
  times_.sort += t5 - t4;
  time_ += dt;
  ++steps_;
  return dt;
}

// The context of every neighbour pass (named for the DFSPH solves, its first user): the force
// pass adds its viscosity and gravity constants, the WCSPH density pass the Tait B.
KernelCtx Solver::pressure_ctx(float dt, float density_weight) {
  Ctx c{};
  c.x = x_.data(), c.y = y_.data(), c.vx = vx_.data(), c.vy = vy_.data();
  c.rho = rho_.data(), c.pr = pr_.data(), c.bx = bx_.data(), c.by = by_.data();
  c.grid = &grid_, c.bgrid = &bgrid_;
  c.support2 = kernel_.support() * kernel_.support();
  c.sigma = kernel_.sigma, c.grad = kernel_.grad();
  c.mass = mass_, c.rho0 = physics_.rest_density;
  c.k = ax_.data(), c.out_k = ax_.data();
  c.vx_out = vx_.data(), c.vy_out = vy_.data();
  c.dt = dt, c.density_weight = density_weight, c.den_min = den_min_;
  c.pressure_sum = ay_.data();
  c.out_rho = rho_.data(), c.out_pr = pr_.data();
  if (nbs_.valid) {
    c.nb_j = nbs_.j.data(), c.nb_gx = nbs_.gx.data(), c.nb_gy = nbs_.gy.data();
    c.nb_count = nbs_.count.data();
    c.gbx = nbs_.gbx.data(), c.gby = nbs_.gby.data(), c.nb_cap = nbs_.cap;
  }
  return c;
}

void Solver::compute_density_factor() {
  Ctx c = pressure_ctx(0.0f, 0.0f);
  if (options_.dfsph_neighbour_lists) {
    if (nbs_.cap == 0) nbs_.cap = (options_.dfsph_neighbour_cap + 7u) & ~7u;
    if (nbs_.cap == 0) {
      // Room for 1.6× the neighbours of a rest lattice within the support (π (2h/dx)²), in
      // whole 8-entry groups: a particle needs 60% compression to overflow.
      const float r = kernel_.support() / scene_.spacing;
      nbs_.cap = (std::uint32_t(1.6f * 3.14159265f * r * r) + 7u) & ~7u;
    }
    const std::size_t slots = std::size_t(n_) * (nbs_.cap + 8);
    nbs_.j.resize(slots);
    nbs_.gx.resize(slots);
    nbs_.gy.resize(slots);
    nbs_.count.resize(n_);
    nbs_.gbx.resize(n_);
    nbs_.gby.resize(n_);
    c.nb_j = nbs_.j.data(), c.nb_gx = nbs_.gx.data(), c.nb_gy = nbs_.gy.data();
    c.nb_count = nbs_.count.data();
    c.gbx = nbs_.gbx.data(), c.gby = nbs_.gby.data(), c.nb_cap = nbs_.cap;
  }
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    run(options_.path, Pass::kDensityFactor, c, lo, hi);
  });
  for (std::uint32_t k = n_; k < n_ + kPad; ++k) pr_[k] = 0.0f;
  nbs_.valid = options_.dfsph_neighbour_lists;
}

int Solver::pressure_solve(float dt, float density_weight, float tolerance, int min_updates) {
  if (n_ == 0 || dt <= 0.0f) return 0;
  Ctx c = pressure_ctx(dt, density_weight);
  const std::uint32_t blocks = (n_ + kBlock - 1) / kBlock;
  block_max_.assign(blocks, 0.0f);
  block_peak_.assign(blocks, 0.0f);
  const double limit = double(tolerance) * physics_.rest_density * n_;
  // The density solve also bounds the largest compression; the divergence solve the mean only.
  const float peak_limit = density_weight > 0
                               ? options_.dfsph_peak_density_tolerance * physics_.rest_density
                               : std::numeric_limits<float>::infinity();
  for (std::uint32_t k = n_; k < n_ + kPad; ++k) ax_[k] = ay_[k] = 0.0f;  // SIMD tails
  if (density_weight > 0) std::fill(ay_.begin(), ay_.end(), 0.0f);  // a new step's pressure
  int updates = 0;
  for (;;) {
    for_blocks(n_, [&](std::uint32_t b, std::uint32_t lo, std::uint32_t hi) {
      block_max_[b] = run(options_.path, Pass::kPredict, c, lo, hi, block_peak_[b]);
    });
    double total = 0.0;
    float peak = 0.0f;
    for (std::size_t b = 0; b < blocks; ++b) {  // block order: deterministic
      total += block_max_[b];
      peak = std::max(peak, block_peak_[b]);
    }
    if ((updates >= min_updates && total <= limit && peak <= peak_limit) ||
        updates >= options_.dfsph_max_iterations)
      break;
    for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
      run(options_.path, Pass::kUpdate, c, lo, hi);
    });
    ++updates;
  }
  return updates;
}

// No particle moves faster than kSpeedLimit (100 m/s, the fastest an emitter pours), the
// WCSPH sound speed c or twice the free-fall speed across the container under the current
// gravity, whichever is most. Without a bound an implicit solve facing overlapping particles
// (a hand outline placed inside packed liquid) feeds back on itself — the correction velocity
// grows as 1/dt while the CFL condition shrinks dt — until the state is not finite (found by
// `flowsculpt soak`); with it, dt stays ≥ 0.5 dx / cap. Ordinary runs never come near it.
float Solver::speed_cap() const {
  constexpr float kSpeedLimit = 100.0f;  // [m/s]
  const Box2 box = scene_.container;
  const float g = core::length(physics_.gravity);
  const float fall = 2.0f * std::sqrt(2.0f * g * std::max(box.width(), box.height()));
  return std::max({kSpeedLimit, c_, fall});
}

void Solver::cap_speed(float& vx, float& vy, float cap2) {
  const float v2 = vx * vx + vy * vy;
  if (v2 > cap2) {
    const float k = std::sqrt(cap2 / v2);
    vx *= k, vy *= k;
  }
}

void Solver::cap_and_measure_speed() {
  const std::uint32_t blocks = (n_ + kBlock - 1) / kBlock;
  block_max_.assign(blocks, 0.0f);
  const float cap2 = speed_cap() * speed_cap();
  for_blocks(n_, [&](std::uint32_t b, std::uint32_t lo, std::uint32_t hi) {
    float m = 0.0f;
    for (std::uint32_t i = lo; i < hi; ++i) {
      cap_speed(vx_[i], vy_[i], cap2);
      m = std::max(m, vx_[i] * vx_[i] + vy_[i] * vy_[i]);
    }
    block_max_[b] = m;
  });
  float m = 0.0f;
  for (float v : block_max_) m = std::max(m, v);
  max_speed_ = std::sqrt(m);
}

void Solver::advance_to(double t_end) {
  while (time_ < t_end) {
    const double remaining = t_end - time_;
    if (remaining < 1e-12) {
      time_ = t_end;
      break;
    }
    step(remaining);
  }
}

void Solver::settle(double seconds, double tau) {
  damping_tau_ = float(tau);
  advance_to(time_ + seconds);
  damping_tau_ = 0;
  std::fill(vx_.begin(), vx_.end(), 0.0f);
  std::fill(vy_.begin(), vy_.end(), 0.0f);
  max_speed_ = 0;
  time_ = 0;
  steps_ = 0;
}

std::uint32_t Solver::add_particles(std::span<const Vec2> positions, Vec2 velocity,
                                    std::uint32_t rgba, std::uint32_t max_total) {
  const Box2 c = scene_.container;
  const float gap = kWallGap * scene_.spacing;
  std::uint32_t added = 0;
  for (const Vec2 p : positions) {
    if (n_ >= max_total) break;
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    if (p.x <= c.lo.x + gap || p.x >= c.hi.x - gap || p.y <= c.lo.y + gap || p.y >= c.hi.y - gap)
      continue;
    bool blocked = false;
    for (const auto& poly : obstacle_polys_) blocked = blocked || core::inside(poly, p);
    if (blocked) continue;
    // Every per-particle array grows by one (the padding stays behind the last particle).
    auto grow = [&](auto& v, auto value) {
      if (v.empty()) return;
      v.resize(std::max<std::size_t>(v.size(), n_ + 1 + kPad));
      v[n_] = value;
    };
    grow(x_, p.x), grow(y_, p.y), grow(vx_, velocity.x), grow(vy_, velocity.y);
    grow(ax_, 0.0f), grow(ay_, 0.0f), grow(rho_, physics_.rest_density), grow(pr_, 0.0f);
    grow(fy_, 0.0f), grow(rgba_, rgba), grow(id_, next_id_++), grow(scratch_u32_, 0u);
    grow(vdx_, 0.0f), grow(vdy_, 0.0f);
    for (auto* v : {&res_, &dir_, &kdir_, &adx_, &ady_, &diag_, &gbx_, &gby_, &wxx_, &wxy_, &wyy_})
      grow(*v, 0.0f);
    ++n_;
    ++added;
  }
  if (added > 0) {
    write_padding();
    nbs_.valid = false;
    const float v = std::sqrt(velocity.x * velocity.x + velocity.y * velocity.y);
    max_speed_ = std::max(max_speed_, v);
    // DFSPH expects ρ and β at the current positions on entry to a step.
    if (physics_.solver == PressureSolver::kDfsph) {
      sort_particles();
      compute_density_factor();
    }
  }
  return added;
}

void Solver::set_velocities(const std::function<Vec2(Vec2)>& v) {
  float m = 0.0f;
  for (std::uint32_t i = 0; i < n_; ++i) {
    const Vec2 u = v({x_[i], y_[i]});
    vx_[i] = u.x, vy_[i] = u.y;
    m = std::max(m, vx_[i] * vx_[i] + vy_[i] * vy_[i]);
  }
  max_speed_ = std::sqrt(m);
}

void Solver::set_moving_obstacle(std::vector<Vec2> outline, Vec2 velocity, std::size_t slot) {
  FS_ASSERT(outline.size() >= 3, "a moving obstacle needs 3 vertices");
  const std::size_t first = obstacle_polys_.size() - moving_slots_.size();
  std::size_t k = 0;
  while (k < moving_slots_.size() && moving_slots_[k] < slot) ++k;
  const auto at = std::ptrdiff_t(first + k);
  if (k == moving_slots_.size() || moving_slots_[k] != slot) {  // a new slot, in slot order
    moving_slots_.insert(moving_slots_.begin() + std::ptrdiff_t(k), slot);
    obstacle_polys_.insert(obstacle_polys_.begin() + at, std::vector<Vec2>{});
    obstacle_bounds_.insert(obstacle_bounds_.begin() + at, Box2{});
    obstacle_velocity_.insert(obstacle_velocity_.begin() + at, Vec2{});
  }
  obstacle_bounds_[std::size_t(at)] = core::bounds(outline);
  obstacle_polys_[std::size_t(at)] = std::move(outline);
  obstacle_velocity_[std::size_t(at)] = velocity;
}

void Solver::clear_moving_obstacle(std::size_t slot) {
  const std::size_t first = obstacle_polys_.size() - moving_slots_.size();
  for (std::size_t k = 0; k < moving_slots_.size(); ++k) {
    if (moving_slots_[k] != slot) continue;
    const auto at = std::ptrdiff_t(first + k);
    moving_slots_.erase(moving_slots_.begin() + std::ptrdiff_t(k));
    obstacle_polys_.erase(obstacle_polys_.begin() + at);
    obstacle_bounds_.erase(obstacle_bounds_.begin() + at);
    obstacle_velocity_.erase(obstacle_velocity_.begin() + at);
    return;
  }
}

int Solver::add_external_force(ExternalForce f) {
  forces_.emplace_back(next_force_handle_, std::move(f));
  return next_force_handle_++;
}

void Solver::remove_external_force(int handle) {
  std::erase_if(forces_, [&](const auto& p) { return p.first == handle; });
}

float Solver::pressure(std::uint32_t i) const {
  if (physics_.solver == PressureSolver::kDfsph) return rho_[i] * rho_[i] * ay_[i];
  if (physics_.solver == PressureSolver::kIisph) return pr_[i];
  const float r = rho_[i] / physics_.rest_density;
  const float r2 = r * r, r4 = r2 * r2;
  return std::max(0.0f, tait_b_ * (r4 * r2 * r - 1.0f));
}

core::ParticleView2D Solver::view() const {
  return {n_, x_.data(), y_.data(), rgba_.data(), scene_.spacing, vx_.data(), vy_.data()};
}

core::SolidsView2D Solver::solids() const { return {scene_.container, obstacle_polys_}; }

std::uint64_t Solver::state_hash() const {
  core::Hasher h;
  h.value(n_);
  h.value(time_);
  h.span(x());
  h.span(y());
  h.span(vx());
  h.span(vy());
  h.span(rgba());
  h.span(id());
  return h.digest();
}

std::size_t Solver::bytes_per_particle() const {
  // x y vx vy ax ay rho pr [fy: DFSPH; r d Kd a_d(2) diag ∇W_b(2) T_b(3): IISPH] (float) +
  // rgba id scratch (u32) + the grid's permutation.
  const PressureSolver solver = physics_.solver;
  const std::size_t floats =
      solver == PressureSolver::kDfsph ? 9 : solver == PressureSolver::kIisph ? 19 : 8;
  std::size_t lists = 0;  // DFSPH neighbour lists: cap entries, count, Σ boundary ∇W
  if (nbs_.cap > 0)
    lists = (nbs_.cap + 8) * 3 * sizeof(float) + sizeof(std::uint32_t) + 2 * sizeof(float);
  // IISPH neighbour table: the allocated entries (j, ∇W) per particle, each slice's begin and
  // width.
  if (solver == PressureSolver::kIisph && n_ > 0)
    lists = (table_.j.size() * 3 * sizeof(float) + table_.begin.size() * 2 * sizeof(std::uint32_t) +
             n_ - 1) / n_ + CoarseLevel::kBytesPerParticle;  // and the coarse level's cell index
  // The implicit viscosity's arrays once it has run: Δ, r, d, A d (2 each), M⁻¹ (3), and the
  // wall tensor where IISPH does not hold it already.
  std::size_t viscosity = 0;
  if (!vdx_.empty()) viscosity = (11 + (solver == PressureSolver::kIisph ? 0 : 3)) * sizeof(float);
  return floats * sizeof(float) + 3 * sizeof(std::uint32_t) + core::UniformGrid::bytes_per_point() +
         lists + viscosity;
}

}  // namespace flowsculpt::sph2d
