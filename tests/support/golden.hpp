#pragma once
/// Golden images for the render tests: tests/golden/<name>.png compared with a tolerance.
/// Header-only because it uses io's PNG reader and writer and the support libraries are
/// core-level; the render tests link flowsculpt_io themselves.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "io/png.hpp"
#include "support/pixels.hpp"

namespace flowsculpt::test {

/// Compares the w x h RGBA8 image `got` with tests/golden/<name>.png: success when the mean
/// absolute difference over all pixels and channels is at most `mean_limit` and no channel of
/// any pixel differs by more than `max_limit`. With FLOWSCULPT_UPDATE_GOLDEN=1 the golden is
/// rewritten from `got` first (look at it before committing). A failure writes the render to
/// the test temp folder and names it.
inline ::testing::AssertionResult matches_golden(const std::string& name, int w, int h,
                                                 const std::vector<std::uint8_t>& got,
                                                 double mean_limit, int max_limit) {
  const std::string golden = std::string(FLOWSCULPT_SOURCE_DIR) + "/tests/golden/" + name + ".png";
  if (env_flag("FLOWSCULPT_UPDATE_GOLDEN")) {
    std::filesystem::create_directories(std::filesystem::path(golden).parent_path());
    if (auto st = io::write_png(golden, w, h, got); !st) {
      return ::testing::AssertionFailure() << st.error().message;
    }
    std::printf("updated %s\n", golden.c_str());
  }
  auto want = io::read_png(golden);
  if (!want.ok()) {
    return ::testing::AssertionFailure()
           << want.error().message << " (run with FLOWSCULPT_UPDATE_GOLDEN=1 to create it)";
  }
  if (want.value().w != w || want.value().h != h || got.size() != std::size_t(w) * h * 4) {
    return ::testing::AssertionFailure() << golden << " is " << want.value().w << "x"
                                         << want.value().h << ", the render " << w << "x" << h;
  }
  double sum = 0.0;
  int worst = 0;
  std::size_t worst_at = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const int d = std::abs(int(got[i]) - int(want.value().rgba[i]));
    sum += d;
    if (d > worst) worst = d, worst_at = i / 4;
  }
  const double mean = sum / double(got.size());
  if (mean <= mean_limit && worst <= max_limit) return ::testing::AssertionSuccess();
  const std::string actual = ::testing::TempDir() + name + ".actual.png";
  (void)io::write_png(actual, w, h, got);
  return ::testing::AssertionFailure()
         << "differs from " << golden << ": mean abs diff " << mean << " (limit " << mean_limit
         << "), max diff " << worst << " at (" << worst_at % std::size_t(w) << ","
         << worst_at / std::size_t(w) << ") (limit " << max_limit << "); this render is in "
         << actual;
}

}  // namespace flowsculpt::test
