// Shape metrics (sph2d/shape_metrics.hpp) on rasters drawn directly from known shapes: each
// number is checked against what the construction makes it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sph2d/shape_metrics.hpp"

namespace {

using flowsculpt::sph2d::Raster;
using flowsculpt::sph2d::ShapeMetrics;
using flowsculpt::sph2d::Vec2;
namespace sph2d = flowsculpt::sph2d;

constexpr float kPi = 3.14159265f;

Raster canvas(float pixel = 0.0025f) {
  Raster r;
  r.pixel = pixel, r.origin = {0, 0};
  r.w = r.h = int(1.0f / pixel);
  r.on.assign(std::size_t(r.w) * r.h, 0);
  return r;
}

/// The classic parametric heart, about `size` wide, centred at (0.5, 0.5), counter-clockwise.
std::vector<Vec2> heart(float size = 0.5f, int n = 400) {
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) {
    const float t = 2 * kPi * k / n;
    const float x = 16 * std::pow(std::sin(t), 3.0f);
    const float y = 13 * std::cos(t) - 5 * std::cos(2 * t) - 2 * std::cos(3 * t) - std::cos(4 * t);
    p.push_back({0.5f + size * x / 32, 0.5f + size * y / 32});
  }
  return p;
}

std::vector<Vec2> disc(Vec2 c, float r, int n = 256) {
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) p.push_back({c.x + r * std::cos(2 * kPi * k / n), c.y + r * std::sin(2 * kPi * k / n)});
  return p;
}

std::vector<Vec2> square(Vec2 c, float half) {
  return {{c.x - half, c.y - half}, {c.x + half, c.y - half}, {c.x + half, c.y + half}, {c.x - half, c.y + half}};
}

TEST(ShapeMetrics, TheTargetItselfScoresPerfectly) {
  const Raster target = sph2d::outline_raster(heart(), canvas());
  const ShapeMetrics m = sph2d::shape_metrics(target, target);
  EXPECT_FLOAT_EQ(m.inside, 1.0f);
  EXPECT_FLOAT_EQ(m.iou, 1.0f);
  EXPECT_FLOAT_EQ(m.outline_max, 0.0f);
  EXPECT_FLOAT_EQ(m.notch, 1.0f);
  EXPECT_FLOAT_EQ(m.tip_error, 0.0f);
  EXPECT_LT(m.disc_iou, 0.9f) << "a heart is not a disc";
  EXPECT_NEAR(m.area, target.count() * target.pixel * target.pixel, 1e-6f);
}

TEST(ShapeMetrics, ADiscOfTheHeartsAreaHasNoNotchAndIsADisc) {
  const Raster like = canvas();
  const Raster target = sph2d::outline_raster(heart(), like);
  const float area = target.count() * like.pixel * like.pixel;
  const Raster ball = sph2d::outline_raster(disc({0.5f, 0.5f}, std::sqrt(area / kPi)), like);
  const ShapeMetrics m = sph2d::shape_metrics(ball, target);
  EXPECT_NEAR(m.notch, 0.0f, 0.02f);
  EXPECT_GT(m.disc_iou, 0.98f);
  EXPECT_LT(m.iou, 0.9f);
  EXPECT_GT(m.outline_max, 0.05f);
}

