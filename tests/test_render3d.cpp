// The 3D sketch renderer (seed 001 §4.7): OrbitCamera maths without GL, then BillboardRenderer
// offscreen (EGL) checked by measured pixel values — where a particle lands, how light adds up
// and saturates, what is not drawn, the background and the tool overlays — and the 3D styles
// (glow, paint, lit), fog and floor: occlusion, depth cues and one golden image per style
// (support/golden.hpp; regenerate with FLOWSCULPT_UPDATE_GOLDEN=1 ./build/release/tests/
// test_render3d and look at tests/golden/sketch3d_*.png before committing them).
//
// Without any usable EGL/OpenGL 3.3 the GL tests skip; set FLOWSCULPT_REQUIRE_GL=1 (CI on a
// machine with Mesa) to make that a failure instead.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/frame_view.hpp"
#include "core/math.hpp"
#include "core/random.hpp"
#include "core/view.hpp"
#include "render/background.hpp"
#include "render/billboard_renderer.hpp"
#include "render/gl_context_egl.hpp"
#include "render/orbit_camera.hpp"
#include "support/gl_fixture.hpp"
#include "support/golden.hpp"
#include "support/pixels.hpp"

namespace core = flowsculpt::core;
namespace render = flowsculpt::render;
using core::Rgba8;
using core::Vec3;
using render::BillboardStyle;
using render::OrbitCamera;

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float linear_to_srgb(float c) {
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// ---------------------------------------------------------------------------------------------
// OrbitCamera (no GL)

::testing::AssertionResult near_vec(Vec3 got, Vec3 want, float tol) {
  const float d = core::length(got - want);
  if (d <= tol) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "got (" << got.x << ", " << got.y << ", " << got.z << ") want (" << want.x << ", "
         << want.y << ", " << want.z << "), off by " << d;
}

TEST(OrbitCamera, TargetMapsToNdcOriginFromAnyOrbit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 200; ++i) {
    OrbitCamera cam;
    cam.target = {3.0f * u(rng), 3.0f * u(rng), 3.0f * u(rng)};
    cam.yaw = kPi * u(rng);
    cam.pitch = OrbitCamera::kMaxPitch * u(rng);
    cam.distance = 0.5f + 4.5f * (0.5f + 0.5f * u(rng));
    const auto ndc = cam.project(cam.target, 1.5f);
    ASSERT_TRUE(ndc.has_value());
    EXPECT_NEAR(ndc->x, 0.0f, 1e-5f) << "case " << i;
    EXPECT_NEAR(ndc->y, 0.0f, 1e-5f) << "case " << i;
    EXPECT_GT(ndc->z, -1.0f);
    EXPECT_LT(ndc->z, 1.0f);
    EXPECT_NEAR(core::length(cam.eye() - cam.target), cam.distance, 1e-4f * cam.distance);
  }
}

TEST(OrbitCamera, DefaultLooksDownMinusZWithWorldXRightAndYUp) {
  const OrbitCamera cam;
  EXPECT_TRUE(near_vec(cam.eye(), {0.0f, 0.0f, cam.distance}, 1e-6f));
  EXPECT_TRUE(near_vec(cam.forward(), {0.0f, 0.0f, -1.0f}, 1e-6f));
  EXPECT_TRUE(near_vec(cam.right(), {1.0f, 0.0f, 0.0f}, 1e-6f));
  EXPECT_TRUE(near_vec(cam.up(), {0.0f, 1.0f, 0.0f}, 1e-6f));
  const auto px = cam.project({0.2f, 0.0f, 0.0f}, 1.0f);
  const auto py = cam.project({0.0f, 0.2f, 0.0f}, 1.0f);
  ASSERT_TRUE(px && py);
  EXPECT_GT(px->x, 0.05f);
  EXPECT_NEAR(px->y, 0.0f, 1e-6f);
  EXPECT_GT(py->y, 0.05f);
  EXPECT_NEAR(py->x, 0.0f, 1e-6f);
}

TEST(OrbitCamera, FieldOfViewSpansTheImage) {
  OrbitCamera cam;
  cam.target = {0.5f, -0.25f, 1.0f};
  cam.yaw = 0.7f;
  cam.pitch = 0.4f;
  cam.fov_y = 1.0f;
  const float aspect = 16.0f / 9.0f;
  const float half_h = cam.distance * std::tan(0.5f * cam.fov_y);
  const auto top = cam.project(cam.target + cam.up() * half_h, aspect);
  const auto side = cam.project(cam.target + cam.right() * (half_h * aspect), aspect);
  ASSERT_TRUE(top && side);
  EXPECT_NEAR(top->y, 1.0f, 1e-5f);
  EXPECT_NEAR(top->x, 0.0f, 1e-5f);
  EXPECT_NEAR(side->x, 1.0f, 1e-5f);
  EXPECT_NEAR(side->y, 0.0f, 1e-5f);
  EXPECT_NEAR(cam.metres_per_pixel(720) * 720.0f, 2.0f * half_h, 1e-5f);
}

TEST(OrbitCamera, NearAndFarPlanesBoundDepthAndBehindIsRejected) {
  OrbitCamera cam;
  cam.yaw = -2.0f;
  cam.pitch = -0.3f;
  cam.near_clip = 0.05f;
  cam.far_clip = 20.0f;
  const auto n = cam.project(cam.eye() + cam.forward() * cam.near_clip, 1.0f);
  const auto f = cam.project(cam.eye() + cam.forward() * cam.far_clip, 1.0f);
  ASSERT_TRUE(n && f);
  EXPECT_NEAR(n->z, -1.0f, 1e-4f);
  EXPECT_NEAR(f->z, 1.0f, 1e-3f);
  EXPECT_FALSE(cam.project(cam.eye() - cam.forward() * 0.5f, 1.0f).has_value());
}

TEST(OrbitCamera, ViewMatrixIsARigidMotionToTheEye) {
  OrbitCamera cam;
  cam.target = {1.0f, 2.0f, -3.0f};
  cam.yaw = 2.2f;
  cam.pitch = -0.9f;
  cam.distance = 3.5f;
  const render::Mat4 v = cam.view();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      float d = 0.0f;
      for (int k = 0; k < 3; ++k) {
        d += v.at(i, k) * v.at(j, k);
      }
      EXPECT_NEAR(d, i == j ? 1.0f : 0.0f, 1e-5f) << i << "," << j;
    }
  }
  const Vec3 e = cam.eye();
  const render::Vec4 e_view = v * render::Vec4{e.x, e.y, e.z, 1.0f};
  EXPECT_TRUE(near_vec({e_view.x, e_view.y, e_view.z}, {}, 1e-5f));
  const render::Vec4 t_view = v * render::Vec4{cam.target.x, cam.target.y, cam.target.z, 1.0f};
  EXPECT_TRUE(near_vec({t_view.x, t_view.y, t_view.z}, {0.0f, 0.0f, -cam.distance}, 1e-5f));
}

TEST(OrbitCamera, YawHalfTurnMirrorsX) {
  OrbitCamera a;
  OrbitCamera b = a;
  b.orbit(kPi, 0.0f);
  for (const Vec3 p : {Vec3{0.3f, 0.1f, 0.0f}, Vec3{-0.2f, -0.3f, 0.0f}, Vec3{0.45f, 0.2f, 0.0f}}) {
    const auto pa = a.project(p, 1.0f);
    const auto pb = b.project(p, 1.0f);
    ASSERT_TRUE(pa && pb);
    EXPECT_NEAR(pb->x, -pa->x, 1e-5f);
    EXPECT_NEAR(pb->y, pa->y, 1e-5f);
  }
}

