// IISPH: implicit incompressible SPH (Ihmsen, Cornelis, Solenthaler, Horvath, Teschner 2014,
// "Implicit Incompressible SPH", IEEE TVCG 20(3)), in the compact form of the SPH tutorial of
// Koschier, Bender, Solenthaler and Teschner (Eurographics 2019 / 2022, §4.3): the pressure
// Poisson equation  Δt² ∇·(∇p/ρ) = ρ* − ρ0  discretized with the SPH divergence of the SPH
// pressure acceleration, solved by relaxed Jacobi with p ≥ 0 (a linear complementarity
// problem: a particle with p > 0 ends the step at ρ0, compressed or expanded; one with p = 0,
// at the free surface or in spray, may stay expanded).
//
// One neighbour table per step, built by the only grid scan (density, the diagonal's terms,
// the boundary sums), read by the force pass, the source pass and both passes of every
// iteration. Boundary particles are resting neighbours of fluid mass whose pressure mirrors
// the fluid particle's (Akinci et al. 2012 with ψ = m), as in the other solvers.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/simd.hpp"
#include "sph2d/neighbours.hpp"
#include "sph2d/solver.hpp"

namespace flowsculpt::sph2d {

/// Everything the IISPH passes read and write; plain pointers into the solver's arrays.
struct IisphCtx {
  // positions, velocities, densities (the step's), pressure p and q = p/ρ²
  const float *x, *y;
  float *vx, *vy, *rho, *p, *q;
  float *p_next, *q_next, *source, *aii;
  float *ax, *ay;  // non-pressure acceleration, then the pressure acceleration
  float *gbx, *gby, *wxx, *wxy, *wyy;
  const float *bx, *by;
  const core::UniformGrid *grid, *bgrid;
  NeighbourTable* table;
  float support2, sigma, mass, rho0, den_min;
  SplineGrad grad{1.0f, 1.0f};
  float visc_k, wall_visc_k, eps2, gx, gy;
  float dt, omega;
};

namespace {

constexpr std::uint32_t kBlock = 128;  // particles per parallel work item (as in solver.cpp)
constexpr std::uint32_t kLocalSlots = 64;  // per particle in a block's scratch list

template <class F>
void for_blocks(std::uint32_t n, F&& f) {
  const std::int64_t blocks = (std::int64_t(n) + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < blocks; ++b) {
    const std::uint32_t lo = std::uint32_t(b) * kBlock;
    f(std::uint32_t(b), lo, std::min(n, lo + kBlock));
  }
}

namespace simd = core::simd;

/// A block's neighbours before they are copied into the table (one per thread, reused).
struct LocalList {
  std::vector<std::uint32_t> j;
  std::vector<float> gx, gy;
  std::uint32_t count[kBlock];
  LocalList() : j(kBlock * kLocalSlots + 8), gx(j.size()), gy(j.size()) {}
};
/// The calling thread's LocalList (constructed on the thread's first call).
LocalList& thread_local_list() {
  static thread_local LocalList list;
  return list;
}

/// The grid scan of particle i: ρ_i = Σ m W (fluid and boundary), the fluid neighbours with
/// ∇W_ij into `out` (at most kLocalSlots − 8; returns how many, or more than that on
/// overflow), Σ_b ∇W_ib, the wall-friction tensor, and the factor's denominator
/// m²(|Σ_j ∇W_ij + Σ_b ∇W_ib|² + Σ_j |∇W_ij|²) (−a_ii ρ_i²/Δt², Ihmsen et al. eq. 12 in
/// the tutorial's compact form).
template <int W>
FS_INLINE std::uint32_t scan_particle(const IisphCtx& c, RowCache& fluid_rows,
                                      RowCache& wall_rows, std::uint32_t i, std::uint32_t* out_j,
                                      float* out_gx, float* out_gy) {
  using V = simd::fv<W>;
  using M = simd::iv<W>;
  const float xi = c.x[i], yi = c.y[i];
  V w_sum{}, gx{}, gy{}, g2{}, bgx{}, bgy{}, txx{}, txy{}, tyy{};
  std::uint32_t listed = 0;
  const std::uint32_t room = kLocalSlots - 8;
  for_each_candidate<W>(fluid_rows.get(xi, yi), c.x, c.y, xi, yi, c.support2,
                        [&](const Candidates<W>& k) {
                          const V q = simd::sqrt(k.r2) * c.grad.inv_h;
                          w_sum += simd::keep(k.in, spline_shape(q));
                          const M used = k.in & (k.r2 > 0.0f);
                          const V gw = simd::keep(used, c.grad.over_r(k.r2));
                          const V gwx = gw * k.dx, gwy = gw * k.dy;
                          gx += gwx, gy += gwy, g2 += gw * gw * k.r2;
                          const std::uint32_t at = std::min(listed, room);
                          listed += append_lanes<W>(used, k.j0, gwx, gwy, out_j + at,
                                                    out_gx + at, out_gy + at);
                        });
  for_each_candidate<W>(wall_rows.get(xi, yi), c.bx, c.by, xi, yi, c.support2,
                        [&](const Candidates<W>& k) {
                          const V q = simd::sqrt(k.r2) * c.grad.inv_h;
                          w_sum += simd::keep(k.in, spline_shape(q));
                          const M used = k.in & (k.r2 > 0.0f);
                          const V gw = simd::keep(used, c.grad.over_r(k.r2));
                          bgx += gw * k.dx, bgy += gw * k.dy;
                          const V t = gw / (k.r2 + c.eps2);
                          txx += t * k.dx * k.dx, txy += t * k.dx * k.dy, tyy += t * k.dy * k.dy;
                        });
  const float rho = c.mass * c.sigma * simd::sum(w_sum);
  const float sbx = simd::sum(bgx), sby = simd::sum(bgy);
  const float sx = simd::sum(gx) + sbx, sy = simd::sum(gy) + sby;
  c.rho[i] = rho;
  c.aii[i] = c.mass * c.mass * (sx * sx + sy * sy + simd::sum(g2));
  c.gbx[i] = sbx, c.gby[i] = sby;
  c.wxx[i] = simd::sum(txx), c.wxy[i] = simd::sum(txy), c.wyy[i] = simd::sum(tyy);
  return listed;
}

/// Builds the table for particles [lo, hi): scans into the thread's scratch list, then claims
/// the block's range of the table. Returns false when the table is full (the caller grows it
/// and builds again). A particle keeps at most kLocalSlots − 8 neighbours: five times a rest
/// lattice's, a density no step can reach while the solve bounds compression at 1%.
template <int W>
FS_INLINE bool build_block(const IisphCtx& c, std::atomic<std::size_t>& claimed, LocalList& local,
                 std::uint32_t lo, std::uint32_t hi) {
  RowCache fluid_rows{c.grid}, wall_rows{c.bgrid};
  std::uint32_t total = 0;
  for (std::uint32_t i = lo; i < hi; ++i) {
    const std::uint32_t at = (i - lo) * kLocalSlots;
    const std::uint32_t n = scan_particle<W>(c, fluid_rows, wall_rows, i, local.j.data() + at,
                                             local.gx.data() + at, local.gy.data() + at);
    local.count[i - lo] = std::min(n, kLocalSlots - 8);
    total += local.count[i - lo];
  }
  NeighbourTable& t = *c.table;
  const std::size_t start = claimed.fetch_add(total, std::memory_order_relaxed);
  if (start + total > t.j.size()) return false;
  std::size_t at = start;
  for (std::uint32_t i = lo; i < hi; ++i) {
    const std::uint32_t n = local.count[i - lo], from = (i - lo) * kLocalSlots;
    std::memcpy(t.j.data() + at, local.j.data() + from, n * sizeof(std::uint32_t));
    std::memcpy(t.gx.data() + at, local.gx.data() + from, n * sizeof(float));
    std::memcpy(t.gy.data() + at, local.gy.data() + from, n * sizeof(float));
    t.begin[i] = std::uint32_t(at);
    t.count[i] = n;
    at += n;
  }
  return true;
}

/// Viscosity (Morris 1997 form, as in solver.cpp), wall friction against the resting boundary
/// and gravity: a_i = 2(d+2)ν Σ_j m/ρ_j (v_ij·x_ij)/(r² + ε²) ∇W_ij + friction + g.
FS_INLINE void forces_particle(const IisphCtx& c, std::uint32_t i) {
  const NeighbourTable& t = *c.table;
  const float xi = c.x[i], yi = c.y[i], vxi = c.vx[i], vyi = c.vy[i];
  const std::uint32_t b = t.begin[i], n = t.count[i];
  float ax = 0.0f, ay = 0.0f;
  for (std::uint32_t k = b; k < b + n; ++k) {
    const std::uint32_t j = t.j[k];
    const float dx = xi - c.x[j], dy = yi - c.y[j];
    const float vdotr = (vxi - c.vx[j]) * dx + (vyi - c.vy[j]) * dy;
    const float f = c.visc_k / c.rho[j] * vdotr / (dx * dx + dy * dy + c.eps2);
    ax += f * t.gx[k];
    ay += f * t.gy[k];
  }
  // No-slip walls: Σ_b (dW/dr)/r (v_i·x_ib) x_ib/(r² + ε²) = T v_i with the stored tensor T.
  const float wk = c.wall_visc_k / c.rho[i];
  ax += wk * (c.wxx[i] * vxi + c.wxy[i] * vyi);
  ay += wk * (c.wxy[i] * vxi + c.wyy[i] * vyi);
  c.ax[i] = ax + c.gx;
  c.ay[i] = ay + c.gy;
}

/// The source s_i = ρ0 − ρ*_i with ρ*_i = ρ_i + Δt Σ_j m (v*_i − v*_j)·∇W_ij + Δt m v*_i·Σ_b
/// ∇W_ib (the density the intermediate velocity would give), the diagonal a_ii, and the warm
/// start p_i ← w p_i^last.
FS_INLINE void source_particle(const IisphCtx& c, std::uint32_t i, float warm) {
  const NeighbourTable& t = *c.table;
  const float vxi = c.vx[i], vyi = c.vy[i];
  const std::uint32_t b = t.begin[i], n = t.count[i];
  float div = vxi * c.gbx[i] + vyi * c.gby[i];
  for (std::uint32_t k = b; k < b + n; ++k) {
    const std::uint32_t j = t.j[k];
    div += (vxi - c.vx[j]) * t.gx[k] + (vyi - c.vy[j]) * t.gy[k];
  }
  const float rho = c.rho[i];
  c.source[i] = c.rho0 - rho - c.dt * c.mass * div;
  const float den = c.aii[i];
  const bool alone = den < c.den_min;  // nearly alone: no pressure rather than a huge one
  c.aii[i] = alone ? 0.0f : -c.dt * c.dt * den / (rho * rho);
  const float p = alone ? 0.0f : warm * c.p[i];
  c.p[i] = p;
  c.q[i] = p / (rho * rho);
}

/// Pressure acceleration a_i = −Σ_j m (q_i + q_j) ∇W_ij − m q_i Σ_b ∇W_ib (q = p/ρ²).
FS_INLINE void pressure_accel_particle(const IisphCtx& c, std::uint32_t i) {
  const NeighbourTable& t = *c.table;
  const float qi = c.q[i];
  const std::uint32_t b = t.begin[i], n = t.count[i];
  float ax = qi * c.gbx[i], ay = qi * c.gby[i];
  for (std::uint32_t k = b; k < b + n; ++k) {
    const float qq = qi + c.q[t.j[k]];
    ax += qq * t.gx[k];
    ay += qq * t.gy[k];
  }
  c.ax[i] = -c.mass * ax;
  c.ay[i] = -c.mass * ay;
}

/// (A p)_i = Δt² m [Σ_j (a_i − a_j)·∇W_ij + a_i·Σ_b ∇W_ib], the residual r_i = (A p)_i − s_i
/// (the density error the current pressure leaves), and the next iterate
/// p_i ← max(0, p_i − ω r_i / a_ii). Returns the error counted for convergence: |r_i| where
/// p_i > 0 (confined: compression and expansion), max(r_i, 0) where p_i = 0 (free).
FS_INLINE float jacobi_particle(const IisphCtx& c, std::uint32_t i, float& compression) {
  const NeighbourTable& t = *c.table;
  const float axi = c.ax[i], ayi = c.ay[i];
  const std::uint32_t b = t.begin[i], n = t.count[i];
  float div = axi * c.gbx[i] + ayi * c.gby[i];
  for (std::uint32_t k = b; k < b + n; ++k) {
    const std::uint32_t j = t.j[k];
    div += (axi - c.ax[j]) * t.gx[k] + (ayi - c.ay[j]) * t.gy[k];
  }
  const float r = c.dt * c.dt * c.mass * div - c.source[i];
  const float p = c.p[i], a = c.aii[i];
  const float next = a < 0.0f ? std::max(0.0f, p - c.omega * r / a) : 0.0f;
  const float rho = c.rho[i];
  c.p_next[i] = next;
  c.q_next[i] = next / (rho * rho);
  compression = a < 0.0f ? r : 0.0f;
  if (a >= 0.0f) return 0.0f;  // alone: no pressure, no error counted
  return p > 0.0f ? (getenv("T_ABS") ? std::abs(r) : r) : std::max(r, 0.0f);
}

__attribute__((target_clones("avx2", "default")))
bool build_block_simd(const IisphCtx& c, std::atomic<std::size_t>& claimed, LocalList& local,
                      std::uint32_t lo, std::uint32_t hi) {
  return build_block<8>(c, claimed, local, lo, hi);
}
bool build_block_scalar(const IisphCtx& c, std::atomic<std::size_t>& claimed, LocalList& local,
                        std::uint32_t lo, std::uint32_t hi) {
  return build_block<1>(c, claimed, local, lo, hi);
}

}  // namespace

static float envf(const char* n, float d) { const char* v = getenv(n); return v ? float(atof(v)) : d; }
IisphCtx Solver::iisph_ctx(float dt) {
  static bool once = [this]{ options_.iisph_density_tolerance = envf("T_TOL", options_.iisph_density_tolerance); options_.iisph_peak_tolerance = envf("T_PEAK", options_.iisph_peak_tolerance); options_.iisph_omega = envf("T_OMEGA", options_.iisph_omega); options_.iisph_warm_start = envf("T_WARM", options_.iisph_warm_start); options_.iisph_cfl = envf("T_CFL", options_.iisph_cfl); return true;}();
  (void)once;
  IisphCtx c{};
  c.x = x_.data(), c.y = y_.data(), c.vx = vx_.data(), c.vy = vy_.data();
  c.rho = rho_.data(), c.p = pr_.data(), c.q = q_.data();
  c.p_next = p_next_.data(), c.q_next = q_next_.data();
  c.source = source_.data(), c.aii = aii_.data(), c.ax = ax_.data(), c.ay = ay_.data();
  c.gbx = gbx_.data(), c.gby = gby_.data();
  c.wxx = wxx_.data(), c.wxy = wxy_.data(), c.wyy = wyy_.data();
  c.bx = bx_.data(), c.by = by_.data();
  c.grid = &grid_, c.bgrid = &bgrid_;
  c.table = &table_;
  c.support2 = kernel_.support() * kernel_.support();
  c.sigma = kernel_.sigma, c.mass = mass_, c.rho0 = physics_.rest_density, c.den_min = den_min_;
  c.grad = kernel_.grad();
  // Laminar viscosity with the artificial part from the scene's velocity scale (solver.cpp).
  const float nu = physics_.viscosity + physics_.artificial_viscosity * kernel_.h * c_ / 8.0f;
  c.visc_k = 8.0f * nu * mass_;
  c.wall_visc_k = physics_.wall_friction * c.visc_k;
  c.eps2 = 0.01f * kernel_.h * kernel_.h;
  c.gx = physics_.gravity.x, c.gy = physics_.gravity.y;
  c.dt = dt, c.omega = options_.iisph_omega;
  return c;
}

void Solver::build_neighbours() {
  const std::size_t cap = n_ + 8;
  for (auto* v : {&q_, &p_next_, &q_next_, &source_, &aii_, &gbx_, &gby_, &wxx_, &wxy_, &wyy_})
    if (v->size() < cap) v->assign(cap, 0.0f);
  table_.begin.resize(n_);
  table_.count.resize(n_);
  if (table_.j.empty()) {
    // A first guess: the neighbours of a rest lattice within the support (π (2h/dx)²) + 25%.
    const float r = kernel_.support() / scene_.spacing;
    const std::size_t guess = std::size_t(1.25f * 3.14159265f * r * r) * n_ + 64;
    table_.j.resize(guess), table_.gx.resize(guess), table_.gy.resize(guess);
  }
  const IisphCtx c = iisph_ctx(0.0f);
  const bool use_simd = options_.path == KernelPath::kSimd;
  for (;;) {
    std::atomic<std::size_t> claimed{0};
    std::atomic<bool> ok{true};
    for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
      LocalList& local = thread_local_list();
      const bool fits = use_simd ? build_block_simd(c, claimed, local, lo, hi)
                                 : build_block_scalar(c, claimed, local, lo, hi);
      if (!fits) ok.store(false, std::memory_order_relaxed);
    });
    const std::size_t need = claimed.load();
    if (ok.load()) {
      table_.used = need;
      return;
    }
    // Full (the fluid was compressed or its neighbourhoods grew): room for 25% more, again.
    const std::size_t grow = need + need / 4 + 64;
    table_.j.resize(grow), table_.gx.resize(grow), table_.gy.resize(grow);
  }
}

