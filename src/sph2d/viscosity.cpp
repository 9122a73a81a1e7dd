// Implicit viscosity (Weiler, Koschier, Brand, Bender 2018, "A physically consistent implicit
// viscosity solver for SPH fluids", Computer Graphics Forum 37(2)): the laminar viscosity
// term of [seed000 eq.1] integrated by backward Euler, with the solver's own operator (the
// Morris 1997 form of solver.cpp and iisph.cpp, wall friction included),
//   a_i(v) = 2(d+2) ν Σ_j (m/ρ_j) (v_ij·x_ij)/(r² + 0.01h²) ∇W_ij + (wall friction) T_i v_i,
//   v = v* + Δ,  (Δ − dt a(Δ)) = dt a(v*).
// Each row weighted by the particle's volume m/ρ_i (here 1/ρ_i, the constant m dropped) gives
//   A Δ = b,  (A x)_i = (x_i − dt a_i(x))/ρ_i,  b_i = dt a_i(v*)/ρ_i,
// and A is symmetric positive definite: its off-diagonal blocks −dt 8νm F_ij x_ij x_ijᵀ /
// (ρ_i ρ_j (r² + ε²)) (F = (dW/dr)/r ≤ 0) are symmetric in i and j, it is the weighted
// identity plus a graph Laplacian with positive semi-definite 2 × 2 blocks, and the wall
// friction adds the positive semi-definite −dt T_i (T is built from F ≤ 0) to the diagonal.
// So conjugate gradients apply, matrix-free, preconditioned by the inverse 2 × 2 diagonal
// blocks (Weiler et al.'s block Jacobi), from the last step's Δ (their warm start).
//
// The passes walk the step's one neighbour structure, never a second search: IISPH's sliced
// table, DFSPH's neighbour lists (a particle past the list's room scans the grid, as DFSPH's
// own solves do), WCSPH's grid (its passes scan). Per-particle sums run in neighbour order and
// per-block sums add in block order, so any thread count gives the same bits.
#include <algorithm>
#include <cmath>

#include "sph2d/blocks.hpp"
#include "sph2d/neighbours.hpp"
#include "sph2d/solver.hpp"

