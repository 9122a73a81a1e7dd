// core::FramedView2D: the studio's Shape view frames the container in the free part of the
// window, keeps its aspect, zooms about the pointer and pans, and the pointer maps through
// the same numbers the picture is drawn with.
#include <gtest/gtest.h>

#include "core/view_frame.hpp"

namespace {

namespace core = flowsculpt::core;
using core::FramedView2D, core::Vec2;

/// The dam break's 4 m x 2 m tank in a 1280 x 720 window under a 54 px toolbar, left of a
/// 330 px panel.
FramedView2D dambreak_view() {
  FramedView2D v;
  v.frame(core::Box2{{0.0f, 0.0f}, {4.0f, 2.0f}});
  v.set_area(core::PixelRect{0, 54, 950, 666});
  return v;
}

TEST(FramedView2D, TheContainerFitsInTheFreeAreaWithItsAspect) {
  const FramedView2D v = dambreak_view();
  double x0, y0, x1, y1;
  v.to_pixels({0.0f, 2.0f}, x0, y0);  // top left corner
  v.to_pixels({4.0f, 0.0f}, x1, y1);  // bottom right
  EXPECT_GE(x0, 0.0);
  EXPECT_LE(x1, 950.0) << "the right wall is left of the panel";
  EXPECT_GE(y0, 54.0) << "the top is under the toolbar";
  EXPECT_LE(y1, 720.0);
  EXPECT_NEAR((x1 - x0) / (y1 - y0), 2.0, 1e-6) << "aspect kept";
  EXPECT_NEAR(x1 - x0, FramedView2D::kFill * 950.0, 1e-3) << "the tighter side (width) fills the area";
  EXPECT_NEAR(0.5 * (x0 + x1), 475.0, 1e-3);
  EXPECT_NEAR(0.5 * (y0 + y1), 54.0 + 333.0, 1e-3);
}

TEST(FramedView2D, PixelsAndWorldRoundTrip) {
  const FramedView2D v = dambreak_view();
  for (const Vec2 w : {Vec2{0.0f, 0.0f}, Vec2{1.3f, 0.7f}, Vec2{4.0f, 2.0f}}) {
    double px, py;
    v.to_pixels(w, px, py);
    const Vec2 back = v.to_world(px, py);
    EXPECT_NEAR(back.x, w.x, 1e-5);
    EXPECT_NEAR(back.y, w.y, 1e-5);
  }
}

TEST(FramedView2D, ZoomKeepsThePointUnderThePointer) {
  FramedView2D v = dambreak_view();
  const Vec2 held = v.to_world(700, 300);
  const Vec2 right_before = v.to_world(800, 300);
  v.zoom_about(700, 300, 1.2 * 1.2 * 1.2);
  const Vec2 after = v.to_world(700, 300);
  EXPECT_NEAR(after.x, held.x, 1e-5);
  EXPECT_NEAR(after.y, held.y, 1e-5);
  // 100 px now cover 1/1.728 of the world they did.
  const Vec2 right_after = v.to_world(800, 300);
  EXPECT_NEAR(right_after.x - after.x, (right_before.x - held.x) / 1.728, 1e-5);
  EXPECT_NEAR(v.zoom(), 1.728, 1e-9);
}

TEST(FramedView2D, ZoomIsBounded) {
  FramedView2D v = dambreak_view();
  for (int k = 0; k < 100; ++k) v.zoom_about(10, 10, 2.0);
  EXPECT_DOUBLE_EQ(v.zoom(), FramedView2D::kMaxZoom);
  for (int k = 0; k < 100; ++k) v.zoom_about(10, 10, 0.5);
  EXPECT_DOUBLE_EQ(v.zoom(), FramedView2D::kMinZoom);
}

TEST(FramedView2D, PanMovesTheWorldWithThePointerAndFrameTakesItBack) {
  FramedView2D v = dambreak_view();
  const Vec2 before = v.to_world(400, 400);
  v.pan(50, -20);  // the picture moves right and up
  const Vec2 moved = v.to_world(450, 380);
  EXPECT_NEAR(moved.x, before.x, 1e-5) << "what was under the pointer followed it";
  EXPECT_NEAR(moved.y, before.y, 1e-5);
  v.zoom_about(100, 100, 3.0);
  v.frame(core::Box2{{0.0f, 0.0f}, {4.0f, 2.0f}});  // Home
  const Vec2 home = v.to_world(400, 400);
  EXPECT_NEAR(home.x, before.x, 1e-5);
  EXPECT_NEAR(home.y, before.y, 1e-5);
  EXPECT_DOUBLE_EQ(v.zoom(), 1.0);
}

TEST(FramedView2D, TheRenderersViewShowsTheSameMapping) {
  // The renderer maps view.width across the whole framebuffer with view.center at its middle:
  // the applied view must put every world point on the pixel to_pixels names.
  FramedView2D v = dambreak_view();
  v.zoom_about(300, 500, 1.5);
  v.pan(-30, 12);
  const int fb_w = 1280, fb_h = 720;
  const core::View2D r = v.apply(core::View2D{}, fb_w, fb_h);
  const Vec2 w{2.5f, 0.4f};
  double px, py;
  v.to_pixels(w, px, py);
  const double rx = (w.x - r.center.x) / r.width * fb_w + 0.5 * fb_w;
  const double ry = 0.5 * fb_h - (w.y - r.center.y) / r.width * fb_w;
  EXPECT_NEAR(rx, px, 1e-3);
  EXPECT_NEAR(ry, py, 1e-3);
}

TEST(FramedView2D, ANewAreaKeepsTheFramedBoxFramed) {
  FramedView2D v = dambreak_view();
  v.set_area(core::PixelRect{0, 54, 1280, 666});  // the panel hidden
  double x0, y0, x1, y1;
  v.to_pixels({0.0f, 2.0f}, x0, y0);
  v.to_pixels({4.0f, 0.0f}, x1, y1);
  EXPECT_NEAR(0.5 * (x0 + x1), 640.0, 1e-3);
  EXPECT_LE(y1 - y0, 666.0);
  EXPECT_NEAR(x1 - x0, FramedView2D::kFill * 1280.0, 1e-3) << "it grew into the panel's strip";
}

}  // namespace
