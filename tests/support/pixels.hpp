#pragma once
/// Pixels of RGBA8 images and the offscreen-GL policy of the render tests.
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.hpp"

namespace flowsculpt::test {

/// The pixel at column `col`, row `row` (from the top) of a row-major RGBA8 image `width`
/// pixels wide.
core::Rgba8 pixel_at(const std::vector<std::uint8_t>& rgba, int width, int col, int row);

/// "(r,g,b,a)" for test messages.
std::string rgba_text(core::Rgba8 c);

/// Whether the environment variable `name` is set to "1".
bool env_flag(const char* name);

/// For a test that found no offscreen OpenGL context (`why`): fails it when
/// FLOWSCULPT_REQUIRE_GL=1, else skips it. Call it from SetUp and return.
void fail_or_skip_without_gl(const std::string& why);

}  // namespace flowsculpt::test
