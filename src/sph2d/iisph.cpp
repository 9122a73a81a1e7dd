// IISPH: implicit incompressible SPH (Ihmsen, Cornelis, Solenthaler, Horvath, Teschner 2014,
// "Implicit Incompressible SPH", IEEE TVCG 20(3)), in the compact form of the SPH tutorial of
// Koschier, Bender, Solenthaler and Teschner (Eurographics 2019 / 2022, §4.3): the pressure
// Poisson equation  Δt² ∇·(∇p/ρ) = ρ* − ρ0  discretized with the SPH divergence of the SPH
// pressure acceleration. Unlike the paper's relaxed Jacobi with p ≥ 0, the system is solved by
// conjugate gradients (it is symmetric: see iisph_solve) with a two-level preconditioner (the
// diagonal plus a coarse grid, sph2d/coarse.hpp) and the free surface as p = 0: confined fluid
// ends the step at ρ0, compressed or expanded, while surface and spray particles stay free
// (docs/performance.md: why, and what was tried).
//
// One neighbour table per step, built by the only grid scan (density, the diagonal's terms,
// the boundary sums), read by the force pass, the implicit viscosity solve (viscosity.cpp),
// the source pass and both passes of every iteration. Boundary particles are resting neighbours of fluid mass whose pressure mirrors
// the fluid particle's (Akinci et al. 2012 with ψ = m), as in the other solvers.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>

#include "core/parallel.hpp"
#include "core/simd.hpp"
#include "sph2d/neighbours.hpp"
#include "sph2d/solver.hpp"
#include "sph2d/blocks.hpp"

