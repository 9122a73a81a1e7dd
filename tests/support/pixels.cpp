#include "support/pixels.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace flowsculpt::test {

core::Rgba8 pixel_at(const std::vector<std::uint8_t>& rgba, int width, int col, int row) {
  const std::size_t i = (std::size_t(row) * std::size_t(width) + std::size_t(col)) * 4;
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

std::string rgba_text(core::Rgba8 c) {
  std::string s(1, '(');  // built by appending: GCC 12 warns falsely on "(" + std::string
  for (const int v : {int(c.r), int(c.g), int(c.b), int(c.a)}) {
    s += std::to_string(v);
    s += ',';
  }
  s.back() = ')';
  return s;
}

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && std::string(v) == "1";
}

void fail_or_skip_without_gl(const std::string& why) {
  if (env_flag("FLOWSCULPT_REQUIRE_GL")) {
    FAIL() << why;
  }
  GTEST_SKIP() << "no offscreen OpenGL 3.3 context: " << why;
}

}  // namespace flowsculpt::test
