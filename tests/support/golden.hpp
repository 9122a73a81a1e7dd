#pragma once
/// Golden images of the render tests: a render compared with tests/golden/NAME.png within a
/// tolerance that survives another Mesa/llvmpipe version or a GPU (which may place
/// antialiased edge samples and round blends slightly differently) while catching any real
/// change. Regenerate after an intended visual change with FLOWSCULPT_UPDATE_GOLDEN=1 and look
/// at the new PNG before committing it.
#include <cstdint>
#include <string>
#include <vector>

namespace flowsculpt::test {

/// Over all pixels and channels the mean absolute difference must be <= mean (a missing or
/// moved splat alone costs more), and no channel of any pixel may differ by more than max
/// (edge pixels shift a little; a wrong colour or shape shifts by 100+).
struct GoldenTolerance {
  double mean = 1.0;
  int max = 48;
};

/// Compares the w x h RGBA8 image `rgba` (top row first) with tests/golden/NAME.png (written
/// first when FLOWSCULPT_UPDATE_GOLDEN=1). A mismatch adds a gtest failure naming both
/// differences and where this render was saved (TempDir()/NAME.actual.png).
void expect_matches_golden(const std::string& name, int w, int h,
                           const std::vector<std::uint8_t>& rgba, GoldenTolerance tolerance = {});

}  // namespace flowsculpt::test
