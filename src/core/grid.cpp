#include "core/grid.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace flowsculpt::core {

void UniformGrid::configure(Box2 domain, float cell_size) {
  FS_ASSERT(cell_size > 0.0f, "grid cell size must be positive");
  cell_ = cell_size;
  inv_cell_ = 1.0f / cell_size;
  origin_ = {domain.lo.x - cell_size, domain.lo.y - cell_size};
  cols_ = int(std::ceil(domain.width() / cell_size)) + 3;
  rows_ = int(std::ceil(domain.height() / cell_size)) + 3;
  FS_ASSERT(std::int64_t(cols_) * rows_ < (1ll << 28), "grid too large for the domain");
  start_.assign(std::size_t(cols_) * rows_ + 1, 0);
  histogram_.clear();
}

void UniformGrid::sort(const float* x, const float* y, std::uint32_t n,
                       std::vector<std::uint32_t>& keys) {
  n_ = n;
  if (order_.size() < n) order_.resize(n);
  if (keys.size() < n) keys.resize(n);
  const std::size_t cells = std::size_t(cols_) * rows_;
  // One counting block per thread. The sort is stable, so its output is the unique order by
  // (cell, old index) whatever the number of blocks: the thread count cannot change the result.
  const int blocks = std::max(1, std::min(64, omp_get_max_threads()));
  if (histogram_.size() != std::size_t(blocks) * cells) {
    histogram_.assign(std::size_t(blocks) * cells, 0u);
    used_lo_ = 0, used_hi_ = cells;
  }
  const std::uint32_t chunk = (n + blocks - 1) / blocks;
  std::vector<std::size_t> lo_cell(blocks, cells), hi_cell(blocks, 0);

  // 1. Per-block histograms (block-major: no two threads share a cache line). Only the cell
  //    range that the previous sort used needs clearing.
#pragma omp parallel for schedule(static)
  for (int b = 0; b < blocks; ++b) {
    std::uint32_t* h = histogram_.data() + std::size_t(b) * cells;
    std::fill(h + used_lo_, h + used_hi_, 0u);
    const std::uint32_t lo = std::min(n, b * chunk), hi = std::min(n, lo + chunk);
    std::size_t cmin = cells, cmax = 0;
    for (std::uint32_t i = lo; i < hi; ++i) {
      const std::uint32_t c = std::uint32_t(cell_of(x[i], y[i]));
      keys[i] = c;
      ++h[c];
      cmin = std::min<std::size_t>(cmin, c);
      cmax = std::max<std::size_t>(cmax, c);
    }
    lo_cell[b] = cmin, hi_cell[b] = cmax + 1;
  }
  std::size_t first = cells, last = 0;
  for (int b = 0; b < blocks; ++b) first = std::min(first, lo_cell[b]), last = std::max(last, hi_cell[b]);
  if (n == 0) first = last = 0;

  // 2. Exclusive prefix over (cell, block) on the occupied range [first, last), in parallel
  //    chunks whose totals are scanned in order; cells outside the range are empty.
  const int parts = blocks;
  const std::size_t span_cells = last - first, per = (span_cells + parts - 1) / std::max(parts, 1);
  std::vector<std::uint32_t> part_total(parts + 1, 0);
#pragma omp parallel for schedule(static)
  for (int p = 0; p < parts; ++p) {
    const std::size_t c0 = std::min(last, first + p * per), c1 = std::min(last, c0 + per);
    std::uint32_t t = 0;
    for (int b = 0; b < blocks; ++b) {
      const std::uint32_t* h = histogram_.data() + std::size_t(b) * cells;
      for (std::size_t c = c0; c < c1; ++c) t += h[c];
    }
    part_total[p + 1] = t;
  }
  for (int p = 0; p < parts; ++p) part_total[p + 1] += part_total[p];
#pragma omp parallel for schedule(static)
  for (int p = 0; p < parts; ++p) {
    const std::size_t c0 = std::min(last, first + p * per), c1 = std::min(last, c0 + per);
    std::uint32_t running = part_total[p];
    for (std::size_t c = c0; c < c1; ++c) {
      start_[c] = running;
      for (int b = 0; b < blocks; ++b) {
        std::uint32_t& h = histogram_[std::size_t(b) * cells + c];
        const std::uint32_t count = h;
        h = running;
        running += count;
      }
    }
  }
  std::fill(start_.begin(), start_.begin() + std::ptrdiff_t(first), 0u);
  std::fill(start_.begin() + std::ptrdiff_t(last), start_.end(), n);
  used_lo_ = first, used_hi_ = last;

  // 3. Stable scatter, each block into its own reserved slots.
#pragma omp parallel for schedule(static)
  for (int b = 0; b < blocks; ++b) {
    std::uint32_t* h = histogram_.data() + std::size_t(b) * cells;
    const std::uint32_t lo = std::min(n, b * chunk), hi = std::min(n, lo + chunk);
    for (std::uint32_t i = lo; i < hi; ++i) order_[h[keys[i]]++] = i;
  }
}

}  // namespace flowsculpt::core
