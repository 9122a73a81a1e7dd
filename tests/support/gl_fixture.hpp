#pragma once
/// A fixture for the tests that render offscreen: an EGL context of W × H pixels (without one
/// the test is skipped, or fails where FLOWSCULPT_REQUIRE_GL asks for GL) and a Renderer that
/// init() has set up in it. Header-only, so it adds no library: the test links the render
/// library it tests.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "render/gl_context_egl.hpp"
#include "support/pixels.hpp"

namespace flowsculpt::test {

template <class Renderer, int W, int H>
class GlFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    auto ctx = render::OffscreenContext::create(W, H);
    if (!ctx.ok()) return fail_or_skip_without_gl(ctx.error().message);
    ctx_ = std::move(ctx).value();
    const core::Status st = renderer_.init();
    ASSERT_TRUE(st.ok()) << st.error().message;
  }
  /// The frame the renderer drew: RGBA8, as OffscreenContext::read_rgba gives it.
  std::vector<std::uint8_t> read() {
    std::vector<std::uint8_t> out;
    ctx_->read_rgba(out);
    return out;
  }
  // In this order, so that the renderer's GL objects go before the context.
  std::unique_ptr<render::OffscreenContext> ctx_;
  Renderer renderer_;
};

}  // namespace flowsculpt::test