TEST(OrbitCamera, OrbitClampsPitchAndWrapsYaw) {
  OrbitCamera cam;
  cam.orbit(0.0f, 10.0f);
  EXPECT_FLOAT_EQ(cam.pitch, OrbitCamera::kMaxPitch);
  cam.orbit(0.0f, -20.0f);
  EXPECT_FLOAT_EQ(cam.pitch, -OrbitCamera::kMaxPitch);
  cam.orbit(7.0f * kPi + 0.25f, 0.0f);
  EXPECT_GT(cam.yaw, -kPi);
  EXPECT_LE(cam.yaw, kPi);
  EXPECT_NEAR(cam.yaw, -kPi + 0.25f, 1e-4f);
  // Even at the pole the view stays well defined: the target is still at the centre.
  const auto ndc = cam.project(cam.target, 1.0f);
  ASSERT_TRUE(ndc);
  EXPECT_NEAR(ndc->x, 0.0f, 1e-4f);
  EXPECT_NEAR(ndc->y, 0.0f, 1e-4f);
}

TEST(OrbitCamera, OrbitDragTurnsTheSceneWithTheCursor) {
  OrbitCamera cam;
  const Vec3 front{0.0f, 0.0f, 0.5f};  // the point of the scene nearest the eye
  cam.orbit_pixels(40.0f, 0.0f);       // drag right
  const auto p = cam.project(front, 1.0f);
  ASSERT_TRUE(p);
  EXPECT_GT(p->x, 0.01f);
  const float eye_y = cam.eye().y;
  cam.orbit_pixels(0.0f, 50.0f);  // drag down: look more from above
  EXPECT_GT(cam.eye().y, eye_y + 0.1f);
}

TEST(OrbitCamera, PanDragKeepsThePointUnderTheCursor) {
  OrbitCamera cam;
  cam.target = {0.2f, 0.1f, -0.4f};
  cam.yaw = 0.6f;
  cam.pitch = 0.35f;
  const int w = 800, h = 600;
  const float aspect = float(w) / float(h);
  const Vec3 old_target = cam.target;
  cam.pan_pixels(120.0f, -45.0f, h);  // right and up on screen
  const auto ndc = cam.project(old_target, aspect);
  ASSERT_TRUE(ndc);
  // Pixel coordinates with y down.
  const float col = (ndc->x + 1.0f) * 0.5f * float(w);
  const float row = (1.0f - ndc->y) * 0.5f * float(h);
  EXPECT_NEAR(col, 0.5f * float(w) + 120.0f, 0.05f);
  EXPECT_NEAR(row, 0.5f * float(h) - 45.0f, 0.05f);
}

TEST(OrbitCamera, ZoomScalesDistanceWithinLimits) {
  OrbitCamera cam;
  cam.distance = 2.0f;
  cam.zoom(0.5f);
  EXPECT_FLOAT_EQ(cam.distance, 1.0f);
  cam.zoom_wheel(1.0f);
  EXPECT_FLOAT_EQ(cam.distance, 0.9f);
  cam.zoom(1e-9f);
  EXPECT_FLOAT_EQ(cam.distance, OrbitCamera::kMinDistance);
  cam.zoom(1e12f);
  EXPECT_FLOAT_EQ(cam.distance, 0.5f * cam.far_clip);
}

// ---------------------------------------------------------------------------------------------
// BillboardRenderer (offscreen EGL)

constexpr int kW = 96;
constexpr int kH = 96;

/// A small particle set owned by the test.
struct Cloud {
  std::vector<float> x, y, z;
  std::vector<std::uint32_t> rgba;
  std::vector<std::uint8_t> flags;
  void add(Vec3 p, Rgba8 c = {255, 255, 255, 255}, std::uint8_t f = 1) {
    x.push_back(p.x);
    y.push_back(p.y);
    z.push_back(p.z);
    rgba.push_back(c.packed());
    flags.push_back(f);
  }
  core::ParticleView3D view() const {
    return {std::uint32_t(x.size()), x.data(), y.data(), z.data(), rgba.data(), flags.data(), 1};
  }
};

struct Image {
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgba;
  Rgba8 at(int col, int row) const { return flowsculpt::test::pixel_at(rgba, w, col, row); }
  /// Sum over r, g, b of |pixel − bg|: how much a pixel was changed.
  int excess(int col, int row, Rgba8 bg) const {
    const Rgba8 p = at(col, row);
    return std::abs(p.r - bg.r) + std::abs(p.g - bg.g) + std::abs(p.b - bg.b);
  }
  /// Number of pixels differing from bg at all.
  int changed_pixels(Rgba8 bg) const {
    int n = 0;
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        n += excess(c, r, bg) > 0 ? 1 : 0;
      }
    }
    return n;
  }
  /// Excess-weighted centroid in pixel units (x right, y down; pixel centres at +0.5).
  std::array<double, 2> centroid(Rgba8 bg) const {
    double sw = 0.0, sx = 0.0, sy = 0.0;
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const double e = excess(c, r, bg);
        sw += e;
        sx += e * (c + 0.5);
        sy += e * (r + 0.5);
      }
    }
    return sw > 0.0 ? std::array<double, 2>{sx / sw, sy / sw} : std::array<double, 2>{-1, -1};
  }
};

/// Largest difference of any channel of any pixel.
int max_diff(const Image& a, const Image& b) {
  EXPECT_EQ(a.rgba.size(), b.rgba.size());
  int worst = 0;
  for (std::size_t i = 0; i < std::min(a.rgba.size(), b.rgba.size()); ++i) {
    worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
  }
  return worst;
}

std::string str(Rgba8 c) { return flowsculpt::test::rgba_text(c); }

class Render3DTest : public flowsculpt::test::GlFixture<render::BillboardRenderer, kW, kH> {
 protected:
  void SetUp() override {
    GlFixture::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    style_.diameter = 0.2f;  // ~10 px across at the default camera's target
  }

  Image render(const core::ParticleView3D& p, const OrbitCamera& cam, const BillboardStyle& s,
               std::span<const render::ToolSphere> spheres = {},
               std::span<const render::ToolCone> cones = {}) {
    ctx_->bind();
    const core::Status st = renderer_.draw(p, cam, s, ctx_->width(), ctx_->height());
    EXPECT_TRUE(st.ok()) << st.error().message;
    renderer_.draw_tools(spheres, cones, cam, ctx_->width(), ctx_->height());
    Image img;
    img.w = ctx_->width();
    img.h = ctx_->height();
    ctx_->read_rgba(img.rgba);
    return img;
  }
  Image render(const Cloud& c) { return render(c.view(), cam_, style_); }

  /// World offset that puts a point at the target onto a pixel centre (col 48, row 47 of 96)
  /// for the default camera, so that the centre sample sees the falloff's peak.
  Vec3 pixel_centre_offset() const {
    const float mpp = cam_.metres_per_pixel(kH);
    return {0.5f * mpp, 0.5f * mpp, 0.0f};
  }

  OrbitCamera cam_;
  BillboardStyle style_;
};

TEST_F(Render3DTest, EmptyFrameIsExactlyTheBackground) {
  for (const Rgba8 bg : {BillboardStyle::kBackgroundNormal, BillboardStyle::kBackgroundPaused,
                         Rgba8{30, 90, 200, 255}, Rgba8{0, 0, 0, 255}, Rgba8{255, 255, 255, 255}}) {
    for (const auto mode :
         {core::SketchStyle::kGlow, core::SketchStyle::kPaint, core::SketchStyle::kLit}) {
      style_.background = bg;
      style_.look = mode;
      const Image img = render(Cloud{});
      for (int r = 0; r < kH; ++r) {
        for (int c = 0; c < kW; ++c) {
          ASSERT_EQ(img.at(c, r), bg)
              << "at " << c << "," << r << ": " << str(img.at(c, r)) << " vs " << str(bg);
        }
      }
    }
  }
}

