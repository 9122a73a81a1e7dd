#pragma once
/// The one way an SPH pass walks a particle's neighbours on the solver's grid, written once as
/// a template over the lane count W (core/simd.hpp): W = 8 is the vectorized path, W = 1 the
/// scalar reference. Particles are sorted by cell, so the 3 cells of one grid row are one
/// contiguous index range; a pass visits the 3 row ranges around a point W candidates at a
/// time and gets, per group, the candidates' offsets and a mask of those within the support.
#include <array>
#include <cstdint>
#include <cstring>

#include "core/grid.hpp"
#include "core/simd.hpp"

namespace flowsculpt::sph2d {

/// The 3 contiguous index ranges (grid rows cy-1..cy+1, columns cx-1..cx+1) around a point.
struct Rows {
  std::uint32_t begin[3], end[3];
};
FS_INLINE Rows rows_around(const core::UniformGrid& g, float px, float py) {
  const int cx = g.cell_x(px), cy = g.cell_y(py), cols = g.cols();
  Rows r;
  for (int k = 0; k < 3; ++k) {
    const int row = (cy - 1 + k) * cols;
    r.begin[k] = g.cell_begin(row + cx - 1);
    r.end[k] = g.cell_begin(row + cx + 2);
  }
  return r;
}

/// rows_around with a one-entry cache: consecutive particles (sorted by cell) mostly share a cell.
struct RowCache {
  const core::UniformGrid* grid;
  int cell = -1;
  Rows rows{};
  FS_INLINE const Rows& get(float px, float py) {
    const int c = grid->cell_of(px, py);
    if (c != cell) {
      cell = c;
      rows = rows_around(*grid, px, py);
    }
    return rows;
  }
};

/// One group of W candidates j0 .. j0+W−1 around (xi, yi): offsets dx = xi − x_j, dy, squared
/// distance r2, and `in`: the lanes that exist and lie within the support (r2 < support²,
/// self included at r2 = 0).
template <int W>
struct Candidates {
  std::uint32_t j0;
  core::simd::fv<W> dx, dy, r2;
  core::simd::iv<W> in;
};

/// Calls f(Candidates<W>) for every group of the 3 row ranges of points (px, py). Reads up to
/// W − 1 entries past a range's end (the arrays carry that padding); those lanes are masked.
/// W = 1 calls f only for candidates within the support.
template <int W, class F>
FS_INLINE void for_each_candidate(const Rows& rows, const float* px, const float* py, float xi,
                                  float yi, float support2, F&& f) {
  namespace simd = core::simd;
  const simd::iv<W> lanes = simd::lane_index<W>();
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t e = rows.end[k];
    for (std::uint32_t j = rows.begin[k]; j < e; j += W) {
      Candidates<W> c;
      c.j0 = j;
      c.dx = xi - simd::load<W>(px + j);
      c.dy = yi - simd::load<W>(py + j);
      c.r2 = c.dx * c.dx + c.dy * c.dy;
      c.in = ((std::int32_t(j) + lanes) < std::int32_t(e)) & (c.r2 < support2);
      if constexpr (W == 1) {
        if (!c.in) continue;  // one lane: skip what the mask would zero (most of the 3 × 3 cells)
      }
      f(c);
    }
  }
}

/// kPack[m]: the lane indices whose bit is set in m, in order, then zeros — the shuffle that
/// moves the lanes of a mask to the front (left-pack).
constexpr auto make_pack_table() {
  std::array<std::array<std::int32_t, 8>, 256> t{};
  for (unsigned m = 0; m < 256; ++m) {
    int k = 0;
    for (int l = 0; l < 8; ++l)
      if (m & (1u << l)) t[m][k++] = l;
  }
  return t;
}
alignas(32) inline constexpr std::array<std::array<std::int32_t, 8>, 256> kPack =
    make_pack_table();

/// Appends the lanes of `used` (indices j0 + lane, and per-lane values a, b) at out_j/out_a/
/// out_b, in lane order; returns how many. W = 8 stores all 8 lanes after a left-pack (the
/// destination needs 8 entries of room), W = 1 stores only a used lane.
template <int W>
FS_INLINE std::uint32_t append_lanes(core::simd::iv<W> used, std::uint32_t j0,
                                     core::simd::fv<W> a, core::simd::fv<W> b,
                                     std::uint32_t* out_j, float* out_a, float* out_b) {
  namespace simd = core::simd;
  if constexpr (W == 8) {
    const unsigned m = simd::bits(used);
    simd::i8 order;
    std::memcpy(&order, kPack[m].data(), sizeof order);
    const simd::i8 pj = simd::permute(std::int32_t(j0) + simd::lane_index<8>(), order);
    const simd::f8 pa = simd::permute(a, order), pb = simd::permute(b, order);
    std::memcpy(out_j, &pj, sizeof pj);
    std::memcpy(out_a, &pa, sizeof pa);
    std::memcpy(out_b, &pb, sizeof pb);
    return std::uint32_t(__builtin_popcount(m));
  } else {
    static_assert(W == 1, "append_lanes: 1 or 8 lanes");
    if (!used) return 0;
    *out_j = j0, *out_a = a, *out_b = b;
    return 1;
  }
}

}  // namespace flowsculpt::sph2d