namespace flowsculpt::sph2d {

/// Everything the IISPH passes read and write; plain pointers into the solver's arrays.
struct IisphCtx {
  // positions, velocities, densities (the step's), pressure p and q = p/ρ²
  const float *x, *y;
  float *vx, *vy, *rho, *p;
  float *res, *dir, *kdir, *adx, *ady, *diag;  // the solve's vectors (see iisph_solve)
  float *ax, *ay;  // non-pressure acceleration, then the pressure acceleration
  float *gbx, *gby, *wxx, *wxy, *wyy;
  const float *bx, *by;
  const core::UniformGrid *grid, *bgrid;
  NeighbourTable* table;
  std::uint32_t n;  // particles
  float support2, sigma, mass, rho0, den_min;
  SplineGrad grad{1.0f, 1.0f};
  float visc_k, wall_visc_k, eps2, gx, gy;
  float dt, c0;  // c0 = m/ρ0²
  float warm, free_deficit;
};

namespace {

constexpr std::uint32_t kLocalSlots = 64;  // per particle in a block's scratch list
constexpr std::uint32_t kSlice = kTableSlice;
static_assert(kBlock % kSlice == 0, "blocks hold whole slices");


namespace simd = core::simd;

/// A block's neighbours before they are copied into the table (one per thread, reused).
struct LocalList {
  std::vector<std::uint32_t> j;
  std::vector<float> gx, gy;
  std::uint32_t count[kBlock];
  std::uint32_t width[kBlock / kSlice];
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
  // Adds the kernel of the lanes in range to w_sum; their ∇W/r (0 at r = 0) and which lanes
  // count (in range, not the particle itself).
  auto kernel = [&](const Candidates<W>& k, M& used) {
    w_sum += simd::keep(k.in, spline_shape(simd::sqrt(k.r2) * c.grad.inv_h));
    used = k.in & (k.r2 > 0.0f);
    return simd::keep(used, c.grad.over_r(k.r2));
  };
  for_each_candidate<W>(fluid_rows.get(xi, yi), c.x, c.y, xi, yi, c.support2,
                        [&](const Candidates<W>& k) {
                          M used;
                          const V gw = kernel(k, used);
                          const V gwx = gw * k.dx, gwy = gw * k.dy;
                          gx += gwx, gy += gwy, g2 += gw * gw * k.r2;
                          const std::uint32_t at = std::min(listed, room);
                          listed += append_lanes<W>(used, k.j0, gwx, gwy, out_j + at,
                                                    out_gx + at, out_gy + at);
                        });
  for_each_candidate<W>(wall_rows.get(xi, yi), c.bx, c.by, xi, yi, c.support2,
                        [&](const Candidates<W>& k) {
                          M used;
                          const V gw = kernel(k, used);
                          bgx += gw * k.dx, bgy += gw * k.dy;
                          const V t = gw / (k.r2 + c.eps2);
                          txx += t * k.dx * k.dx, txy += t * k.dx * k.dy, tyy += t * k.dy * k.dy;
                        });
  const float rho = c.mass * c.sigma * simd::sum(w_sum);
  const float sbx = simd::sum(bgx), sby = simd::sum(bgy);
  const float sx = simd::sum(gx) + sbx, sy = simd::sum(gy) + sby;
  c.rho[i] = rho;
  c.diag[i] = c.mass * c.mass * (sx * sx + sy * sy + simd::sum(g2));
  c.gbx[i] = sbx, c.gby[i] = sby;
  c.wxx[i] = simd::sum(txx), c.wxy[i] = simd::sum(txy), c.wyy[i] = simd::sum(tyy);
  return listed;
}

/// Builds the table for particles [lo, hi): scans into the thread's scratch list, then claims
/// the block's range of the table and writes its slices. Returns false when the table is full
/// (the caller grows it and builds again). A particle keeps at most kLocalSlots − 8
/// neighbours: five times a rest lattice's, a density no step can reach while the solve bounds
/// compression at 1%.
template <int W>
FS_INLINE bool build_block(const IisphCtx& c, std::atomic<std::size_t>& claimed, LocalList& local,
                           std::uint32_t lo, std::uint32_t hi) {
  RowCache fluid_rows{c.grid}, wall_rows{c.bgrid};
  for (std::uint32_t i = lo; i < hi; ++i) {
    const std::uint32_t at = (i - lo) * kLocalSlots;
    const std::uint32_t n = scan_particle<W>(c, fluid_rows, wall_rows, i, local.j.data() + at,
                                             local.gx.data() + at, local.gy.data() + at);
    local.count[i - lo] = std::min(n, kLocalSlots - 8);
  }
  const std::uint32_t slices = (hi - lo + kSlice - 1) / kSlice;
  std::size_t total = 0;
  for (std::uint32_t s = 0; s < slices; ++s) {
    std::uint32_t w = 0;
    for (std::uint32_t l = s * kSlice; l < std::min(hi - lo, (s + 1) * kSlice); ++l)
      w = std::max(w, local.count[l]);
    local.width[s] = w;
    total += std::size_t(w) * kSlice;
  }
  NeighbourTable& t = *c.table;
  const std::size_t start = claimed.fetch_add(total, std::memory_order_relaxed);
  if (start + total > t.j.size()) return false;
  std::size_t at = start;
  for (std::uint32_t s = 0; s < slices; ++s) {
    const std::uint32_t w = local.width[s], first = lo + s * kSlice;
    t.begin[first / kSlice] = std::uint32_t(at);
    t.width[first / kSlice] = w;
    for (std::uint32_t l = 0; l < kSlice; ++l) {
      const std::uint32_t i = first + l;
      const std::uint32_t n = i < hi ? local.count[i - lo] : 0, from = (i - lo) * kLocalSlots;
      for (std::uint32_t k = 0; k < w; ++k) {
        const std::size_t e = at + std::size_t(k) * kSlice + l;
        const bool listed = k < n;
        t.j[e] = listed ? local.j[from + k] : first;
        t.gx[e] = listed ? local.gx[from + k] : 0.0f;
        t.gy[e] = listed ? local.gy[from + k] : 0.0f;
      }
    }
    at += std::size_t(w) * kSlice;
  }
  return true;
}

using simd::gather;
using simd::load;

/// The walk over the lists of lanes [l0, l0 + W) of slice s, one entry of all W lists at a
/// time: f(j, gx, gy) with ∇W_ij = (gx, gy), zero where a lane's list has ended (its j is then
/// the slice's first particle, a valid index), so every term must carry a factor of gx or gy.
template <int W, class F>
FS_INLINE void for_each_entry(const NeighbourTable& t, std::uint32_t s, std::uint32_t l0, F&& f) {
  const std::size_t b = std::size_t(t.begin[s]) + l0;
  const std::uint32_t w = t.width[s];
  for (std::uint32_t k = 0; k < w; ++k) {
    const std::size_t e = b + std::size_t(k) * kSlice;
    simd::iv<W> j;
    std::memcpy(&j, t.j.data() + e, sizeof j);
    f(j, load<W>(t.gx.data() + e), load<W>(t.gy.data() + e));
  }
}

/// Stores the lanes of v that are particles (< n) at out + i.
template <int W>
FS_INLINE void put(float* out, std::uint32_t i, simd::fv<W> v, std::uint32_t n) {
  if constexpr (W == 1) {
    out[i] = v;
  } else if (i + W <= n) {
    simd::store<W>(out + i, v);
  } else {
    for (std::uint32_t l = 0; i + l < n; ++l) out[i + l] = v[l];
  }
}

// The passes below run on lanes [l0, l0 + W) of slice s, particles i = 8s + l0 + lane.

/// Viscosity (Morris 1997 form, as in solver.cpp), wall friction against the resting boundary
/// and gravity: a_i = 2(d+2)ν Σ_j m/ρ_j (v_ij·x_ij)/(r² + ε²) ∇W_ij + friction + g.
template <int W>
FS_INLINE void forces_lanes(const IisphCtx& c, std::uint32_t s, std::uint32_t l0) {
  using V = simd::fv<W>;
  const std::uint32_t i = s * kSlice + l0;
  const V xi = load<W>(c.x + i), yi = load<W>(c.y + i);
  const V vxi = load<W>(c.vx + i), vyi = load<W>(c.vy + i);
  V ax{}, ay{};
  for_each_entry<W>(*c.table, s, l0, [&](simd::iv<W> j, V gx, V gy) {
    const V dx = xi - gather<W>(c.x, j), dy = yi - gather<W>(c.y, j);
    const V vdotr = (vxi - gather<W>(c.vx, j)) * dx + (vyi - gather<W>(c.vy, j)) * dy;
    const V f = c.visc_k / gather<W>(c.rho, j) * vdotr / (dx * dx + dy * dy + c.eps2);
    ax += f * gx;
    ay += f * gy;
  });
  // No-slip walls: Σ_b (dW/dr)/r (v_i·x_ib) x_ib/(r² + ε²) = T v_i with the stored tensor T.
  const V wk = c.wall_visc_k / load<W>(c.rho + i);
  const V txx = load<W>(c.wxx + i), txy = load<W>(c.wxy + i), tyy = load<W>(c.wyy + i);
  put<W>(c.ax, i, ax + wk * (txx * vxi + txy * vyi) + c.gx, c.n);
  put<W>(c.ay, i, ay + wk * (txy * vxi + tyy * vyi) + c.gy, c.n);
}

/// The right-hand side b_i = ρ*_i − ρ0, with ρ*_i = ρ_i + Δt Σ_j m (v*_i − v*_j)·∇W_ij +
/// Δt m v*_i·Σ_b ∇W_ib the density the intermediate velocity would give; the diagonal of K and
/// whether particle i is an unknown; the warm start p_i ← w max(p_i^last, 0) (0 for a free
/// particle).
/// Free (p = 0, Dirichlet): particles at the free surface, whose summed density lacks more than
/// `free_deficit` of ρ0 (a top-row particle of a rest lattice lacks 16%), and particles nearly
/// alone.
template <int W>
FS_INLINE void source_lanes(const IisphCtx& c, std::uint32_t s, std::uint32_t l0) {
  using V = simd::fv<W>;
  const std::uint32_t i = s * kSlice + l0;
  const V vxi = load<W>(c.vx + i), vyi = load<W>(c.vy + i);
  V div{};
  for_each_entry<W>(*c.table, s, l0, [&](simd::iv<W> j, V gx, V gy) {
    div += (vxi - gather<W>(c.vx, j)) * gx + (vyi - gather<W>(c.vy, j)) * gy;
  });
  const V rho = load<W>(c.rho + i), den = load<W>(c.diag + i);
  const V flux = vxi * load<W>(c.gbx + i) + vyi * load<W>(c.gby + i) + div;
  put<W>(c.res, i, rho + c.dt * c.mass * flux - c.rho0, c.n);  // b_i until r replaces it
  const auto unknown = (den >= c.den_min) & (rho >= (1.0f - c.free_deficit) * c.rho0);
  const V zero{};
  put<W>(c.diag, i, unknown ? c.dt * c.dt * c.c0 / c.mass * den : zero, c.n);
  // Tension is not carried over: starting from the last negative pressures, the solve pulls
  // the front's thin layers together and needs half again as many iterations (measured).
  put<W>(c.p, i, unknown ? c.warm * simd::max(load<W>(c.p + i), zero) : zero, c.n);
}

/// The pressure acceleration of a field f (the pressure, or a search direction):
/// a_i = −(m/ρ0²) [Σ_j (f_i + f_j) ∇W_ij + f_i Σ_b ∇W_ib] into (out_x, out_y).
template <int W>
FS_INLINE void gradient_lanes(const IisphCtx& c, const float* f, float* out_x, float* out_y,
                              std::uint32_t s, std::uint32_t l0) {
  using V = simd::fv<W>;
  const std::uint32_t i = s * kSlice + l0;
  const V fi = load<W>(f + i);
  V ax{}, ay{};
  for_each_entry<W>(*c.table, s, l0, [&](simd::iv<W> j, V gx, V gy) {
    const V ff = fi + gather<W>(f, j);
    ax += ff * gx;
    ay += ff * gy;
  });
  put<W>(out_x, i, -c.c0 * (fi * load<W>(c.gbx + i) + ax), c.n);
  put<W>(out_y, i, -c.c0 * (fi * load<W>(c.gby + i) + ay), c.n);
}

/// (K f)_i = −Δt² m [Σ_j (a_i − a_j)·∇W_ij + a_i·Σ_b ∇W_ib] for the acceleration a of f: the
/// density change that pressure f brings about, with the sign that makes K positive (for
/// unknowns; 0 for free particles).
template <int W>
FS_INLINE void divergence_lanes(const IisphCtx& c, const float* ax, const float* ay,
                                std::uint32_t s, std::uint32_t l0) {
  using V = simd::fv<W>;
  const std::uint32_t i = s * kSlice + l0;
  const V axi = load<W>(ax + i), ayi = load<W>(ay + i);
  V div{};
  for_each_entry<W>(*c.table, s, l0, [&](simd::iv<W> j, V gx, V gy) {
    div += (axi - gather<W>(ax, j)) * gx + (ayi - gather<W>(ay, j)) * gy;
  });
  const V k = -c.dt * c.dt * c.mass * (axi * load<W>(c.gbx + i) + ayi * load<W>(c.gby + i) + div);
  const V zero{};
  put<W>(c.kdir, i, load<W>(c.diag + i) != zero ? k : zero, c.n);
}

/// The passes of a step over particles [lo, hi), for one lane width: instantiated as the SIMD
/// path (W = 8, compiled for AVX2 and baseline) and the scalar reference (W = 1). Both sum
/// each particle's list in the same order.
enum class Pass { kForces, kSource, kGradientP, kGradientD, kDivergenceP, kDivergenceD };
template <int W>
FS_INLINE void run_pass(const IisphCtx& c, Pass pass, std::uint32_t lo, std::uint32_t hi) {
  for (std::uint32_t s = lo / kSlice; s * kSlice < hi; ++s)
    for (std::uint32_t l0 = 0; l0 < kSlice && s * kSlice + l0 < hi; l0 += W) switch (pass) {
        case Pass::kForces: forces_lanes<W>(c, s, l0); break;
        case Pass::kSource: source_lanes<W>(c, s, l0); break;
        case Pass::kGradientP: gradient_lanes<W>(c, c.p, c.ax, c.ay, s, l0); break;
        case Pass::kGradientD: gradient_lanes<W>(c, c.dir, c.adx, c.ady, s, l0); break;
        case Pass::kDivergenceP: divergence_lanes<W>(c, c.ax, c.ay, s, l0); break;
        case Pass::kDivergenceD: divergence_lanes<W>(c, c.adx, c.ady, s, l0); break;
      }
}
__attribute__((target_clones("avx2", "default")))
void run_pass_simd(const IisphCtx& c, Pass pass, std::uint32_t lo, std::uint32_t hi) {
  run_pass<8>(c, pass, lo, hi);
}
void run_pass_scalar(const IisphCtx& c, Pass pass, std::uint32_t lo, std::uint32_t hi) {
  run_pass<1>(c, pass, lo, hi);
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

IisphCtx Solver::iisph_ctx(float dt) {
  IisphCtx c{};
  c.x = x_.data(), c.y = y_.data(), c.vx = vx_.data(), c.vy = vy_.data();
  c.rho = rho_.data(), c.p = pr_.data();
  c.res = res_.data(), c.dir = dir_.data(), c.kdir = kdir_.data();
  c.adx = adx_.data(), c.ady = ady_.data(), c.diag = diag_.data();
  c.ax = ax_.data(), c.ay = ay_.data();
  c.gbx = gbx_.data(), c.gby = gby_.data();
  c.wxx = wxx_.data(), c.wxy = wxy_.data(), c.wyy = wyy_.data();
  c.bx = bx_.data(), c.by = by_.data();
  c.grid = &grid_, c.bgrid = &bgrid_;
  c.table = &table_;
  c.n = n_;
  c.support2 = kernel_.support() * kernel_.support();
  c.sigma = kernel_.sigma, c.mass = mass_, c.rho0 = physics_.rest_density, c.den_min = den_min_;
  c.grad = kernel_.grad();
  // Laminar viscosity with the artificial part from the scene's velocity scale (solver.cpp);
  // 0 when the implicit solve (viscosity.cpp) takes it.
  const float nu = implicit_viscosity_ ? 0.0f : kinematic_viscosity();
  c.visc_k = 8.0f * nu * mass_;
  c.wall_visc_k = physics_.wall_friction * c.visc_k;
  c.eps2 = 0.01f * kernel_.h * kernel_.h;
  c.gx = physics_.gravity.x, c.gy = physics_.gravity.y;
  c.dt = dt, c.c0 = mass_ / (c.rho0 * c.rho0);
  c.warm = options_.iisph_warm_start, c.free_deficit = options_.iisph_free_deficit;
  return c;
}

void Solver::build_neighbours() {
  const std::size_t cap = n_ + 8;
  for (auto* v : {&res_, &dir_, &kdir_, &adx_, &ady_, &diag_, &gbx_, &gby_, &wxx_, &wxy_, &wyy_})
    if (v->size() < cap) v->assign(cap, 0.0f);
  const std::uint32_t slices = (n_ + kSlice - 1) / kSlice;
  table_.begin.resize(slices);
  table_.width.resize(slices);
  if (table_.j.empty()) {
    // A first guess: the neighbours of a rest lattice within the support, π (2h/dx)² − 1.
    const float r = kernel_.support() / scene_.spacing;
    const std::size_t guess = std::size_t((3.14159265f * r * r - 1.0f) * float(n_)) + 64;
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
    // Full (the fluid was compressed or its neighbourhoods grew): room for 1/8 more, again.
    const std::size_t grow = need + need / 8 + 64;
    table_.j.resize(grow), table_.gx.resize(grow), table_.gy.resize(grow);
  }
}

void Solver::iisph_forces() {
  const IisphCtx c = iisph_ctx(0.0f);
  iisph_pass(c, int(Pass::kForces));
  finish_forces(ay_.data());
}

namespace {

/// r_i ← r_i − α (K d)_i for unknowns; the sums of |r| and the largest r.
FS_INLINE void update_residual(const IisphCtx& c, std::uint32_t i, float alpha, SolveSums& s) {
  if (c.diag[i] == 0.0f) {
    c.res[i] = 0.0f;
    return;
  }
  const float r = c.res[i] - alpha * c.kdir[i];
  c.res[i] = r;
  s.error += std::abs(r);
  s.compression = std::max(s.compression, r);
}

}  // namespace

// One pass of run_pass over all particles, in parallel.
void Solver::iisph_pass(const IisphCtx& c, int pass) {
  const bool use_simd = options_.path == KernelPath::kSimd;
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    use_simd ? run_pass_simd(c, Pass(pass), lo, hi) : run_pass_scalar(c, Pass(pass), lo, hi);
  });
}

// The pressure solve: K p = b over the unknowns (free particles keep p = 0), K = −A symmetric
// positive semi-definite (with ρ0 for ρ_i in the operator, the SPH divergence of the symmetric
// SPH gradient is its negative transpose, so K = Δt² m (m/ρ0²) GᵀG), by conjugate gradients
// with the two-level preconditioner M⁻¹ = D⁻¹ + P A_c⁻¹ Pᵀ (coarse.hpp), from the warm start.
// The residual r = b − K p is the density error ρ − ρ0 the current pressure leaves
// (compression > 0, expansion < 0): the solve stops when its mean magnitude is within
// tolerance and no particle is compressed more than the peak tolerance, then goes on (up to
// iisph_relative_iterations) while Σ|r| is above iisph_relative_tolerance of Σ|b|. Then one
// gradient pass gives the pressure acceleration a(p) in ax, ay. Returns the CG iterations
// (each two neighbour passes, three sweeps and a coarse solve).
int Solver::iisph_solve(float dt) {
  const IisphCtx c = iisph_ctx(dt);
  std::vector<SolveSums>& sums = solve_sums_;
  const bool use_simd = options_.path == KernelPath::kSimd;
  // b, diag, p0; r = b − K p0.
  iisph_pass(c, int(Pass::kSource));
  iisph_pass(c, int(Pass::kGradientP));
  iisph_pass(c, int(Pass::kDivergenceP));
  SolveSums now = sum_blocks(n_, sums, [&](std::uint32_t i, SolveSums& s) {
    if (c.diag[i] > 0.0f) s.source += std::abs(c.res[i]);
    update_residual(c, i, 1.0f, s);
    if (c.diag[i] > 0.0f) s.dot += double(c.res[i]) * (c.res[i] / c.diag[i]);
  });
  // z = M⁻¹ r = D⁻¹ r + P x with x = A_c⁻¹ Pᵀ r (when the coarse level is on), so
  // r·z = Σ r²/D + (Pᵀ r)·x: the coarse share comes from the cells.
  const bool two_level =
      options_.iisph_coarse_cell > 0.0f &&
      coarse_.build(c.x, c.y, c.diag, n_, scene_.container,
                    options_.iisph_coarse_cell * scene_.spacing, scene_.spacing, kernel_.h, dt);
  auto coarse_dot = [&]() { return two_level ? coarse_.solve(c.res, n_) : 0.0; };
  auto z = [&](std::uint32_t i) {
    if (c.diag[i] == 0.0f) return 0.0f;
    const float zi = c.res[i] / c.diag[i];
    return two_level ? zi + coarse_.correction(i) : zi;
  };
  now.dot += coarse_dot();
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    for (std::uint32_t i = lo; i < hi; ++i) c.dir[i] = z(i);  // d = z
  });
  // The first solve builds the whole pressure field from zero: tighter, with more iterations.
  const bool cold = last_dt_ == 0.0;
  const double tighten = cold ? options_.iisph_cold_tightening : 1.0;
  const int max_iterations =
      options_.iisph_max_iterations * (cold ? options_.iisph_cold_iteration_factor : 1);
  const double limit = tighten * options_.iisph_density_tolerance * physics_.rest_density * n_;
  const double peak_limit = tighten * options_.iisph_peak_tolerance * physics_.rest_density;
  const double relative_limit = options_.iisph_relative_tolerance * now.source;
  // The iterations run in one team region, its phases separated by a spin barrier (an OpenMP
  // region per phase cost a quarter of the step in futex waits under OMP_WAIT_POLICY=passive).
  // Every thread holds the same copy of the scalars and takes the same decisions; per-block
  // sums are added in block order by every thread (or by thread 0), so any team size gives the
  // same result.
  const std::uint32_t blocks = (n_ + kBlock - 1) / kBlock;
  sums.assign(2 * std::size_t(blocks), SolveSums{});
  SolveSums* const dkd_sums = sums.data();
  SolveSums* const step_sums = sums.data() + blocks;
  std::unique_ptr<core::SpinBarrier> team_barrier;
  SolveSums shared{};
  int updates = 0;
