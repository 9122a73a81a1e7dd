#include "sph2d/coarse.hpp"

#include <algorithm>
#include <cmath>

namespace flowsculpt::sph2d {

bool CoarseLevel::build(const float* x, const float* y, const float* diag, std::uint32_t n,
                        Box2 box, float cell, float spacing, float h, float dt) {
  unknowns_ = 0;
  const int cols = std::max(1, int(std::ceil((box.hi.x - box.lo.x) / cell)));
  const int rows = std::max(1, int(std::ceil((box.hi.y - box.lo.y) / cell)));
  const std::size_t grid = std::size_t(cols) * std::size_t(rows);
  // Cells holding an unknown; any other cell (empty or surface-only) is a Dirichlet neighbour.
  std::vector<std::uint8_t> holds(grid, 0);
  cols_ = cols, rows_ = rows, lo_ = box.lo, cell_ = cell;
  auto cell_of = [&](std::uint32_t i) { return cell_index(x[i], y[i]); };
  for (std::uint32_t i = 0; i < n; ++i)
    if (diag[i] > 0.0f) holds[cell_of(i)] = 1;
  index_.assign(grid, -1);
  for (std::size_t c = 0; c < grid; ++c)
    if (holds[c]) index_[c] = std::int32_t(unknowns_++);
  if (unknowns_ < 4) return (unknowns_ = 0, false);
  of_.assign(n, -1);
  for (std::uint32_t i = 0; i < n; ++i)
    if (diag[i] > 0.0f) of_[i] = index_[cell_of(i)];
  // Bandwidth: the largest index distance of two coupled (face-neighbour) cells.
  bw_ = 1;
  for (int cy = 0; cy + 1 < rows; ++cy)
    for (int cx = 0; cx < cols; ++cx) {
      const std::int32_t a = index_[std::size_t(cy) * cols + cx], b = index_[std::size_t(cy + 1) * cols + cx];
      if (a >= 0 && b >= 0) bw_ = std::max<std::uint32_t>(bw_, std::uint32_t(b - a));
    }
  const std::size_t stride = bw_ + 1;
  band_.assign(std::size_t(unknowns_) * stride, 0.0);
  auto at = [&](std::uint32_t i, std::uint32_t j) -> double& {  // j ≤ i, i − j ≤ bw
    return band_[std::size_t(i) * stride + bw_ - (i - j)];
  };
  // A_c: the five-point Laplacian, Δt²/dx² per face for a smooth field, times H/h: the SPH
  // operator spreads the jump of a piecewise-constant field over about one smoothing length,
  // so the coarse space's energy per face is H/h times the smooth field's (unsmoothed
  // aggregation's Galerkin operator is that much stiffer than the re-discretized one). The
  // dam break's CG iterations at 5k and 20k are fewest for factors 8–16 at H = 8 spacings.
  const double w = double(dt) * dt / (double(spacing) * spacing) * (cell / h);
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (int cy = 0; cy < rows; ++cy)
    for (int cx = 0; cx < cols; ++cx) {
      const std::int32_t a = index_[std::size_t(cy) * cols + cx];
      if (a < 0) continue;
      double d = 0;
      for (int k = 0; k < 4; ++k) {
        const int nx = cx + dx[k], ny = cy + dy[k];
        if (nx < 0 || ny < 0 || nx >= cols || ny >= rows) continue;  // container wall: Neumann
        const std::int32_t b = index_[std::size_t(ny) * cols + nx];
        if (b < 0) {
          d += 2 * w;  // empty or surface-only: p = 0 at the face
        } else {
          d += w;
          if (b < a) at(std::uint32_t(a), std::uint32_t(b)) = -w;
        }
      }
      // A closed box has no Dirichlet face; the SPH walls still hold a constant pressure back,
      // which a small diagonal share stands for (it keeps A_c definite).
      at(std::uint32_t(a), std::uint32_t(a)) = d + 1e-3 * w;
    }
  // In-place banded Cholesky, A = L Lᵀ.
  for (std::uint32_t i = 0; i < unknowns_; ++i) {
    const std::uint32_t j0 = i > bw_ ? i - bw_ : 0;
    for (std::uint32_t j = j0; j <= i; ++j) {
      double s = at(i, j);
      const std::uint32_t k0 = std::max(j0, j > bw_ ? j - bw_ : 0);
      for (std::uint32_t k = k0; k < j; ++k) s -= at(i, k) * at(j, k);
      if (j < i) {
        at(i, j) = s / at(j, j);
      } else {
        if (!(s > 0)) return (unknowns_ = 0, false);
        at(i, i) = std::sqrt(s);
      }
    }
  }
  rhs_.assign(unknowns_, 0.0);
  return true;
}

double CoarseLevel::solve(const float* r, std::uint32_t n) {
  if (unknowns_ == 0) return 0.0;
  std::fill(rhs_.begin(), rhs_.end(), 0.0);
  // P aggregates the unknowns only (of_ ≥ 0), each into its cell's coarse unknown.
  for (std::uint32_t i = 0; i < n; ++i)
    if (of_[i] >= 0) rhs_[std::size_t(of_[i])] += r[i];  // Pᵀ r
  const std::size_t stride = bw_ + 1;
  auto at = [&](std::uint32_t i, std::uint32_t j) { return band_[std::size_t(i) * stride + bw_ - (i - j)]; };
  x_.resize(unknowns_);
  for (std::uint32_t i = 0; i < unknowns_; ++i) {  // L y = b
    double s = rhs_[i];
    for (std::uint32_t k = i > bw_ ? i - bw_ : 0; k < i; ++k) s -= at(i, k) * x_[k];
    x_[i] = s / at(i, i);
  }
  for (std::uint32_t i = unknowns_; i-- > 0;) {  // Lᵀ x = y
    double s = x_[i];
    for (std::uint32_t k = i + 1; k < std::min(unknowns_, i + bw_ + 1); ++k) s -= at(k, i) * x_[k];
    x_[i] = s / at(i, i);
  }
  double dot = 0.0;
  for (std::uint32_t c = 0; c < unknowns_; ++c) dot += rhs_[c] * x_[c];
  return dot;
}

}  // namespace flowsculpt::sph2d
