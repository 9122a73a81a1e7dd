#pragma once
/// Uniform grid over a fixed domain with a stable, parallel counting sort. Particles are
/// reordered by cell (row-major) every step, so the 3 cells of one grid row are one contiguous
/// index range: neighbour loops stream through memory and vectorize.
#include <cstdint>
#include <span>
#include <vector>

#include "core/math.hpp"

namespace flowsculpt::core {

class UniformGrid {
 public:
  /// Covers `domain` with square cells of `cell_size` [m] plus one ghost cell on every side, so a
  /// 3x3 stencil around any interior cell needs no bounds check. Positions outside the domain
  /// are clamped into the border cells.
  void configure(Box2 domain, float cell_size);

  /// Stable counting sort of n points by cell. Afterwards order()[k] is the old index of the
  /// point that goes to position k, and cell_begin/end give each cell's range in the new order.
  /// Deterministic and independent of the thread count. `keys` is caller-owned scratch (resized
  /// to at least n) that holds each point's cell during the sort; it is free again afterwards.
  void sort(const float* x, const float* y, std::uint32_t n, std::vector<std::uint32_t>& keys);

  int cell_x(float x) const {
    int c = int((x - origin_.x) * inv_cell_);
    return c < 1 ? 1 : (c > cols_ - 2 ? cols_ - 2 : c);
  }
  int cell_y(float y) const {
    int c = int((y - origin_.y) * inv_cell_);
    return c < 1 ? 1 : (c > rows_ - 2 ? rows_ - 2 : c);
  }
  int cell_of(float x, float y) const { return cell_y(y) * cols_ + cell_x(x); }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  float cell_size() const { return cell_; }
  std::uint32_t cell_begin(int cell) const { return start_[cell]; }
  std::uint32_t cell_end(int cell) const { return start_[cell + 1]; }
  std::span<const std::uint32_t> order() const { return {order_.data(), n_}; }
  /// Bytes per point held by the grid (the permutation) for memory accounting.
  static constexpr std::size_t bytes_per_point() { return sizeof(std::uint32_t); }

 private:
  Vec2 origin_;
  float cell_ = 1.0f, inv_cell_ = 1.0f;
  int cols_ = 0, rows_ = 0;
  std::uint32_t n_ = 0;
  std::vector<std::uint32_t> start_;      // cells + 1
  std::vector<std::uint32_t> order_;      // n
  std::vector<std::uint32_t> histogram_;  // blocks x cells (parallel counting)
  std::size_t used_lo_ = 0, used_hi_ = 0; // cell range the last sort touched
};

}  // namespace flowsculpt::core