void Solver::iisph_forces() {
  const IisphCtx c = iisph_ctx(0.0f);
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    for (std::uint32_t i = lo; i < hi; ++i) forces_particle(c, i);
  });
  if (!forces_.empty()) {
    const ForceContext fc{n_,         &grid_,      mass_,       x_.data(), y_.data(),
                          vx_.data(), vy_.data(), rho_.data(), id_.data(), ax_.data(),
                          ay_.data(), time_};
    for (auto& [handle, f] : forces_) f(fc);
  }
  const std::uint32_t blocks = (n_ + kBlock - 1) / kBlock;
  block_max_.assign(blocks, 0.0f);
  for_blocks(n_, [&](std::uint32_t b, std::uint32_t lo, std::uint32_t hi) {
    float m = 0.0f;
    for (std::uint32_t i = lo; i < hi; ++i) m = std::max(m, ax_[i] * ax_[i] + ay_[i] * ay_[i]);
    block_max_[b] = m;
  });
  float m = 0.0f;
  for (float v : block_max_) m = std::max(m, v);  // block order: deterministic
  max_accel_ = std::sqrt(m);
}

int Solver::iisph_solve(float dt) {
  IisphCtx c = iisph_ctx(dt);
  const float warm = options_.iisph_warm_start;
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    for (std::uint32_t i = lo; i < hi; ++i) source_particle(c, i, warm);
  });
  const std::uint32_t blocks = (n_ + kBlock - 1) / kBlock;
  block_max_.assign(blocks, 0.0f);
  block_peak_.assign(blocks, 0.0f);
  const double limit = double(options_.iisph_density_tolerance) * physics_.rest_density * n_;
  const float peak_limit = options_.iisph_peak_tolerance * physics_.rest_density;
  int updates = 0;
  for (;;) {
    for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
      for (std::uint32_t i = lo; i < hi; ++i) pressure_accel_particle(c, i);
    });
    for_blocks(n_, [&](std::uint32_t b, std::uint32_t lo, std::uint32_t hi) {
      float total = 0.0f, peak = 0.0f;
      for (std::uint32_t i = lo; i < hi; ++i) {
        float compression;
        total += jacobi_particle(c, i, compression);
        peak = std::max(peak, compression);
      }
      block_max_[b] = total;
      block_peak_[b] = peak;
    });
    double total = 0.0;
    float peak = 0.0f;
    for (std::uint32_t b = 0; b < blocks; ++b) {  // block order: deterministic
      total += block_max_[b];
      peak = std::max(peak, block_peak_[b]);
    }
    if ((updates >= options_.iisph_min_iterations && total <= limit && peak <= peak_limit) ||
        updates >= options_.iisph_max_iterations)
      break;
    // Not converged: the next iterate becomes the pressure (the acceleration in ax/ay then
    // belongs to the old one and is recomputed at the top of the loop).
    p_next_.swap(pr_), q_next_.swap(q_);
    c.p = pr_.data(), c.q = q_.data(), c.p_next = p_next_.data(), c.q_next = q_next_.data();
    ++updates;
  }
  return updates;
}