namespace flowsculpt::sph2d {

/// What the implicit viscosity passes read and write; plain pointers into the solver's arrays.
struct ViscosityCtx {
  const float *x, *y, *rho;
  float *vx, *vy;            // v* on entry, v* + Δ on exit
  float *dx, *dy;            // Δ (warm start in, solution out)
  float *rx, *ry;            // residual r = b − A Δ
  float *px, *py, *qx, *qy;  // search direction d and A d
  float *mxx, *mxy, *myy;    // the inverse diagonal blocks M_i⁻¹
  float *wxx, *wxy, *wyy;    // wall-friction tensor T_i = Σ_b F x_ib x_ibᵀ/(r² + ε²)
  bool scan_walls;           // T still to be built (WCSPH, DFSPH; IISPH's scan stores it)
  // The neighbour structure: IISPH's table, else DFSPH's lists (nb_j null: none), else the grid.
  const NeighbourTable* table;
  const std::uint32_t* nb_j;
  const float *nb_gx, *nb_gy;
  const std::uint32_t* nb_count;
  std::uint32_t nb_cap;
  const core::UniformGrid *grid, *bgrid;
  const float *bx, *by;
  float support2, eps2;
  SplineGrad grad{1.0f, 1.0f};
  float visc_k, wall_visc_k;  // 2(d+2) ν m, and times the wall friction
  float dt;
  std::uint32_t n;
};

namespace {

/// f(j, gx, gy) for every fluid neighbour j of particle i, ∇W_ij = (gx, gy) in the i − j
/// direction, in the order of the step's neighbour structure (IISPH's table may hand out
/// padding entries with ∇W = 0: every term carries a factor of gx or gy).
template <class F>
FS_INLINE void each_neighbour(const ViscosityCtx& c, RowCache& rows, std::uint32_t i, F&& f) {
  if (c.table) {
    const NeighbourTable& t = *c.table;
    const std::uint32_t s = i / kTableSlice;
    const std::size_t b = std::size_t(t.begin[s]) + i % kTableSlice;
    for (std::uint32_t k = 0; k < t.width[s]; ++k) {
      const std::size_t e = b + std::size_t(k) * kTableSlice;
      f(t.j[e], t.gx[e], t.gy[e]);
    }
  } else if (c.nb_j != nullptr && c.nb_count[i] <= c.nb_cap) {
    const std::size_t b = std::size_t(i) * (c.nb_cap + 8);
    for (std::uint32_t q = 0; q < c.nb_count[i]; ++q)
      f(c.nb_j[b + q], c.nb_gx[b + q], c.nb_gy[b + q]);
  } else {
    const float xi = c.x[i], yi = c.y[i];
    for_each_candidate<1>(rows.get(xi, yi), c.x, c.y, xi, yi, c.support2,
                          [&](const Candidates<1>& k) {
                            if (!(k.r2 > 0.0f)) return;
                            const float gw = c.grad.over_r(k.r2);
                            f(k.j0, gw * k.dx, gw * k.dy);
                          });
  }
}

/// The viscous acceleration a_i(f) of a velocity field f = (fx, fy) (the operator of the
/// explicit force passes): Σ_j visc_k/ρ_j (f_ij·x_ij)/(r² + ε²) ∇W_ij + wall_k/ρ_i T_i f_i.
FS_INLINE void viscous_accel(const ViscosityCtx& c, RowCache& rows, std::uint32_t i,
                             const float* fx, const float* fy, float& ax, float& ay) {
  const float xi = c.x[i], yi = c.y[i], fxi = fx[i], fyi = fy[i];
  float sx = 0.0f, sy = 0.0f;
  each_neighbour(c, rows, i, [&](std::uint32_t j, float gx, float gy) {
    const float dx = xi - c.x[j], dy = yi - c.y[j];
    const float k = c.visc_k / c.rho[j] * ((fxi - fx[j]) * dx + (fyi - fy[j]) * dy) /
                    (dx * dx + dy * dy + c.eps2);
    sx += k * gx;
    sy += k * gy;
  });
  const float wk = c.wall_visc_k / c.rho[i];
  ax = sx + wk * (c.wxx[i] * fxi + c.wxy[i] * fyi);
  ay = sy + wk * (c.wxy[i] * fxi + c.wyy[i] * fyi);
}

/// The wall-friction tensor T_i over the boundary particles (WCSPH and DFSPH; the same sums
/// as IISPH's grid scan).
FS_INLINE void wall_tensor(const ViscosityCtx& c, RowCache& wall_rows, std::uint32_t i) {
  const float xi = c.x[i], yi = c.y[i];
  float txx = 0.0f, txy = 0.0f, tyy = 0.0f;
  for_each_candidate<1>(wall_rows.get(xi, yi), c.bx, c.by, xi, yi, c.support2,
                        [&](const Candidates<1>& k) {
                          if (!(k.r2 > 0.0f)) return;
                          const float t = c.grad.over_r(k.r2) / (k.r2 + c.eps2);
                          txx += t * k.dx * k.dx, txy += t * k.dx * k.dy, tyy += t * k.dy * k.dy;
                        });
  c.wxx[i] = txx, c.wxy[i] = txy, c.wyy[i] = tyy;
}

/// M_i⁻¹ = ρ_i (I − dt D_i)⁻¹ with D_i the x_i-coefficient of a_i (symmetrized; negative
/// semi-definite, so the determinant is at least 1).
FS_INLINE void diagonal_block(const ViscosityCtx& c, RowCache& rows, std::uint32_t i) {
  const float xi = c.x[i], yi = c.y[i];
  float dxx = 0.0f, dxy = 0.0f, dyy = 0.0f;
  each_neighbour(c, rows, i, [&](std::uint32_t j, float gx, float gy) {
    const float dx = xi - c.x[j], dy = yi - c.y[j];
    const float k = c.visc_k / c.rho[j] / (dx * dx + dy * dy + c.eps2);
    dxx += k * gx * dx, dxy += k * 0.5f * (gx * dy + gy * dx), dyy += k * gy * dy;
  });
  const float wk = c.wall_visc_k / c.rho[i];
  const float a = 1.0f - c.dt * (dxx + wk * c.wxx[i]), b = -c.dt * (dxy + wk * c.wxy[i]);
  const float d = 1.0f - c.dt * (dyy + wk * c.wyy[i]);
  const float s = c.rho[i] / (a * d - b * b);
  c.mxx[i] = s * d, c.mxy[i] = -s * b, c.myy[i] = s * a;
}

/// r·z with z = M⁻¹ r, for particle i.
FS_INLINE double r_dot_z(const ViscosityCtx& c, std::uint32_t i) {
  const float zx = c.mxx[i] * c.rx[i] + c.mxy[i] * c.ry[i];
  const float zy = c.mxy[i] * c.rx[i] + c.myy[i] * c.ry[i];
  return double(c.rx[i]) * zx + double(c.ry[i]) * zy;
}

/// |ρ_i r_i|²: the residual in velocity units.
FS_INLINE double residual2(const ViscosityCtx& c, std::uint32_t i) {
  const double ex = double(c.rho[i]) * c.rx[i], ey = double(c.rho[i]) * c.ry[i];
  return ex * ex + ey * ey;
}

}  // namespace

ViscosityCtx Solver::viscosity_ctx(float dt) {
  const std::size_t cap = x_.size();  // the particle arrays' length (the sort swaps vdx_, vdy_)
  const bool iisph = physics_.solver == PressureSolver::kIisph;
  if (vdx_.size() != cap) vdx_.assign(cap, 0.0f), vdy_.assign(cap, 0.0f), viscosity_warm_ = false;
  for (auto* v : {&vrx_, &vry_, &vpx_, &vpy_, &vqx_, &vqy_, &vmxx_, &vmxy_, &vmyy_})
    if (v->size() < cap) v->assign(cap, 0.0f);
  if (!iisph)
    for (auto* v : {&wxx_, &wxy_, &wyy_})
      if (v->size() < cap) v->assign(cap, 0.0f);
  ViscosityCtx c{};
  c.x = x_.data(), c.y = y_.data(), c.rho = rho_.data(), c.vx = vx_.data(), c.vy = vy_.data();
  c.dx = vdx_.data(), c.dy = vdy_.data(), c.rx = vrx_.data(), c.ry = vry_.data();
  c.px = vpx_.data(), c.py = vpy_.data(), c.qx = vqx_.data(), c.qy = vqy_.data();
  c.mxx = vmxx_.data(), c.mxy = vmxy_.data(), c.myy = vmyy_.data();
  c.wxx = wxx_.data(), c.wxy = wxy_.data(), c.wyy = wyy_.data();
  c.scan_walls = !iisph;
  c.table = iisph ? &table_ : nullptr;
  if (physics_.solver == PressureSolver::kDfsph && nbs_.valid) {
    c.nb_j = nbs_.j.data(), c.nb_gx = nbs_.gx.data(), c.nb_gy = nbs_.gy.data();
    c.nb_count = nbs_.count.data(), c.nb_cap = nbs_.cap;
  }
  c.grid = &grid_, c.bgrid = &bgrid_, c.bx = bx_.data(), c.by = by_.data();
  c.support2 = kernel_.support() * kernel_.support();
  c.eps2 = 0.01f * kernel_.h * kernel_.h;
  c.grad = kernel_.grad();
  c.visc_k = 8.0f * kinematic_viscosity() * mass_;
  c.wall_visc_k = physics_.wall_friction * c.visc_k;
  c.dt = dt;
  c.n = n_;
  return c;
}

// Preconditioned conjugate gradients for A Δ = b (see the top of this file), from the last
// step's Δ. Stops when the residual in velocity units, RMS over the particles, is at most
// viscosity_tolerance of the explicit change dt·a(v*) (or 1e-6 of the fastest speed: a fluid
// in rigid motion has b ≈ 0), or after viscosity_max_iterations. Then v ← v* + Δ. Returns
// the iterations (one neighbour pass each).
int Solver::viscosity_solve(float dt) {
  if (n_ == 0 || dt <= 0.0f) return 0;
  const ViscosityCtx c = viscosity_ctx(dt);
  std::vector<SolveSums>& sums = solve_sums_;
  if (!viscosity_warm_)
    std::fill(vdx_.begin(), vdx_.end(), 0.0f), std::fill(vdy_.begin(), vdy_.end(), 0.0f);
  // M⁻¹ (the wall tensor first where the step has not built it); r = b − A Δ0 with
  // b = dt a(v*)/ρ; d = z = M⁻¹ r. `source` sums |ρ b|², `error` |ρ r|².
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    RowCache rows{c.grid}, wall_rows{c.bgrid};
    for (std::uint32_t i = lo; i < hi; ++i) {
      if (c.scan_walls) wall_tensor(c, wall_rows, i);
      diagonal_block(c, rows, i);
    }
  });
  const bool warm = viscosity_warm_;
  SolveSums now = sum_block_ranges(n_, sums, [&](std::uint32_t lo, std::uint32_t hi, SolveSums& s) {
    RowCache rows{c.grid};
    for (std::uint32_t i = lo; i < hi; ++i) {
      float bx, by, ax = 0.0f, ay = 0.0f;
      viscous_accel(c, rows, i, c.vx, c.vy, bx, by);
      if (warm) viscous_accel(c, rows, i, c.dx, c.dy, ax, ay);
      const float inv_rho = 1.0f / c.rho[i];
      c.rx[i] = (c.dt * (bx + ax) - c.dx[i]) * inv_rho;
      c.ry[i] = (c.dt * (by + ay) - c.dy[i]) * inv_rho;
      c.px[i] = c.mxx[i] * c.rx[i] + c.mxy[i] * c.ry[i];
      c.py[i] = c.mxy[i] * c.rx[i] + c.myy[i] * c.ry[i];
      s.dot += double(c.rx[i]) * c.px[i] + double(c.ry[i]) * c.py[i];
      s.source += double(c.dt) * c.dt * (double(bx) * bx + double(by) * by);
      s.error += residual2(c, i);
    }
  });
  const double floor = 1e-6 * double(max_speed_);
  const double limit =
      std::max(double(options_.viscosity_tolerance) * options_.viscosity_tolerance * now.source,
               floor * floor * n_);
  int done = 0;
  while (done < options_.viscosity_max_iterations && now.error > limit && now.dot > 0.0) {
    // q = A d, α = (r·z)/(d·q).
    const SolveSums dq =
        sum_block_ranges(n_, sums, [&](std::uint32_t lo, std::uint32_t hi, SolveSums& s) {
          RowCache rows{c.grid};
          for (std::uint32_t i = lo; i < hi; ++i) {
            float ax, ay;
            viscous_accel(c, rows, i, c.px, c.py, ax, ay);
            const float inv_rho = 1.0f / c.rho[i];
            c.qx[i] = (c.px[i] - c.dt * ax) * inv_rho;
            c.qy[i] = (c.py[i] - c.dt * ay) * inv_rho;
            s.dot += double(c.px[i]) * c.qx[i] + double(c.py[i]) * c.qy[i];
          }
        });
    if (!(dq.dot > 0.0)) break;
    const float alpha = float(now.dot / dq.dot);
    // Δ += α d, r −= α q; the new r·z and |ρ r|².
    const SolveSums next = sum_blocks(n_, sums, [&](std::uint32_t i, SolveSums& s) {
      c.dx[i] += alpha * c.px[i], c.dy[i] += alpha * c.py[i];
      c.rx[i] -= alpha * c.qx[i], c.ry[i] -= alpha * c.qy[i];
      s.dot += r_dot_z(c, i);
      s.error += residual2(c, i);
    });
    const float beta = float(next.dot / now.dot);
    now.dot = next.dot, now.error = next.error;
    for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
      for (std::uint32_t i = lo; i < hi; ++i) {
        c.px[i] = c.mxx[i] * c.rx[i] + c.mxy[i] * c.ry[i] + beta * c.px[i];
        c.py[i] = c.mxy[i] * c.rx[i] + c.myy[i] * c.ry[i] + beta * c.py[i];
      }
    });
    ++done;
  }
  for_blocks(n_, [&](std::uint32_t, std::uint32_t lo, std::uint32_t hi) {
    for (std::uint32_t i = lo; i < hi; ++i) c.vx[i] += c.dx[i], c.vy[i] += c.dy[i];
  });
  viscosity_warm_ = true;
  iterations_.viscosity += std::uint64_t(done);
  ++iterations_.viscous_steps;
  return done;
}

}  // namespace flowsculpt::sph2d
