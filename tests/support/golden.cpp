#include "support/golden.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "io/png.hpp"
#include "support/pixels.hpp"

namespace flowsculpt::test {

void expect_matches_golden(const std::string& name, int w, int h,
                           const std::vector<std::uint8_t>& rgba, GoldenTolerance tolerance) {
  ASSERT_EQ(rgba.size(), std::size_t(w) * std::size_t(h) * 4);
  const std::string golden = std::string(FLOWSCULPT_SOURCE_DIR) + "/tests/golden/" + name + ".png";
  if (env_flag("FLOWSCULPT_UPDATE_GOLDEN")) {
    std::filesystem::create_directories(std::filesystem::path(golden).parent_path());
    const core::Status st = io::write_png(golden, w, h, rgba);
    ASSERT_TRUE(st.ok()) << st.error().message;
    std::printf("updated %s\n", golden.c_str());
  }
  auto want = io::read_png(golden);
  ASSERT_TRUE(want.ok()) << want.error().message
                         << " (run with FLOWSCULPT_UPDATE_GOLDEN=1 to create it)";
  ASSERT_EQ(want.value().w, w);
  ASSERT_EQ(want.value().h, h);
  double sum = 0.0;
  int worst = 0, worst_col = 0, worst_row = 0;
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const core::Rgba8 a = pixel_at(rgba, w, col, row);
      const core::Rgba8 b = pixel_at(want.value().rgba, w, col, row);
      const int d[4] = {std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b),
                        std::abs(a.a - b.a)};
      sum += d[0] + d[1] + d[2] + d[3];
      if (const int m = *std::max_element(d, d + 4); m > worst) {
        worst = m, worst_col = col, worst_row = row;
      }
    }
  }
  const double mean = sum / double(rgba.size());
  if (mean > tolerance.mean || worst > tolerance.max) {
    const std::string actual = ::testing::TempDir() + name + ".actual.png";
    (void)io::write_png(actual, w, h, rgba);
    ADD_FAILURE() << "differs from " << golden << ": mean abs diff " << mean << " (limit "
                  << tolerance.mean << "), max diff " << worst << " at (" << worst_col << ","
                  << worst_row << ") (limit " << tolerance.max << "); this render is in " << actual;
  }
}

}  // namespace flowsculpt::test