#pragma omp parallel
  {
#pragma omp single
    team_barrier = std::make_unique<core::SpinBarrier>(omp_get_num_threads());
    core::SpinBarrier& barrier = *team_barrier;
    const int t = omp_get_thread_num();
    const ThreadBlocks mine = thread_blocks(n_, t, omp_get_num_threads());
    const std::uint32_t lo = mine.first * kBlock, hi = std::min(n_, mine.last * kBlock);
    auto pass = [&](Pass which, std::uint32_t from, std::uint32_t to) {
      if (from < to) use_simd ? run_pass_simd(c, which, from, to) : run_pass_scalar(c, which, from, to);
    };
    SolveSums mine_now = now;
    int done = 0, extra = 0;
    while (done < max_iterations && mine_now.dot > 0.0) {
      if (done >= options_.iisph_min_iterations && mine_now.error <= limit &&
          mine_now.compression <= peak_limit) {
        if (mine_now.error <= relative_limit || extra == options_.iisph_relative_iterations) break;
        ++extra;
      }
      // K d (two passes; d·Kd summed per block as the second pass leaves it), α = (r·z)/(d·Kd).
      pass(Pass::kGradientD, lo, hi);
      barrier.wait();
      for (std::uint32_t b = mine.first; b < mine.last; ++b) {
        const std::uint32_t bl = b * kBlock, bh = std::min(n_, bl + kBlock);
        pass(Pass::kDivergenceD, bl, bh);
        double dot = 0.0;
        for (std::uint32_t i = bl; i < bh; ++i) dot += double(c.dir[i]) * c.kdir[i];
        dkd_sums[b].dot = dot;
      }
      barrier.wait();
      double dkd = 0.0;
      for (std::uint32_t b = 0; b < blocks; ++b) dkd += dkd_sums[b].dot;
      if (!(dkd > 0.0)) break;  // the direction lies in K's null space: nothing left to do
      const float alpha = float(mine_now.dot / dkd);
      for (std::uint32_t b = mine.first; b < mine.last; ++b) {
        SolveSums s;
        for (std::uint32_t i = b * kBlock, bh = std::min(n_, i + kBlock); i < bh; ++i) {
          c.p[i] += alpha * c.dir[i];
          update_residual(c, i, alpha, s);
          if (c.diag[i] > 0.0f) s.dot += double(c.res[i]) * (c.res[i] / c.diag[i]);
        }
        step_sums[b] = s;
      }
      barrier.wait();
      if (t == 0) {
        SolveSums next;
        for (std::uint32_t b = 0; b < blocks; ++b) {
          const SolveSums& s = step_sums[b];
          next.dot += s.dot, next.error += s.error;
          next.compression = std::max(next.compression, s.compression);
        }
        next.dot += coarse_dot();
        shared = next;
      }
      barrier.wait();
      const float beta = float(shared.dot / mine_now.dot);
      mine_now.dot = shared.dot, mine_now.error = shared.error;
      mine_now.compression = shared.compression;
      for (std::uint32_t i = lo; i < hi; ++i) c.dir[i] = z(i) + beta * c.dir[i];
      barrier.wait();
      ++done;
    }
    if (t == 0) updates = done;
  }
  iisph_pass(c, int(Pass::kGradientP));  // the pressure acceleration a(p)
  return updates;
}