TEST_F(Render3DTest, ParticleAtTheTargetIsCentred) {
  Cloud c;
  c.add(cam_.target);
  for (const Rgba8 bg : {BillboardStyle::kBackgroundNormal, BillboardStyle::kBackgroundPaused}) {
    style_.background = bg;
    const Image img = render(c);
    const auto [cx, cy] = img.centroid(bg);
    EXPECT_NEAR(cx, 0.5 * kW, 0.05);
    EXPECT_NEAR(cy, 0.5 * kH, 0.05);
    // Brighter than the background in the middle, untouched at the image corner.
    EXPECT_GT(img.excess(kW / 2, kH / 2, bg), 60);
    EXPECT_EQ(img.excess(2, 2, bg), 0);
  }
}

TEST_F(Render3DTest, ParticleAlongPlusXAppearsRightOfCentreWhereTheCameraProjectsIt) {
  Cloud c;
  const Vec3 p{0.4f, 0.0f, 0.0f};
  c.add(p);
  const Image img = render(c);
  const auto [cx, cy] = img.centroid(style_.background);
  const auto ndc = cam_.project(p, 1.0f);
  ASSERT_TRUE(ndc);
  EXPECT_GT(cx, 0.5 * kW + 10.0);
  EXPECT_NEAR(cx, (ndc->x + 1.0) * 0.5 * kW, 0.1);
  EXPECT_NEAR(cy, 0.5 * kH, 0.05);
  // And +y goes up (smaller row).
  Cloud up;
  up.add({0.0f, 0.3f, 0.0f});
  EXPECT_LT(render(up).centroid(style_.background)[1], 0.5 * kH - 8.0);
}

TEST_F(Render3DTest, YawHalfTurnMirrorsX) {
  Cloud c;
  c.add({0.4f, 0.25f, 0.0f});
  const auto [x0, y0] = render(c).centroid(style_.background);
  cam_.orbit(kPi, 0.0f);
  const auto [x1, y1] = render(c).centroid(style_.background);
  EXPECT_GT(x0, 0.5 * kW + 10.0);
  EXPECT_NEAR(x1, kW - x0, 0.1);
  EXPECT_NEAR(y1, y0, 0.1);
}

TEST_F(Render3DTest, OverlappingParticlesAddUp) {
  style_.background = BillboardStyle::kBackgroundPaused;
  const Vec3 o = pixel_centre_offset();
  const Rgba8 teal{40, 160, 170, 255};
  Cloud one, two;
  one.add(o, teal);
  two.add(o, teal);
  two.add(o, teal);
  const Rgba8 p1 = render(one).at(48, 47);
  const Rgba8 p2 = render(two).at(48, 47);
  EXPECT_GT(p2.r, p1.r);
  EXPECT_GT(p2.g, p1.g + 10) << str(p1) << " " << str(p2);
  EXPECT_GT(p2.b, p1.b + 10);
  // Partial overlap: midway between two particles half a diameter apart is brighter than the
  // same point next to only one of them.
  const float d = style_.diameter;
  Cloud a, ab;
  a.add(o - Vec3{0.25f * d, 0, 0}, teal);
  ab.add(o - Vec3{0.25f * d, 0, 0}, teal);
  ab.add(o + Vec3{0.25f * d, 0, 0}, teal);
  EXPECT_GT(render(ab).at(48, 47).g, render(a).at(48, 47).g + 10);
  // Order independent: no depth test, and sums that differ only by the rounding of the
  // 16-bit float buffer between additions.
  Cloud ba;
  ba.add(o + Vec3{0.25f * d, 0, 0}, teal);
  ba.add(o - Vec3{0.25f * d, 0, 0}, teal);
  EXPECT_LE(max_diff(render(ab), render(ba)), 1);
}

TEST_F(Render3DTest, NearerParticleDoesNotHideFartherOne) {
  // No depth write: a particle behind another still adds its light.
  style_.background = BillboardStyle::kBackgroundPaused;
  const Vec3 o = pixel_centre_offset();
  Cloud front, both;
  front.add(o + Vec3{0, 0, 0.3f}, {200, 40, 40, 255});
  both = front;
  both.add(o - Vec3{0, 0, 0.3f}, {40, 40, 200, 255});
  const Rgba8 f = render(front).at(48, 47);
  const Rgba8 fb = render(both).at(48, 47);
  EXPECT_GT(fb.b, f.b + 10) << str(f) << " " << str(fb);
}

TEST_F(Render3DTest, InactiveParticlesAreNotDrawn) {
  const Image empty = render(Cloud{});
  Cloud c;
  c.add({0.0f, 0.0f, 0.0f}, {255, 0, 0, 255}, 0);        // inactive
  c.add({0.3f, 0.0f, 0.0f}, {255, 0, 0, 255}, 1u << 1);  // frozen, not active
  EXPECT_TRUE(render(c).rgba == empty.rgba) << "an inactive particle changed the frame";

  c.add({-0.3f, 0.0f, 0.0f}, {255, 0, 0, 255}, 1u | (1u << 1));  // active and frozen: drawn
  const Image img = render(c);
  const Rgba8 bg = style_.background;
  const auto col = [&](float x) {
    return int(std::floor((cam_.project({x, 0, 0}, 1.0f)->x + 1.0f) * 0.5f * kW));
  };
  EXPECT_EQ(img.excess(col(0.0f), kH / 2, bg), 0);
  EXPECT_EQ(img.excess(col(0.3f), kH / 2, bg), 0);
  EXPECT_GT(img.excess(col(-0.3f), kH / 2, bg), 15);

  // Without flags every particle is drawn.
  core::ParticleView3D all = c.view();
  all.flags = nullptr;
  const Image img_all = render(all, cam_, style_);
  EXPECT_GT(img_all.excess(col(0.0f), kH / 2, bg), 15);
  EXPECT_GT(img_all.excess(col(0.3f), kH / 2, bg), 15);
}

TEST_F(Render3DTest, ParticlesBehindTheEyeAreNotDrawn) {
  Cloud c;
  c.add(cam_.eye() - cam_.forward() * 0.5f);
  c.add(cam_.eye() - cam_.forward() * 0.05f);
  EXPECT_TRUE(render(c).rgba == render(Cloud{}).rgba);
}

TEST_F(Render3DTest, StackedWhiteParticlesFollowTheToneCurveAndNeverReachWhite) {
  // N opaque white particles at one point: the centre's light is N·g (falloff 1 at the
  // centre, linear white 1, g = R²/(R² + f²) the pixel filter's dimming of a radius of R px),
  // so out = bg + (1 − bg)(1 − exp(−k·N·g)), which stays below 8-bit white while
  // (1 − bg)·exp(−k·N·g) > 0.0045 (half a step of 255 through the sRGB slope at 1).
  const Vec3 o = pixel_centre_offset();
  const float r_px = 0.5f * style_.diameter / cam_.metres_per_pixel(kH);
  const float f = style_.pixel_filter_px;
  const float g = r_px * r_px / (r_px * r_px + f * f);
  for (const Rgba8 bg : {BillboardStyle::kBackgroundNormal, BillboardStyle::kBackgroundPaused}) {
    style_.background = bg;
    const float bg_lin = srgb_to_linear(float(bg.r) / 255.0f);
    const float k = style_.exposure * g;
    const int n_max = int(std::floor(std::log((1.0f - bg_lin) / 0.0045f) / k));
    ASSERT_GE(n_max, 8) << "the default exposure saturates after too few particles";
    int prev = bg.r;
    Cloud c;
    for (int n = 1; n <= n_max; ++n) {
      c.add(o);
      const Rgba8 p = render(c).at(48, 47);
      const float want =
          255.0f * linear_to_srgb(bg_lin + (1.0f - bg_lin) * (1.0f - std::exp(-k * float(n))));
      EXPECT_NEAR(float(p.r), want, 2.0f) << "N = " << n << ", background " << str(bg);
      EXPECT_EQ(p.r, p.g);
      EXPECT_EQ(p.r, p.b);
      EXPECT_LT(p.r, 255) << "N = " << n << " saturated on " << str(bg);
      EXPECT_GE(p.r, prev) << "N = " << n << " is darker than N - 1";
      if (n <= 4) {
        EXPECT_GT(p.r, prev) << "N = " << n << " is not brighter than N - 1";
      }
      prev = p.r;
    }
  }
}

