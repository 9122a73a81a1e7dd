#pragma once
/// How the 2D solvers split particles over threads: fixed blocks of kBlock particles in a
/// static schedule, per-block partial results combined in block order afterwards, so every
/// result is the same for any thread count.
#include <algorithm>
#include <cstdint>
#include <vector>

namespace flowsculpt::sph2d {

inline constexpr std::uint32_t kBlock = 128;  // particles per parallel work item

/// Calls f(block, lo, hi) for each block [lo, hi) of [0, n), on all threads.
template <class F>
void for_blocks(std::uint32_t n, F&& f) {
  const std::int64_t blocks = (std::int64_t(n) + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < blocks; ++b) {
    const std::uint32_t lo = std::uint32_t(b) * kBlock;
    f(std::uint32_t(b), lo, std::min(n, lo + kBlock));
  }
}

/// One parallel pass over the blocks: per_block(lo, hi, sums) for each block [lo, hi), its sums
/// (a type S with add(const S&), e.g. SolveSums) kept per block in `sums` and added in block
/// order, so the total is the same for any thread count.
template <class S, class F>
S sum_block_ranges(std::uint32_t n, std::vector<S>& sums, F&& per_block) {
  sums.assign((n + kBlock - 1) / kBlock, S{});
  for_blocks(n, [&](std::uint32_t b, std::uint32_t lo, std::uint32_t hi) {
    S s;
    per_block(lo, hi, s);
    sums[b] = s;
  });
  S t;
  for (const S& s : sums) t.add(s);
  return t;
}
/// sum_block_ranges with per_particle(i, sums) for each particle of each block.
template <class S, class F>
S sum_blocks(std::uint32_t n, std::vector<S>& sums, F&& per_particle) {
  return sum_block_ranges(n, sums, [&](std::uint32_t lo, std::uint32_t hi, S& s) {
    for (std::uint32_t i = lo; i < hi; ++i) per_particle(i, s);
  });
}

/// The blocks [first, last) that thread t of `threads` takes in a team region (the same split
/// as for_blocks' static schedule): per-block results are combined in block order, so they do
/// not depend on the split.
struct ThreadBlocks {
  std::uint32_t first, last;
};
inline ThreadBlocks thread_blocks(std::uint32_t n, int t, int threads) {
  const std::uint64_t blocks = (std::uint64_t(n) + kBlock - 1) / kBlock;
  return {std::uint32_t(blocks * std::uint64_t(t) / std::uint64_t(threads)),
          std::uint32_t(blocks * std::uint64_t(t + 1) / std::uint64_t(threads))};
}

}  // namespace flowsculpt::sph2d
