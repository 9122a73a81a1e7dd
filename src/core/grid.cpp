#include "core/grid.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace flowsculpt::core {

namespace {
// Fixed number of counting blocks, independent of the thread count, so that the work split (and
// the stable order it yields) never depends on how many threads run it.
constexpr int kBlocks = 4;
}  // namespace

void UniformGrid::configure(Box2 domain, float cell_size) {
  FS_ASSERT(cell_size > 0.0f, "grid cell size must be positive");
  cell_ = cell_size;
  inv_cell_ = 1.0f / cell_size;
  origin_ = {domain.lo.x - cell_size, domain.lo.y - cell_size};
  cols_ = int(std::ceil(domain.width() / cell_size)) + 3;
  rows_ = int(std::ceil(domain.height() / cell_size)) + 3;
  FS_ASSERT(std::int64_t(cols_) * rows_ < (1ll << 28), "grid too large for the domain");
  start_.assign(std::size_t(cols_) * rows_ + 1, 0);
  histogram_.assign(std::size_t(kBlocks) * cols_ * rows_, 0);
}

void UniformGrid::sort(const float* x, const float* y, std::uint32_t n) {
  n_ = n;
  if (order_.size() < n) order_.resize(n);
  const std::size_t cells = std::size_t(cols_) * rows_;
  const std::uint32_t chunk = (n + kBlocks - 1) / kBlocks;

  // 1. Per-block histograms, interleaved as [cell][block] so step 2 sweeps memory once.
#pragma omp parallel for schedule(static)
  for (int b = 0; b < kBlocks; ++b) {
    std::uint32_t* h = histogram_.data() + b;
    for (std::size_t c = 0; c < cells; ++c) h[c * kBlocks] = 0;
    const std::uint32_t lo = std::min(n, b * chunk), hi = std::min(n, lo + chunk);
    for (std::uint32_t i = lo; i < hi; ++i) ++h[std::size_t(cell_of(x[i], y[i])) * kBlocks];
  }
  // 2. Exclusive prefix over (cell, block): block b's points of cell c follow blocks < b.
  std::uint32_t running = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    start_[c] = running;
    for (int b = 0; b < kBlocks; ++b) {
      std::uint32_t& h = histogram_[c * kBlocks + b];
      const std::uint32_t count = h;
      h = running;
      running += count;
    }
  }
  start_[cells] = running;
  // 3. Stable scatter, each block into its own reserved slots.
#pragma omp parallel for schedule(static)
  for (int b = 0; b < kBlocks; ++b) {
    std::uint32_t* h = histogram_.data() + b;
    const std::uint32_t lo = std::min(n, b * chunk), hi = std::min(n, lo + chunk);
    for (std::uint32_t i = lo; i < hi; ++i) order_[h[std::size_t(cell_of(x[i], y[i])) * kBlocks]++] = i;
  }
}

}  // namespace flowsculpt::core