TEST_F(Render3DTest, DenseColouredStrokeKeepsItsHueUnlessWhiteningIsAsked) {
  style_.background = BillboardStyle::kBackgroundPaused;
  const Vec3 o = pixel_centre_offset();
  Cloud c;
  for (int i = 0; i < 200; ++i) {
    c.add(o, {200, 40, 30, 255});
  }
  style_.whitening = 0.0f;
  const Rgba8 keep = render(c).at(48, 47);
  style_.whitening = 1.0f;
  const Rgba8 burn = render(c).at(48, 47);
  // Hue kept: red near full, green and blue far below it.
  EXPECT_GE(keep.r, 250) << str(keep);
  EXPECT_LT(keep.g, 140) << str(keep);
  EXPECT_LT(keep.b, 130) << str(keep);
  EXPECT_GT(keep.g, keep.b);
  // Per-channel tone curve: 200 particles burn out to (nearly) white.
  EXPECT_GE(burn.g, 230) << str(burn);
  EXPECT_GE(burn.b, 210) << str(burn);
  EXPECT_GT(burn.g, keep.g + 100);
}

TEST_F(Render3DTest, ExposureBrightens) {
  style_.background = BillboardStyle::kBackgroundPaused;
  Cloud c;
  c.add(pixel_centre_offset(), {90, 140, 220, 200});
  int prev = -1;
  for (const float k : {0.1f, 0.3f, 1.0f, 3.0f}) {
    style_.exposure = k;
    const int e = render(c).excess(48, 47, style_.background);
    EXPECT_GT(e, prev) << "exposure " << k;
    prev = e;
  }
}

TEST_F(Render3DTest, BillboardSizeIsInMetresWithPerspective) {
  style_.background = BillboardStyle::kBackgroundPaused;
  style_.diameter = 0.4f;
  Cloud c;
  c.add({});
  cam_.distance = 2.0f;
  const int near_area = render(c).changed_pixels(style_.background);
  cam_.distance = 4.0f;
  const int far_area = render(c).changed_pixels(style_.background);
  const float px_diameter = style_.diameter / cam_.metres_per_pixel(kH);  // at 4 m
  EXPECT_GT(far_area, 0.5f * kPi * 0.25f * px_diameter * px_diameter);
  EXPECT_LT(far_area, 1.2f * kPi * 0.25f * px_diameter * px_diameter);
  const double ratio = double(near_area) / double(far_area);
  EXPECT_NEAR(ratio, 4.0, 0.8) << near_area << " vs " << far_area << " pixels";
}

TEST_F(Render3DTest, TinyParticlesKeepTheirLightAtAnySubpixelPosition) {
  // A particle 0.8 px across is widened by the 1.5 px pixel filter and dimmed to keep its light:
  // it lights a few pixels, and the light it adds (in linear units, undoing the tone curve)
  // is its own, π/3·R² for the falloff (1 − r²)² of radius R, wherever in a pixel it sits —
  // it neither vanishes between pixel centres nor twinkles as it moves.
  style_.background = Rgba8{0, 0, 0, 255};
  const float mpp = cam_.metres_per_pixel(kH);
  const float r_px = 0.4f;
  style_.diameter = 2.0f * r_px * mpp;
  style_.exposure = 1.0f;
  std::vector<double> sums;
  for (const float dx : {0.0f, 0.25f, 0.5f}) {
    for (const float dy : {0.0f, 0.5f}) {
      Cloud c;
      c.add(pixel_centre_offset() + Vec3{dx * mpp, dy * mpp, 0.0f});
      const Image img = render(c);
      EXPECT_LE(img.changed_pixels(style_.background), 9);
      double sum = 0.0;
      for (int r = 0; r < kH; ++r) {
        for (int col = 0; col < kW; ++col) {
          sum += -std::log(1.0 - srgb_to_linear(float(img.at(col, r).g) / 255.0f));
        }
      }
      sums.push_back(sum / style_.exposure);
    }
  }
  const double want = kPi / 3.0 * r_px * r_px;
  const auto [lo, hi] = std::minmax_element(sums.begin(), sums.end());
  EXPECT_GT(*lo, 0.75 * want) << *lo << " .. " << *hi << " px², want " << want;
  EXPECT_LT(*hi, 1.25 * want) << *lo << " .. " << *hi << " px², want " << want;
  EXPECT_LT(*hi / *lo, 1.1) << *lo << " .. " << *hi;
}

TEST_F(Render3DTest, BillboardsLeaveTheFrameSmoothly) {
  // Points are clipped by their centre; the guard band keeps a billboard whose centre has
  // just left the frame visible along the edge.
  style_.background = BillboardStyle::kBackgroundPaused;
  const float mpp = cam_.metres_per_pixel(kH);
  const float half_w = 0.5f * kW * mpp;
  int prev = 1 << 30;
  for (const float out_px : {0.5f, 2.0f, 4.0f}) {
    Cloud c;
    c.add({half_w + out_px * mpp, 0.0f, 0.0f});
    const int e = render(c).excess(kW - 1, kH / 2, style_.background);
    EXPECT_GT(e, 0) << "centre " << out_px << " px outside the right edge";
    EXPECT_LT(e, prev);
    prev = e;
  }
  Cloud gone;
  gone.add({half_w + 8.0f * mpp, 0.0f, 0.0f});  // beyond its own radius: nothing left
  EXPECT_EQ(render(gone).changed_pixels(style_.background), 0);
}

TEST_F(Render3DTest, PaintConvergesToThePigmentColour) {
  style_.look = core::SketchStyle::kPaint;
  const Rgba8 bg = BillboardStyle::kBackgroundNormal;
  style_.background = bg;
  const Vec3 o = pixel_centre_offset();
  const Rgba8 red{200, 40, 30, 255};
  Cloud c;
  c.add(o, red);
  const Rgba8 one = render(c).at(48, 47);
  EXPECT_LT(one.g, bg.g - 10) << str(one);  // covers part of the background
  EXPECT_GT(one.g, red.g + 10) << str(one);
  for (int i = 0; i < 49; ++i) {
    c.add(o, red);
  }
  const Rgba8 many = render(c).at(48, 47);
  EXPECT_NEAR(many.r, red.r, 2) << str(many);
  EXPECT_NEAR(many.g, red.g, 2) << str(many);
  EXPECT_NEAR(many.b, red.b, 2) << str(many);
  // Two pigments in equal amounts mix in linear light.
  Cloud mix;
  for (int i = 0; i < 50; ++i) {
    mix.add(o, {255, 0, 0, 255});
    mix.add(o, {0, 0, 255, 255});
  }
  const Rgba8 m = render(mix).at(48, 47);
  const float half = 255.0f * linear_to_srgb(0.5f);
  EXPECT_NEAR(m.r, half, 2.0f) << str(m);
  EXPECT_NEAR(m.b, half, 2.0f) << str(m);
  EXPECT_LE(m.g, 1) << str(m);
}