TEST(ShapeMetrics, AHalfFilledNotchMeasuresHalf) {
  const Raster like = canvas();
  const Raster target = sph2d::outline_raster(heart(), like);
  // Columns between the lobes' highest points: fill the dip from the cusp up to half its depth.
  std::vector<int> top(std::size_t(like.w), -1);
  for (int x = 0; x < like.w; ++x)
    for (int y = like.h - 1; y >= 0; --y)
      if (target.at(x, y)) {
        top[std::size_t(x)] = y;
        break;
      }
  int peak_l = 0, peak_r = like.w - 1;
  for (int x = 0; x < like.w / 2; ++x)
    if (top[std::size_t(x)] > top[std::size_t(peak_l)]) peak_l = x;
  for (int x = like.w - 1; x >= like.w / 2; --x)
    if (top[std::size_t(x)] > top[std::size_t(peak_r)]) peak_r = x;
  int cusp = top[std::size_t(like.w / 2)];
  for (int x = peak_l; x <= peak_r; ++x) cusp = std::min(cusp, top[std::size_t(x)]);
  const int depth = std::min(top[std::size_t(peak_l)], top[std::size_t(peak_r)]) - cusp;
  ASSERT_GT(depth, 20) << "the heart's cusp spans pixels";
  Raster liquid = target;
  const int level = cusp + depth / 2;
  for (int x = peak_l; x <= peak_r; ++x)
    for (int y = top[std::size_t(x)]; y <= level; ++y) liquid.on[std::size_t(y) * like.w + x] = 1;
  const ShapeMetrics m = sph2d::shape_metrics(liquid, target);
  EXPECT_NEAR(m.notch, 0.5f, 0.05f);
  EXPECT_LT(m.inside, 1.0f);
  EXPECT_FLOAT_EQ(m.tip_error, 0.0f);
}

TEST(ShapeMetrics, AGrownSquareIsItsMarginAwayEverywhere) {
  const Raster like = canvas();
  const float half = 0.2f, margin = 0.02f;
  const Raster target = sph2d::outline_raster(square({0.5f, 0.5f}, half), like);
  const Raster liquid = sph2d::outline_raster(square({0.5f, 0.5f}, half + margin), like);
  const ShapeMetrics m = sph2d::shape_metrics(liquid, target);
  const float width = 2 * half;
  // Boundary pixel centres lie half a pixel inside each outline; the corners are √2 farther.
  EXPECT_NEAR(m.outline_mean * width, margin, 2 * like.pixel);
  EXPECT_NEAR(m.outline_max * width, margin * std::sqrt(2.0f), 2 * like.pixel);
  EXPECT_FLOAT_EQ(m.notch, -1.0f) << "a square's top has no dip";
  EXPECT_NEAR(m.tip_error * width, margin, like.pixel);
  EXPECT_NEAR(m.inside, (2 * half) * (2 * half) / ((2 * (half + margin)) * (2 * (half + margin))), 0.01f);
}

TEST(ShapeMetrics, NoLiquidGivesZerosNotNaN) {
  const Raster like = canvas();
  const ShapeMetrics m = sph2d::shape_metrics(like, sph2d::outline_raster(heart(), like));
  EXPECT_EQ(m.area, 0.0f);
  EXPECT_EQ(m.iou, 0.0f);
  EXPECT_EQ(m.notch, -1.0f);
}

}  // namespace

TEST(ShapeMetrics, ARingsHoleIsMeasuredEmptyOrFilled) {
  // Two circles, even-odd: the inner one is the ring's hole.
  const std::vector<std::vector<Vec2>> ring = {disc({0.5f, 0.5f}, 0.3f), disc({0.5f, 0.5f}, 0.15f)};
  const Raster target = sph2d::outline_raster(ring, canvas());
  EXPECT_FALSE(target.at(200, 200)) << "the centre is the hole";
  EXPECT_TRUE(target.at(200 + 90, 200)) << "between the circles is the ring";
  const ShapeMetrics m = sph2d::shape_metrics(target, target);
  EXPECT_FLOAT_EQ(m.hole_empty, 1.0f);
  EXPECT_FLOAT_EQ(m.iou, 1.0f);
  // The full disc fills the hole: none of it empty.
  const Raster full = sph2d::outline_raster(disc({0.5f, 0.5f}, 0.3f), canvas());
  EXPECT_NEAR(sph2d::shape_metrics(full, target).hole_empty, 0.0f, 1e-6f);
  // Half the hole's radius filled: a quarter of its area.
  Raster part = target;
  const Raster inner = sph2d::outline_raster(disc({0.5f, 0.5f}, 0.075f), canvas());
  for (std::size_t k = 0; k < part.on.size(); ++k) part.on[k] |= inner.on[k];
  EXPECT_NEAR(sph2d::shape_metrics(part, target).hole_empty, 0.75f, 0.02f);
  // A shape without a hole has none (the outside reaches the raster's edge).
  EXPECT_LT(sph2d::shape_metrics(full, full).hole_empty, 0.0f);
}