// IISPH step. On entry nothing is assumed but positions and velocities (and the last step's
// pressure, for the warm start):
//   1. sort by cell; one grid scan builds the neighbour table, ρ, the boundary sums and the
//      diagonal's terms
//   2. non-pressure forces (viscosity, wall friction, gravity, hooks) from the table; dt from
//      v_max and a_max; v* = v + dt a
//   3. the pressure solve: source, warm start, Jacobi until the mean density error ≤
//      tolerance and no particle is compressed more than the peak tolerance
//   4. v = v* + dt a_p; x ← x + dt v (with the same collision guard as the other solvers)
double Solver::step_iisph(double max_dt) {
  const double t0 = omp_get_wtime();
  sort_particles();
  const double t1 = omp_get_wtime();
  build_neighbours();
  const double t2 = omp_get_wtime();
  iisph_forces();
  const double dt = choose_dt(max_dt);
  const float fdt = float(dt);
  const float keep = damping_tau_ > 0 ? 1.0f / (1.0f + fdt / damping_tau_) : 1.0f;
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    for (std::uint32_t i = lo; i < hi; ++i) {
      vx_[i] = (vx_[i] + fdt * ax_[i]) * keep;
      vy_[i] = (vy_[i] + fdt * ay_[i]) * keep;
    }
  });
  const double t3 = omp_get_wtime();
  iterations_.density += iisph_solve(fdt);
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    for (std::uint32_t i = lo; i < hi; ++i) {
      vx_[i] += fdt * ax_[i];
      vy_[i] += fdt * ay_[i];
    }
  });
  const double t4 = omp_get_wtime();
  integrate(fdt, false);
  const double t5 = omp_get_wtime();
  times_.sort += t1 - t0;
  times_.density += t2 - t1;
  times_.forces += t3 - t2;
  times_.pressure += t4 - t3;
  times_.integrate += t5 - t4;
  time_ += dt;
  ++steps_;
  return dt;
}

}  // namespace flowsculpt::sph2d