TEST_F(Render3DTest, FramesAreDeterministicAndOrderIndependentAtScale) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.6f, 0.6f);
  std::uniform_int_distribution<int> byte(0, 255);
  Cloud c;
  for (int i = 0; i < 100000; ++i) {
    c.add({u(rng), u(rng), u(rng)},
          {std::uint8_t(byte(rng)), std::uint8_t(byte(rng)), std::uint8_t(byte(rng)), 160},
          std::uint8_t(i % 3 == 0 ? 0 : 1));
  }
  style_.diameter = 0.02f;
  style_.exposure = 0.3f;
  const Image a = render(c);
  EXPECT_TRUE(a.rgba == render(c).rgba) << "two renders of the same frame differ";
  // Reversed order: floating-point sums may round differently, by at most one step.
  Cloud r;
  for (std::size_t i = c.x.size(); i-- > 0;) {
    r.add({c.x[i], c.y[i], c.z[i]}, Rgba8::unpack(c.rgba[i]), c.flags[i]);
  }
  EXPECT_LE(max_diff(a, render(r)), 1);
  // The cloud fills the middle of the image.
  EXPECT_GT(a.excess(kW / 2, kH / 2, style_.background), 30);
}

TEST_F(Render3DTest, FollowsAFramebufferResize) {
  ASSERT_TRUE(ctx_->resize(64, 40).ok());
  Cloud c;
  c.add({});
  const Image img = render(c);
  ASSERT_EQ(img.w, 64);
  ASSERT_EQ(img.h, 40);
  const auto [cx, cy] = img.centroid(style_.background);
  EXPECT_NEAR(cx, 32.0, 0.05);
  EXPECT_NEAR(cy, 20.0, 0.05);
  EXPECT_EQ(img.at(0, 0), style_.background);
  EXPECT_EQ(img.at(63, 39), style_.background);
}

TEST_F(Render3DTest, InvalidStyleDrawsOnlyTheBackground) {
  Cloud c;
  c.add({});
  style_.diameter = 0.0f;
  EXPECT_TRUE(render(c).rgba == render(Cloud{}).rgba);
  style_.diameter = 0.2f;
  style_.exposure = std::nanf("");
  EXPECT_TRUE(render(c).rgba == render(Cloud{}).rgba);
}

TEST_F(Render3DTest, ToolSpheresAreTranslucentTintedAndOutlined) {
  const Rgba8 bg = BillboardStyle::kBackgroundNormal;
  style_.background = bg;
  const render::ToolSphere eraser{{0.0f, 0.0f, 0.0f}, 0.4f, render::ToolSphere::kEraserColor};
  const Image img = render(Cloud{}.view(), cam_, style_, std::span(&eraser, 1));
  const Rgba8 centre = img.at(48, 47);
  // Translucent red over gray: red kept, green and blue pulled down, not opaque red.
  EXPECT_GE(centre.r, bg.r - 10) << str(centre);
  EXPECT_LT(centre.g, bg.g - 10) << str(centre);
  EXPECT_GT(centre.g, 60) << str(centre);
  EXPECT_EQ(centre.a, 255);
  // Near the silhouette the sphere is more opaque (an outline), outside it untouched.
  const float r_px = 0.4f / cam_.metres_per_pixel(kH) * (2.0f / std::sqrt(4.0f - 0.16f));
  const int rim_col = 48 + int(r_px) - 2;
  EXPECT_LT(img.at(rim_col, 47).g, centre.g) << str(img.at(rim_col, 47));
  EXPECT_EQ(img.at(48 + int(r_px) + 3, 47), bg);
  EXPECT_EQ(img.at(2, 2), bg);

  // The hand sphere is white: it lightens a dark background without hiding it.
  style_.background = BillboardStyle::kBackgroundPaused;
  const render::ToolSphere hand{{0.0f, 0.0f, 0.0f}, 0.4f, render::ToolSphere::kHandColor};
  const Rgba8 h = render(Cloud{}.view(), cam_, style_, std::span(&hand, 1)).at(48, 47);
  EXPECT_GT(h.g, style_.background.g + 10) << str(h);
  EXPECT_LT(h.g, 200) << str(h);
  EXPECT_EQ(h.r, h.g);

  // Seen from inside, the sphere is still drawn.
  OrbitCamera inside = cam_;
  const render::ToolSphere big{{0.0f, 0.0f, 0.0f}, 3.0f, render::ToolSphere::kHandColor};
  EXPECT_GT(
      render(Cloud{}.view(), inside, style_, std::span(&big, 1)).excess(48, 47, style_.background),
      10);
}

TEST_F(Render3DTest, BlowConeIsDrawnAsAWireframe) {
  style_.background = BillboardStyle::kBackgroundPaused;
  render::ToolCone cone;
  cone.apex = {-0.5f, 0.0f, 0.0f};
  cone.axis = {1.0f, 0.0f, 0.0f};
  cone.height = 0.8f;
  const Image img = render(Cloud{}.view(), cam_, style_, {}, std::span(&cone, 1));
  // The axis runs along the image's middle row from the apex to the base; pixels next to it
  // are lit somewhere in the 2-row band around the row.
  const auto max_excess_near = [&](Vec3 p) {
    const auto ndc = cam_.project(p, 1.0f);
    const int col = int((ndc->x + 1.0f) * 0.5f * kW);
    const int row = int((1.0f - ndc->y) * 0.5f * kH);
    int best = 0;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        best = std::max(best, img.excess(col + dc, row + dr, style_.background));
      }
    }
    return best;
  };
  EXPECT_GT(max_excess_near({-0.1f, 0.0f, 0.0f}), 40);  // the axis
  const float r = cone.height * std::tan(cone.half_angle);
  EXPECT_GT(max_excess_near({0.3f, r, 0.0f}), 40);      // top of the base circle
  EXPECT_GT(max_excess_near({0.3f, -r, 0.0f}), 40);     // bottom of the base circle
  EXPECT_EQ(img.excess(48, 10, style_.background), 0);  // above the cone: untouched
  EXPECT_EQ(img.excess(5, 47, style_.background), 0);   // behind the apex: untouched
}

TEST_F(Render3DTest, ToolsDrawOverTheParticles) {
  // draw() puts the caller's framebuffer back, so the overlay lands on the same frame.
  style_.background = BillboardStyle::kBackgroundPaused;
  Cloud c;
  c.add({0.5f, 0.0f, 0.0f});
  const render::ToolSphere s{{-0.4f, 0.0f, 0.0f}, 0.2f, render::ToolSphere::kEraserColor};
  const Image img = render(c.view(), cam_, style_, std::span(&s, 1));
  const auto col = [&](float x) {
    return int(std::floor((cam_.project({x, 0, 0}, 1.0f)->x + 1.0f) * 0.5f * kW));
  };
  EXPECT_GT(img.excess(col(0.5f), kH / 2, style_.background), 60);
  const Rgba8 sp = img.at(col(-0.4f), kH / 2);
  EXPECT_GT(sp.r, sp.g + 20) << str(sp);
}

// ---------------------------------------------------------------------------------------------
// 3D styles, fog and floor (docs/rendering.md, "3D styles")

using core::SketchStyle;

/// A straight stroke of `n` particles from a to b, slightly jittered (seeded), one colour.
void add_stroke(Cloud& c, Vec3 a, Vec3 b, Rgba8 color, int n, float jitter, std::uint64_t seed) {
  core::SplitMix64 rng(seed);
  for (int i = 0; i < n; ++i) {
    const float t = float(i) / float(n - 1);
    const Vec3 j{rng.uniform(-jitter, jitter), rng.uniform(-jitter, jitter),
                 rng.uniform(-jitter, jitter)};
    c.add(a + (b - a) * t + j, color);
  }
}

