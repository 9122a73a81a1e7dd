#pragma once
/// The coarse level of the IISPH solve's two-level preconditioner (iisph.cpp).
///
/// Conjugate gradients with a diagonal preconditioner removes a density error in as many
/// iterations as the error's wavelength spans particles, so smooth errors — a hydrostatic
/// pressure a few percent off, the slow sloshing of a deep tank — take the most iterations and
/// grow with the resolution. The coarse level removes them directly: the particles are grouped
/// into square cells of side H (piecewise-constant aggregation, P), the pressure operator is
/// re-discretized on the cells as the five-point Laplacian it approximates (K ≈ −Δt² ∇² per
/// particle in density units, so a face between two cells couples them by w = Δt²/dx² · H/h
/// (coarse.cpp: why H/h), a face to an empty or surface-only cell is a Dirichlet face at H/2
/// (2w), a container wall a Neumann face), and its banded Cholesky factor solves it exactly. The preconditioner is the
/// additive two-level M⁻¹ = D⁻¹ + P A_c⁻¹ Pᵀ (Toselli & Widlund 2005, ch. 2; aggregation as in
/// Vaněk, Mandel & Brezina 1996 without the smoothing of P): symmetric positive definite, so
/// the solve stays a preconditioned CG.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "sph2d/scene.hpp"

namespace flowsculpt::sph2d {

class CoarseLevel {
 public:
  /// Builds the cells and factors A_c for the unknowns (diag[i] > 0) at (x, y). Returns false
  /// (and the level is then unused) when there are too few cells to help or the factor fails.
  bool build(const float* x, const float* y, const float* diag, std::uint32_t n, Box2 box,
             float cell, float spacing, float h, float dt);
  /// Solves A_c x = Pᵀ r for the residual r (the unknowns of the last build()) and returns
  /// (Pᵀ r)·x, the coarse share of r·M⁻¹r; correction(i) is then (P x)_i.
  double solve(const float* r, std::uint32_t n);
  float correction(std::uint32_t i) const {
    return unknowns_ != 0 && of_[i] >= 0 ? float(x_[std::size_t(of_[i])]) : 0.0f;
  }

  static constexpr std::size_t kBytesPerParticle = sizeof(std::int32_t);

 private:
  std::size_t cell_index(float x, float y) const {
    const int cx = std::clamp(int((x - lo_.x) / cell_), 0, cols_ - 1);
    const int cy = std::clamp(int((y - lo_.y) / cell_), 0, rows_ - 1);
    return std::size_t(cy) * std::size_t(cols_) + std::size_t(cx);
  }

  std::vector<std::int32_t> of_;      // per particle: its coarse unknown, −1 for none
  int cols_ = 0, rows_ = 0;            // the grid of cells over the container
  Vec2 lo_{};
  float cell_ = 0;
  std::vector<std::int32_t> index_;   // per grid cell: its coarse unknown, −1 for none
  std::vector<double> band_;          // Cholesky factor L, row i at i·(bw+1), L_ij at bw − (i − j)
  std::vector<double> rhs_, x_;  // Pᵀ r, and A_c⁻¹ Pᵀ r
  std::uint32_t unknowns_ = 0, bw_ = 0;
};

}  // namespace flowsculpt::sph2d