// IISPH step. On entry nothing is assumed but positions and velocities (and the last step's
// pressure, for the warm start):
//   1. sort by cell; one grid scan builds the neighbour table, ρ, the boundary sums and the
//      diagonal's terms
//   2. non-pressure forces (viscosity, wall friction, gravity, hooks) from the table; dt from
//      v_max and a_max; v* = v + dt a (where the explicit viscosity limit would bind, the
//      viscosity and wall friction leave the force pass and the implicit solve of
//      viscosity.cpp corrects v* instead, over the same table)
//   3. the pressure solve (iisph_solve): conjugate gradients from the warm start until the
//      mean density error ≤ tolerance and no particle is compressed more than the peak
//      tolerance; the pressure acceleration a_p comes with it
//   4. v = v* + dt a_p; x ← x + dt v (with the same collision guard as the other solvers)
double Solver::step_iisph(double max_dt) {
  const double t0 = omp_get_wtime();
  sort_particles();
  const double t1 = omp_get_wtime();
  build_neighbours();
  const double t2 = omp_get_wtime();
  decide_viscosity(max_dt);
  iisph_forces();
  const double dt = choose_dt(max_dt);
  const float fdt = float(dt);
  kick(fdt, ax_.data(), ay_.data(), true);
  if (implicit_viscosity_) viscosity_solve(fdt);  // on v*, from the table
  const double t3 = omp_get_wtime();
  iterations_.density += std::uint64_t(iisph_solve(fdt));
  kick(fdt, ax_.data(), ay_.data(), false);  // the pressure acceleration
  const double t4 = omp_get_wtime();
  integrate(fdt, false);
  const double t5 = omp_get_wtime();
  times_.sort += t1 - t0;
  times_.density += t2 - t1;
  times_.forces += t3 - t2;
  times_.pressure += t4 - t3;
  times_.integrate += t5 - t4;
  time_ += dt;
  last_dt_ = dt;
  ++steps_;
  return dt;
}

}  // namespace flowsculpt::sph2d