/// Channel-wise distance of two colours.
int dist(Rgba8 a, Rgba8 b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

// A near red stroke across a far blue one: lit shows the near colour where they overlap (the
// far stroke is hidden), glow adds both; lit's result does not depend on the drawing order.
TEST_F(Render3DTest, LitNearStrokeHidesTheFarOneWhereGlowAddsThem) {
  style_.background = BillboardStyle::kBackgroundPaused;
  style_.diameter = 0.08f;
  const Vec3 o = pixel_centre_offset();
  const Rgba8 red{220, 40, 30, 255}, blue{30, 60, 230, 255};
  Cloud near, both, reversed;
  add_stroke(near, o + Vec3{-0.6f, 0, 0.4f}, o + Vec3{0.6f, 0, 0.4f}, red, 120, 0.01f, 1);
  both = near;
  add_stroke(both, o + Vec3{0, -0.6f, -0.4f}, o + Vec3{0, 0.6f, -0.4f}, blue, 120, 0.01f, 2);
  for (std::size_t i = both.x.size(); i-- > 0;) {
    reversed.add({both.x[i], both.y[i], both.z[i]}, Rgba8::unpack(both.rgba[i]), both.flags[i]);
  }
  for (const SketchStyle look : {SketchStyle::kLit, SketchStyle::kGlow}) {
    style_.look = look;
    const Rgba8 n = render(near).at(48, 47);
    const Rgba8 nb = render(both).at(48, 47);
    const Rgba8 far_only = render(both).at(48, 20);  // the blue stroke above the crossing
    EXPECT_GT(far_only.b, far_only.r + 40) << str(far_only);
    if (look == SketchStyle::kLit) {
      EXPECT_LE(dist(nb, n), 6) << "near only " << str(n) << ", both " << str(nb);
      EXPECT_GT(nb.r, nb.b + 60) << str(nb);
      EXPECT_LE(max_diff(render(both), render(reversed)), 1);
    } else {
      EXPECT_GT(nb.b, n.b + 25) << "near only " << str(n) << ", both " << str(nb);
    }
  }
}

// The far side of a depth edge is darkened (the depth halo): the far wall is darker just
// beside the near stroke than where nothing is in front of it.
TEST_F(Render3DTest, LitDarkensTheFarStrokeBesideTheNearOne) {
  constexpr int kSize = 640;  // a halo of 6.4 px
  ASSERT_TRUE(ctx_->resize(kSize, kSize).ok());
  style_.background = BillboardStyle::kBackgroundPaused;
  style_.look = SketchStyle::kLit;
  style_.diameter = 0.03f;
  Cloud far, both;
  const Rgba8 gray{200, 200, 200, 255};
  for (int i = 0; i < 120; ++i) {  // a dense wall of far particles
    add_stroke(far, {-0.6f, -0.6f + 0.01f * float(i), -0.5f},
               {0.6f, -0.6f + 0.01f * float(i), -0.5f}, gray, 120, 0.0f, 3);
  }
  both = far;
  add_stroke(both, {0.0f, -0.7f, 0.4f}, {0.0f, 0.7f, 0.4f}, gray, 300, 0.0f, 4);
  const Image a = render(far), b = render(both);
  // Just right of the near stroke (centre column kSize / 2, drawn radius 6.6 px, so columns 8
  // to 11 show only the wall), the wall has a dark band that the wall alone does not have
  // (the halo reaches 6.4 px past the stroke's core; without it no row is darker).
  int darker_rows = 0;
  long away_a = 0, away_b = 0;
  for (int row = 250; row < 390; ++row) {
    int min_a = 255, min_b = 255;
    for (int col = kSize / 2 + 8; col <= kSize / 2 + 11; ++col) {
      min_a = std::min(min_a, int(a.at(col, row).g));
      min_b = std::min(min_b, int(b.at(col, row).g));
    }
    darker_rows += min_b + 10 < min_a ? 1 : 0;
    away_a += a.at(kSize / 2 + 100, row).g, away_b += b.at(kSize / 2 + 100, row).g;
  }
  EXPECT_GT(darker_rows, 100) << "of 140 rows";
  EXPECT_EQ(away_a, away_b) << "far from the near stroke the wall is unchanged";
}

// Fog: the same particle farther away is dimmer (glow) or closer to the fog colour (paint,
// lit); in front of where the fog starts nothing changes; density 0 is no fog at all.
TEST_F(Render3DTest, FogMakesTheSameParticleFartherAwayFadeIntoTheFog) {
  style_.background = BillboardStyle::kBackgroundPaused;
  const Rgba8 fog_color{60, 90, 200, 255};
  const Vec3 o = pixel_centre_offset();
  int stack = 1;  // glow: one particle, in the tone curve's near-linear part
  const auto at_depth = [&](float dz) {
    Cloud c;
    for (int i = 0; i < stack; ++i) c.add(o + cam_.forward() * dz, {230, 120, 40, 255});
    return c;
  };
  for (const SketchStyle look : {SketchStyle::kGlow, SketchStyle::kPaint, SketchStyle::kLit}) {
    style_.look = look;
    stack = look == SketchStyle::kGlow ? 1 : 6;
    style_.fog = {};
    const Cloud near = at_depth(-0.4f), far = at_depth(0.6f);
    const Rgba8 near_clear = render(near).at(48, 47), far_clear = render(far).at(48, 47);
    style_.fog = {.density = 1.5f, .start = -0.2f, .has_color = true, .color = fog_color};
    const Rgba8 near_fog = render(near).at(48, 47), far_fog = render(far).at(48, 47);
    EXPECT_EQ(near_fog, near_clear) << "in front of the fog's start, " << style_name(look);
    if (look == SketchStyle::kGlow) {
      const Rgba8 bg = style_.background;
      EXPECT_LT(dist(far_fog, bg) * 10, dist(far_clear, bg) * 6)
          << str(far_fog) << " vs " << str(far_clear);  // 1 − a = e^−1.2: well under 60 %
    } else {
      EXPECT_LT(dist(far_fog, fog_color) + 40, dist(far_clear, fog_color))
          << style_name(look) << ": " << str(far_fog) << " vs " << str(far_clear);
    }
    // Farther still, more fog.
    const Rgba8 farther = render(at_depth(1.2f)).at(48, 47);
    if (look == SketchStyle::kGlow) {
      EXPECT_LT(dist(farther, style_.background), dist(far_fog, style_.background));
    } else {
      EXPECT_LT(dist(farther, fog_color), dist(far_fog, fog_color)) << style_name(look);
    }
    style_.fog.density = 0.0f;
    EXPECT_EQ(render(far).rgba, render(far).rgba);
    EXPECT_EQ(render(far).at(48, 47), far_clear);
  }
}

/// The fixture's camera looking down at a floor at y = 0 under a 2 m square.
void floor_view(OrbitCamera& cam, BillboardStyle& style) {
  cam.target = {0.0f, 0.3f, 0.0f};
  cam.pitch = 0.6f;
  cam.distance = 2.5f;
  style.background = BillboardStyle::kBackgroundNormal;
  style.ground = {.on = true, .grid = true, .spacing = 0.25f, .shadow = 0.8f};
  style.floor_y = 0.0f;
  style.floor_area = {{-1.0f, -1.0f}, {1.0f, 1.0f}};
}

TEST_F(Render3DTest, FloorGridIsOnTheFloorAndNotSeenFromBelow) {
  ASSERT_TRUE(ctx_->resize(160, 160).ok());
  floor_view(cam_, style_);
  const Rgba8 bg = style_.background;
  for (const SketchStyle look : {SketchStyle::kGlow, SketchStyle::kPaint, SketchStyle::kLit}) {
    style_.look = look;
    const Image img = render(Cloud{});
    // Above the horizon: the background exactly. Below: grid lines (darker on the light gray).
    const auto horizon = cam_.project({0.0f, 0.0f, -1.0f}, 1.0f);  // the floor's far edge
    ASSERT_TRUE(horizon);
    const int far_row = int((1.0f - horizon->y) * 0.5f * 160.0f);
    int lines = 0;
    for (int r = 0; r < 160; ++r) {
      for (int c = 0; c < 160; ++c) {
        const int e = img.excess(c, r, bg);
        if (r < far_row - 2) {
          ASSERT_EQ(e, 0) << "above the floor at " << c << "," << r;
        }
        lines += e > 12 ? 1 : 0;
      }
    }
    EXPECT_GT(lines, 300) << style_name(look);
    // The target's foot (0, 0, 0) is mid-floor: a line passes through x = 0 and z = 0.
    const auto foot = cam_.project({0.0f, 0.0f, 0.0f}, 1.0f);
    ASSERT_TRUE(foot);
    const int fc = int((foot->x + 1.0f) * 80.0f), fr = int((1.0f - foot->y) * 80.0f);
    int best = 0;
    for (int d = -1; d <= 1; ++d) best = std::max(best, img.excess(fc + d, fr, bg));
    EXPECT_GT(best, 30) << "the grid line through the floor's centre";
  }
  // Grid lines fade with distance: the line x = 0 is stronger near the eye than far away.
  const Image img = render(Cloud{});
  const auto line_at = [&](float z) {
    const auto p = cam_.project({0.0f, 0.0f, z}, 1.0f);
    const int c = int((p->x + 1.0f) * 80.0f), r = int((1.0f - p->y) * 80.0f);
    int best = 0;
    for (int d = -2; d <= 2; ++d) best = std::max(best, img.excess(c + d, r, bg));
    return best;
  };
  EXPECT_GT(line_at(0.6f), 1.3 * line_at(-0.6f)) << line_at(0.6f) << " vs " << line_at(-0.6f);
  // From below the floor, and with the floor off: the background only.
  OrbitCamera below = cam_;
  below.pitch = -0.6f;
  ASSERT_LT(below.eye().y, 0.0f);
  EXPECT_EQ(render(Cloud{}.view(), below, style_).changed_pixels(bg), 0);
  style_.ground.on = false;
  EXPECT_EQ(render(Cloud{}).changed_pixels(bg), 0);
}

// The contact shadow lies on the floor under the particles, darkest for particles resting on
// it and fainter the higher they float; the particles themselves do not hide where it is.
TEST_F(Render3DTest, ContactShadowDarkensTheFloorUnderTheParticles) {
  ASSERT_TRUE(ctx_->resize(160, 160).ok());
  floor_view(cam_, style_);
  style_.ground.grid = false;
  style_.diameter = 0.02f;
  const Rgba8 bg = style_.background;
  EXPECT_EQ(render(Cloud{}).changed_pixels(bg), 0) << "no particles, no grid: nothing";
  // A small cluster above the floor point P = (0.5, 0, 0.5), seen from the front and above:
  // P appears below the cluster on screen.
  const Vec3 p{0.5f, 0.0f, 0.5f};
  const auto cluster = [&](float height) {
    Cloud c;
    core::SplitMix64 rng(5);
    for (int i = 0; i < 150; ++i) {
      c.add(p + Vec3{rng.uniform(-0.06f, 0.06f), height + rng.uniform(0.0f, 0.02f),
                     rng.uniform(-0.06f, 0.06f)},
            {250, 250, 250, 255});
    }
    return c;
  };
  const auto ndc = cam_.project(p, 1.0f);
  ASSERT_TRUE(ndc);
  const int pc = int((ndc->x + 1.0f) * 80.0f), pr = int((1.0f - ndc->y) * 80.0f);
  const auto darkness = [&](const Image& img) { return int(bg.g) - int(img.at(pc, pr).g); };
  for (const SketchStyle look : {SketchStyle::kGlow, SketchStyle::kLit}) {
    style_.look = look;
    const int low = darkness(render(cluster(0.25f)));
    const int high = darkness(render(cluster(0.6f)));
    EXPECT_GT(low, 25) << style_name(look) << ": the shadow under a cluster 0.25 m up";
    EXPECT_GT(low, high + 5) << style_name(look) << ": higher, fainter";
    EXPECT_GT(high, 3) << style_name(look);
    style_.ground.shadow = 0.0f;
    EXPECT_EQ(darkness(render(cluster(0.25f))), 0) << "shadow 0: none";
    style_.ground.shadow = 0.8f;
  }
}

/// A small sketch for the golden images: three arcs of different colours at different depths,
/// one crossing in front of the others.
Cloud golden_sketch() {
  Cloud c;
  core::SplitMix64 rng(2026);
  const Rgba8 colors[3] = {{220, 60, 40, 255}, {40, 150, 220, 255}, {240, 190, 60, 255}};
  for (int s = 0; s < 3; ++s) {
    for (int i = 0; i < 900; ++i) {
      const float t = float(i) / 899.0f;
      const float a = 3.0f * t + 2.1f * float(s);
      const Vec3 centre{0.55f * std::cos(a), 0.45f * (t - 0.5f) + 0.25f * float(s - 1),
                        0.55f * std::sin(a)};
      c.add(centre + Vec3{rng.uniform(-0.02f, 0.02f), rng.uniform(-0.02f, 0.02f),
                          rng.uniform(-0.02f, 0.02f)},
            colors[s]);
    }
  }
  return c;
}

TEST_F(Render3DTest, EachStyleMatchesItsGoldenImage) {
  constexpr int kSize = 128;
  ASSERT_TRUE(ctx_->resize(kSize, kSize).ok());
  const Cloud sketch = golden_sketch();
  cam_.target = {0.0f, 0.0f, 0.0f};
  cam_.pitch = 0.35f;
  cam_.yaw = 0.4f;
  cam_.distance = 2.4f;
  style_.diameter = 0.03f;
  struct Case {
    const char* name;
    SketchStyle look;
    Rgba8 background;
    bool depth_cues;
    core::Backdrop backdrop{};
  };
  const Case cases[] = {
      {"sketch3d_glow", SketchStyle::kGlow, {30, 32, 38, 255}, false},
      {"sketch3d_paint", SketchStyle::kPaint, BillboardStyle::kBackgroundNormal, false},
      {"sketch3d_lit", SketchStyle::kLit, BillboardStyle::kBackgroundNormal, false},
      {"sketch3d_lit_fog_floor", SketchStyle::kLit, BillboardStyle::kBackgroundNormal, true},
      {"sketch3d_glow_fog_floor", SketchStyle::kGlow, {30, 32, 38, 255}, true},
      {"sketch3d_glow_gradient", SketchStyle::kGlow, {30, 32, 38, 255}, false,
       {core::Backdrop::Kind::kGradient, {70, 40, 96, 255}, {}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    style_.look = c.look;
    style_.background = c.background;
    style_.backdrop = c.backdrop;
    style_.exposure = c.look == SketchStyle::kGlow ? 0.25f : 0.5f;
    style_.fog = c.depth_cues ? core::Fog3D{.density = 0.8f, .start = -0.6f} : core::Fog3D{};
    style_.ground = {.on = c.depth_cues};
    style_.floor_y = -0.55f;
    style_.floor_area = {{-1.0f, -1.0f}, {1.0f, 1.0f}};
    const Image img = render(sketch);
    flowsculpt::test::expect_matches_golden(c.name, kSize, kSize, img.rgba);
  }
}

// ---------------------------------------------------------------------------------------------
// Gradient and image backgrounds (core::Backdrop, as in 2D scenes; docs/rendering.md, "Alpha
// and backgrounds"): drawn by BackgroundPass under every look, the floor and the fog.

/// 200 x 100: red left half, green right half, the bottom quarter of rows blue. On a square
/// frame, cover-fit shows its middle half: red left, green right, blue at the bottom.
std::vector<std::uint8_t> test_image() {
  std::vector<std::uint8_t> rgba(200 * 100 * 4);
  for (int r = 0; r < 100; ++r) {
    for (int c = 0; c < 200; ++c) {
      Rgba8 col = c < 100 ? Rgba8{220, 30, 30, 255} : Rgba8{30, 200, 60, 255};
      if (r >= 75) col = {20, 40, 220, 255};
      std::copy_n(&col.r, 4, &rgba[(std::size_t(r) * 200 + std::size_t(c)) * 4]);
    }
  }
  return rgba;
}

TEST_F(Render3DTest, EmptyFrameIsExactlyTheBackdropThatBackgroundPassDraws) {
  const std::vector<std::uint8_t> image = test_image();
  ASSERT_TRUE(renderer_.set_background_image(200, 100, image).ok());
  render::BackgroundPass pass;  // the 2D renderers' background, drawn straight into the frame
  ASSERT_TRUE(pass.init().ok());
  ASSERT_TRUE(pass.set_image(200, 100, image).ok());
  style_.background = {240, 200, 120, 255};
  for (const core::Backdrop& b :
       {core::Backdrop{core::Backdrop::Kind::kGradient, {20, 60, 160, 255}, {}},
        core::Backdrop{core::Backdrop::Kind::kImage, {0, 0, 0, 255}, "test.png"}}) {
    ctx_->bind();
    pass.draw(style_.background, b, kW, kH);
    Image want{kW, kH, {}};
    ctx_->read_rgba(want.rgba);
    style_.backdrop = b;
    for (const auto look : {SketchStyle::kGlow, SketchStyle::kPaint, SketchStyle::kLit}) {
      style_.look = look;
      EXPECT_LE(max_diff(render(Cloud{}), want), 1) << style_name(look);
    }
  }
}

TEST_F(Render3DTest, GradientShowsTopAndBottomColourWhereNoParticleIsUnderEveryLook) {
  constexpr int kSize = 160;
  ASSERT_TRUE(ctx_->resize(kSize, kSize).ok());
  floor_view(cam_, style_);
  const Rgba8 top{250, 220, 170, 255}, bottom{170, 200, 250, 255};  // light: no floor tint
  style_.background = top;
  style_.backdrop = {core::Backdrop::Kind::kGradient, bottom, {}};
  Cloud c;
  add_stroke(c, {-0.2f, 0.8f, 0.0f}, {0.2f, 0.8f, 0.0f}, {200, 30, 30, 255}, 200, 0.02f, 7);
  const auto centre = cam_.project({0.0f, 0.8f, 0.0f}, 1.0f);
  ASSERT_TRUE(centre);
  const int cc = int((centre->x + 1.0f) * 0.5f * kSize);
  const int cr = int((1.0f - centre->y) * 0.5f * kSize);
  for (const auto look : {SketchStyle::kGlow, SketchStyle::kPaint, SketchStyle::kLit}) {
    for (const bool cues : {false, true}) {
      SCOPED_TRACE(std::string(style_name(look)) + (cues ? " with fog and floor" : ""));
      style_.look = look;
      style_.ground.on = cues;
      style_.fog = cues ? core::Fog3D{.density = 0.8f, .start = -0.6f} : core::Fog3D{};
      const Image img = render(c);
      int at_bottom = 0;
      for (int col = 0; col < kSize; ++col) {
        ASSERT_LE(dist(img.at(col, 0), top), 3) << "top row, column " << col << " "
                                                << str(img.at(col, 0));
        at_bottom += dist(img.at(col, kSize - 1), bottom) <= 3 ? 1 : 0;
      }
      // Without a floor all of the bottom row is the bottom colour; a floor's grid lines cross
      // it, the gradient shows between them.
      EXPECT_GE(at_bottom, cues ? kSize / 2 : kSize);
      const Rgba8 mid_row = img.at(2, cr);  // beside the stroke, at its height
      EXPECT_GT(dist(img.at(cc, cr), mid_row), 30) << "the stroke shows: " << str(img.at(cc, cr));
    }
  }
}

TEST_F(Render3DTest, ImageBackgroundShowsTheImageUnderTheParticles) {
  style_.background = {0, 0, 255, 255};
  style_.backdrop = {core::Backdrop::Kind::kImage, {0, 0, 0, 255}, "test.png"};
  const Image none = render(Cloud{});
  EXPECT_EQ(none.changed_pixels(style_.background), 0) << "no image yet: the colour";
  ASSERT_TRUE(renderer_.set_background_image(200, 100, test_image()).ok());
  for (const auto look : {SketchStyle::kGlow, SketchStyle::kPaint, SketchStyle::kLit}) {
    SCOPED_TRACE(style_name(look));
    style_.look = look;
    const Image img = render(Cloud{});
    EXPECT_LE(dist(img.at(10, 10), {220, 30, 30, 255}), 2) << str(img.at(10, 10));
    EXPECT_LE(dist(img.at(kW - 10, 10), {30, 200, 60, 255}), 2) << str(img.at(kW - 10, 10));
    EXPECT_LE(dist(img.at(kW / 2, kH - 3), {20, 40, 220, 255}), 2) << "upright? "
                                                                   << str(img.at(kW / 2, kH - 3));
  }
  // A glowing particle only brightens the image under it (a screen in linear light).
  style_.look = SketchStyle::kGlow;
  Cloud c;
  c.add(cam_.target + pixel_centre_offset());
  const Image under = render(Cloud{}), lit = render(c);
  const Rgba8 a = under.at(kW / 2, kH / 2 - 1), b = lit.at(kW / 2, kH / 2 - 1);
  EXPECT_TRUE(b.r >= a.r && b.g >= a.g && b.b >= a.b) << str(a) << " -> " << str(b);
  EXPECT_GT(dist(a, b), 60) << str(a) << " -> " << str(b);
  EXPECT_EQ(lit.at(10, 10), under.at(10, 10)) << "away from it the image is unchanged";
  // Forgetting the image shows the colour again.
  ASSERT_TRUE(renderer_.set_background_image(0, 0, {}).ok());
  EXPECT_EQ(render(Cloud{}).changed_pixels(style_.background), 0);
}

TEST_F(Render3DTest, BackdropMeanStandsForTheBackgroundInFogAndFloor) {
  style_.background = {200, 100, 0, 255};
  EXPECT_EQ(renderer_.backdrop_mean(style_), style_.background) << "a colour is itself";
  style_.backdrop = {core::Backdrop::Kind::kGradient, {0, 100, 200, 255}, {}};
  EXPECT_EQ(renderer_.backdrop_mean(style_), (Rgba8{100, 100, 100, 255})) << "the middle row";
  style_.backdrop = {core::Backdrop::Kind::kImage, {0, 0, 0, 255}, "half.png"};
  EXPECT_EQ(renderer_.backdrop_mean(style_), style_.background) << "no image: the colour";
  // Two pixels: opaque white and transparent; over the colour that is half white, half colour.
  const std::vector<std::uint8_t> half{255, 255, 255, 255, 0, 0, 0, 0};
  ASSERT_TRUE(renderer_.set_background_image(2, 1, half).ok());
  const Rgba8 m = renderer_.backdrop_mean(style_);
  EXPECT_LE(dist(m, {228, 178, 128, 255}), 3) << str(m);
  EXPECT_EQ(m.a, 255);
}

}  // namespace
