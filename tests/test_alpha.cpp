// Alpha for compositing and backgrounds (issue [W2 4/8], part 3; docs/rendering.md, "Alpha
// and backgrounds"): straight alpha from the premultiplied framebuffer, the no-halo criterion
// (a transparent frame composited over white and over black equals the frame rendered on white
// and on black), the 3D light's and paint's alpha, gradient and image backgrounds (cover-fit),
// the scene's "background" forms, and the CLI: --alpha PNGs, ProRes 4444 .mov through ffprobe,
// --background, sketch scenes' gradients and images (and the pause grey over them), and bad
// input (a missing image, --alpha with .mp4) as one line, nothing written.
//
// Without any usable EGL/OpenGL 3.3 the GL tests skip; FLOWSCULPT_REQUIRE_GL=1 makes that a
// failure. Without ffprobe on PATH the .mov test skips with a message.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/frame_view.hpp"
#include "core/math.hpp"
#include "core/view.hpp"
#include "io/png.hpp"
#include "io/scene_json.hpp"
#include "io/video.hpp"
#include "render/background.hpp"
#include "render/billboard_renderer.hpp"
#include "render/gl_context_egl.hpp"
#include "render/splat_renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/files.hpp"
#include "support/pixels.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
namespace core = flowsculpt::core;
namespace io = flowsculpt::io;
namespace render = flowsculpt::render;
using core::Rgba8;
using core::Vec2;
using core::Vec3;
using flowsculpt::test::pixel_at;
using flowsculpt::test::Ran;
using flowsculpt::test::run_cli;
using flowsculpt::test::ScratchDir;

namespace {

using Pixels = std::vector<std::uint8_t>;

std::string str(Rgba8 c) { return flowsculpt::test::rgba_text(c); }

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float linear_to_srgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

/// Straight-alpha `straight` composited "over" the opaque colour `bg` in sRGB values (as image
/// viewers, browsers and display-referred compositors do), rounded to 8 bits.
Pixels over_srgb(const Pixels& straight, Rgba8 bg) {
  Pixels out(straight.size());
  const std::array<float, 3> b{float(bg.r), float(bg.g), float(bg.b)};
  for (std::size_t i = 0; i < straight.size(); i += 4) {
    const float a = float(straight[i + 3]) / 255.0f;
    for (std::size_t k = 0; k < 3; ++k)
      out[i + k] = std::uint8_t(std::lround(float(straight[i + k]) * a + b[k] * (1.0f - a)));
    out[i + 3] = 255;
  }
  return out;
}

/// Straight-alpha `straight` composited with "screen" over the opaque `bg` in sRGB values:
/// bg + (1 − bg)·colour·alpha, the blend mode for light.
Pixels screen_srgb(const Pixels& straight, Rgba8 bg) {
  Pixels out(straight.size());
  const std::array<float, 3> b{float(bg.r), float(bg.g), float(bg.b)};
  for (std::size_t i = 0; i < straight.size(); i += 4) {
    const float a = float(straight[i + 3]) / 255.0f;
    for (std::size_t k = 0; k < 3; ++k) {
      const float light = float(straight[i + k]) * a / 255.0f;
      out[i + k] = std::uint8_t(std::lround(b[k] + (255.0f - b[k]) * light));
    }
    out[i + 3] = 255;
  }
  return out;
}

/// Straight-alpha `straight` composited "over" the opaque `bg` in linear light (the straight
/// sRGB colour decoded, then premultiplied), as linear compositors do, back to sRGB.
Pixels over_linear(const Pixels& straight, Rgba8 bg) {
  Pixels out(straight.size());
  const std::array<float, 3> b{srgb_to_linear(bg.r / 255.0f), srgb_to_linear(bg.g / 255.0f),
                               srgb_to_linear(bg.b / 255.0f)};
  for (std::size_t i = 0; i < straight.size(); i += 4) {
    const float a = float(straight[i + 3]) / 255.0f;
    for (std::size_t k = 0; k < 3; ++k) {
      const float c = srgb_to_linear(float(straight[i + k]) / 255.0f) * a;
      const float lin = c + b[k] * (1.0f - a);
      out[i + k] = std::uint8_t(std::lround(255.0f * linear_to_srgb(lin)));
    }
    out[i + 3] = 255;
  }
  return out;
}

/// Largest channel difference over the pixels where `mask` has alpha in [lo, hi].
int max_diff_where(const Pixels& a, const Pixels& b, const Pixels& mask, int lo, int hi,
                   int* count = nullptr) {
  int worst = 0, n = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) {
    if (mask[i + 3] < lo || mask[i + 3] > hi) continue;
    ++n;
    for (std::size_t k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a[i + k] - b[i + k]));
  }
  if (count != nullptr) *count = n;
  return worst;
}

Pixels straight_of(Pixels premultiplied) {
  io::unpremultiply(premultiplied);
  return premultiplied;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Straight alpha from premultiplied (no GL)

TEST(Unpremultiply, RoundsKeepsOpaqueAndZeroesTransparent) {
  Pixels px{64, 32, 0, 128,     // half covered
            1, 1, 1, 3,         // faint: 85 after rounding (truncating gives 85 too)
            2, 1, 0, 3,         // 170, 85 (truncation would give 170, 85: check the next)
            100, 50, 7, 200,    // 127.5 → 128, 63.75 → 64, 8.9 → 9 (truncation: 127, 63, 8)
            200, 10, 10, 100,   // premultiplied colour above alpha: clamped to 255
            9, 9, 9, 0,         // alpha 0: colour 0
            12, 34, 56, 255};   // opaque: unchanged
  io::unpremultiply(px);
  const Pixels want{128, 64, 0,  128, 85, 85, 85, 3,  170, 85, 0,  3,   128, 64,
                    9,   200, 255, 26, 26, 100, 0,  0,  0,   0,  12, 34,  56, 255};
  EXPECT_EQ(px, want);
  // Re-premultiplying gives back the framebuffer's value to within half a level, for every
  // colour and alpha: the composite of the PNG equals the framebuffer's composite.
  int worst = 0;
  for (int a = 1; a < 256; ++a) {
    for (int c = 0; c <= a; ++c) {
      Pixels one{std::uint8_t(c), 0, 0, std::uint8_t(a)};
      io::unpremultiply(one);
      worst = std::max(worst, std::abs(int(std::lround(one[0] * a / 255.0)) - c));
    }
  }
  EXPECT_EQ(worst, 0);
}

TEST(CoverFit, CropsTheOverflowingSideAndCentres) {
  // A 2:1 image on a 4:3 frame: full height, the middle 2/3 of its width.
  auto uv = render::cover_fit(200, 100, 128, 96);
  EXPECT_NEAR(uv[0], 1.0f / 6.0f, 1e-6f);
  EXPECT_NEAR(uv[2], 5.0f / 6.0f, 1e-6f);
  EXPECT_EQ(uv[1], 0.0f);
  EXPECT_EQ(uv[3], 1.0f);
  // A tall 1:2 image on a square frame: full width, the middle half of its height.
  uv = render::cover_fit(100, 200, 64, 64);
  EXPECT_EQ(uv[0], 0.0f);
  EXPECT_EQ(uv[2], 1.0f);
  EXPECT_NEAR(uv[1], 0.25f, 1e-6f);
  EXPECT_NEAR(uv[3], 0.75f, 1e-6f);
  // Same aspect: the whole image.
  uv = render::cover_fit(640, 360, 1280, 720);
  EXPECT_EQ(uv, (std::array<float, 4>{0.0f, 0.0f, 1.0f, 1.0f}));
}

// ---------------------------------------------------------------------------------------------
// 2D: transparent frames and backgrounds

namespace {

constexpr int kW = 128;
constexpr int kH = 96;

/// A round blob of liquid (overlapping splats) and a lone drop, on a 1 m wide view.
struct Blob {
  std::vector<float> x, y;
  std::vector<std::uint32_t> rgba;
  core::View2D view;
  static constexpr float kSpacing = 0.02f;
  Blob() {
    for (float py = 0.20f; py <= 0.56f; py += kSpacing)
      for (float px = 0.25f; px <= 0.61f; px += kSpacing)
        if (std::hypot(px - 0.43f, py - 0.38f) <= 0.17f) add(px, py, {30, 140, 200, 255});
    add(0.80f, 0.50f, {230, 90, 40, 255});
    add(0.85f, 0.20f, {250, 240, 60, 160});  // a translucent drop
    view.center = {0.5f, 0.375f};
    view.width = 1.0f;
    view.pixels_w = kW;
    view.pixels_h = kH;
  }
  void add(float px, float py, Rgba8 c) {
    x.push_back(px);
    y.push_back(py);
    rgba.push_back(c.packed());
  }
  core::ParticleView2D particles() const {
    return {std::uint32_t(x.size()), x.data(), y.data(), rgba.data(), kSpacing};
  }
};

class Alpha2DTest : public flowsculpt::test::GlFixture<render::SplatRenderer2D, kW, kH> {
 protected:
  Pixels render(const core::ParticleView2D& p, const core::View2D& v,
                const core::SolidsView2D& s = {}) {
    ctx_->bind();
    renderer_.draw(p, s, v, ctx_->width(), ctx_->height());
    return read();
  }
};

}  // namespace

TEST_F(Alpha2DTest, TransparentFrameCompositesOverWhiteAndBlackWithoutHalo) {
  Blob blob;
  core::View2D v = blob.view;
  v.background = {0, 0, 0, 0};
  const Pixels premultiplied = render(blob.particles(), v);
  // Through the PNG file, as a compositing program reads it.
  const ScratchDir dir("alpha");
  const std::string path = (dir.path() / "a.png").string();
  ASSERT_TRUE(io::write_png(path, kW, kH, straight_of(premultiplied)).ok());
  auto png = io::read_png(path);
  ASSERT_TRUE(png.ok()) << png.error().message;
  const Pixels& straight = png.value().rgba;

  // Background pixels: alpha 0 and colour 0; the liquid's body: opaque.
  EXPECT_EQ(pixel_at(straight, kW, 2, 2), (Rgba8{0, 0, 0, 0}));
  EXPECT_EQ(pixel_at(straight, kW, kW - 3, kH - 3), (Rgba8{0, 0, 0, 0}));
  EXPECT_EQ(pixel_at(straight, kW, 55, 47), (Rgba8{30, 140, 200, 255}))
      << str(pixel_at(straight, kW, 55, 47));
  // The edge is soft: a ring of partly covered pixels around the blob, not a hard cut-out.
  int soft = 0;
  for (std::size_t i = 3; i < straight.size(); i += 4) soft += straight[i] > 8 && straight[i] < 247;
  EXPECT_GT(soft, 60) << "partly covered edge pixels";

  for (const Rgba8 bg : {Rgba8{255, 255, 255, 255}, Rgba8{0, 0, 0, 255}, Rgba8{90, 200, 120, 255}}) {
    core::View2D on = blob.view;
    on.background = bg;
    const Pixels direct = render(blob.particles(), on);
    const Pixels composed = over_srgb(straight, bg);
    int edge_pixels = 0;
    // The no-halo criterion: on the soft edge (and everywhere else) the composite equals the
    // frame rendered directly on that background.
    EXPECT_LE(max_diff_where(composed, direct, straight, 1, 254, &edge_pixels), 2)
        << "edge pixels on " << str(bg);
    EXPECT_GT(edge_pixels, 60);
    EXPECT_LE(max_diff_where(composed, direct, straight, 0, 255), 2) << "on " << str(bg);
  }
}

TEST_F(Alpha2DTest, SolidsAreOpaqueInATransparentFrame) {
  Blob blob;
  core::View2D v = blob.view;
  v.background = {0, 0, 0, 0};
  const std::vector<std::vector<Vec2>> polygons{{{0.62f, 0.05f}, {0.95f, 0.05f}, {0.78f, 0.3f}}};
  const Pixels img = straight_of(render({}, v, {{{0.04f, 0.04f}, {0.96f, 0.71f}}, polygons}));
  const Rgba8 wall = pixel_at(img, kW, 3, kH / 2);  // left wall, outside the container
  EXPECT_EQ(wall, render::SplatRenderer2D::kWallColor) << str(wall);
  EXPECT_EQ(pixel_at(img, kW, 100, 80), render::SplatRenderer2D::kObstacleColor);
  EXPECT_EQ(pixel_at(img, kW, 40, 40).a, 0) << "open space inside the container";
}

TEST_F(Alpha2DTest, GradientRunsFromTopToBottomColour) {
  core::View2D v = Blob().view;
  v.background = {240, 40, 20, 255};
  v.backdrop.kind = core::Backdrop::Kind::kGradient;
  v.backdrop.bottom = {20, 60, 230, 255};
  const Pixels img = render({}, v);
  auto near = [](Rgba8 got, Rgba8 want, int tol) {
    return std::abs(got.r - want.r) <= tol && std::abs(got.g - want.g) <= tol &&
           std::abs(got.b - want.b) <= tol && got.a == want.a;
  };
  EXPECT_TRUE(near(pixel_at(img, kW, 10, 0), v.background, 3)) << str(pixel_at(img, kW, 10, 0));
  EXPECT_TRUE(near(pixel_at(img, kW, 100, kH - 1), v.backdrop.bottom, 3))
      << str(pixel_at(img, kW, 100, kH - 1));
  EXPECT_TRUE(near(pixel_at(img, kW, 64, kH / 2), {130, 50, 125, 255}, 3))
      << str(pixel_at(img, kW, 64, kH / 2));
  // Every row's mean red falls from top to bottom; rows are uniform up to the ±½-level dither.
  double last = 1e9;
  for (int r = 0; r < kH; r += 8) {
    double sum = 0.0;
    int lo = 255, hi = 0;
    for (int c = 0; c < kW; ++c) {
      const int red = pixel_at(img, kW, c, r).r;
      sum += red, lo = std::min(lo, red), hi = std::max(hi, red);
    }
    EXPECT_LT(sum / kW, last) << "row " << r;
    EXPECT_LE(hi - lo, 1) << "row " << r;
    last = sum / kW;
  }
}

TEST_F(Alpha2DTest, ImageCoversTheFrameCroppedAndUpright) {
  // 200 x 100: a yellow band at the far left (cropped away on a 4:3 frame), red left half,
  // green right half, and the bottom quarter of rows blue (upright: it must land at the bottom).
  io::Image im{200, 100, Pixels(200 * 100 * 4)};
  for (int r = 0; r < im.h; ++r) {
    for (int c = 0; c < im.w; ++c) {
      Rgba8 col = c < 20 ? Rgba8{250, 230, 0, 255} : c < 100 ? Rgba8{220, 30, 30, 255}
                                                            : Rgba8{30, 200, 60, 255};
      if (r >= 75) col = {20, 40, 220, 255};
      std::copy_n(&col.r, 4, &im.rgba[(std::size_t(r) * im.w + c) * 4]);
    }
  }
  ASSERT_TRUE(renderer_.set_background_image(im.w, im.h, im.rgba).ok());
  core::View2D v = Blob().view;
  v.backdrop.kind = core::Backdrop::Kind::kImage;
  const Pixels img = render({}, v);
  EXPECT_EQ(pixel_at(img, kW, 30, 20), (Rgba8{220, 30, 30, 255}));
  EXPECT_EQ(pixel_at(img, kW, 100, 20), (Rgba8{30, 200, 60, 255}));
  EXPECT_EQ(pixel_at(img, kW, 64, kH - 4), (Rgba8{20, 40, 220, 255})) << "image upside down?";
  for (int r = 0; r < kH; ++r) {
    const Rgba8 left = pixel_at(img, kW, 0, r);
    EXPECT_FALSE(left.r > 200 && left.g > 200) << "the cropped yellow band shows at row " << r;
  }
  // Splats draw over the image; without an image the colour shows.
  Blob blob;
  const Pixels with_liquid = render(blob.particles(), v);
  EXPECT_EQ(pixel_at(with_liquid, kW, 55, 47), (Rgba8{30, 140, 200, 255}));
  ASSERT_TRUE(renderer_.set_background_image(0, 0, {}).ok());
  EXPECT_EQ(pixel_at(render({}, v), kW, 30, 20), v.background);
}

TEST_F(Alpha2DTest, ImageTransparencyShowsTheColourBehind) {
  io::Image im{2, 2, {255, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0, 255, 0, 0, 0, 0}};
  ASSERT_TRUE(renderer_.set_background_image(im.w, im.h, im.rgba).ok());
  core::View2D v = Blob().view;
  v.background = {0, 0, 255, 255};
  v.backdrop.kind = core::Backdrop::Kind::kImage;
  const Pixels img = render({}, v);
  EXPECT_EQ(pixel_at(img, kW, 3, 40), (Rgba8{255, 0, 0, 255}));      // left: opaque red
  EXPECT_EQ(pixel_at(img, kW, kW - 3, 40), (Rgba8{0, 0, 255, 255}));  // right: the colour
  // Filtering is premultiplied: the seam between them is a mix, never dark red fringes.
  for (int c = 0; c < kW; ++c) {
    const Rgba8 p = pixel_at(img, kW, c, 40);
    EXPECT_GE(p.r + p.b, 250) << "column " << c << " " << str(p);
  }
  EXPECT_FALSE(renderer_.set_background_image(3, 3, im.rgba).ok()) << "size mismatch";
}

// ---------------------------------------------------------------------------------------------
// 3D: the light's and the paint's alpha

namespace {

constexpr int k3 = 96;

class Alpha3DTest : public flowsculpt::test::GlFixture<render::BillboardRenderer, k3, k3> {
 protected:
  void SetUp() override {
    GlFixture::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    style_.diameter = 0.3f;
    // A soft cloud: a dense white core, a red and a blue stroke, faint stray particles.
    for (int i = 0; i < 40; ++i) add({0.02f * (i % 5), 1.0f + 0.02f * (i / 5), 0.0f}, {255, 255, 255, 255});
    for (int i = 0; i < 12; ++i) add({-0.6f + 0.05f * i, 0.7f, 0.1f}, {230, 40, 30, 255});
    for (int i = 0; i < 12; ++i) add({0.3f, 0.6f + 0.06f * i, -0.2f}, {40, 80, 240, 200});
    add({-0.7f, 1.5f, 0.0f}, {255, 200, 80, 60});
  }
  void add(Vec3 p, Rgba8 c) {
    x_.push_back(p.x), y_.push_back(p.y), z_.push_back(p.z), rgba_.push_back(c.packed());
    flags_.push_back(1);
  }
  Pixels render(Rgba8 background, core::SketchStyle mode) {
    style_.background = background;
    style_.look = mode;
    ctx_->bind();
    const core::ParticleView3D p{std::uint32_t(x_.size()), x_.data(), y_.data(), z_.data(),
                                 rgba_.data(), flags_.data(), 1};
    EXPECT_TRUE(renderer_.draw(p, cam_, style_, k3, k3).ok());
    return read();
  }
  render::OrbitCamera cam_;
  render::BillboardStyle style_;
  std::vector<float> x_, y_, z_;
  std::vector<std::uint32_t> rgba_;
  std::vector<std::uint8_t> flags_;
};

}  // namespace

TEST_F(Alpha3DTest, GlowAlphaGivesBackTheRenderOnBlackAndScreensOverAnything) {
  const Pixels straight = straight_of(render({0, 0, 0, 0}, core::SketchStyle::kGlow));
  EXPECT_EQ(pixel_at(straight, k3, 1, 1), (Rgba8{0, 0, 0, 0})) << "empty space is transparent";
  int soft = 0, dense = 0;
  for (std::size_t i = 0; i < straight.size(); i += 4) {
    const int a = straight[i + 3];
    soft += a > 4 && a < 200;
    dense += a >= 200;
    // Alpha is the light's brightest channel: the straight colour has a channel at 255.
    if (a >= 16) {
      ASSERT_GE(std::max({straight[i], straight[i + 1], straight[i + 2]}), 245)
          << "pixel " << i / 4 << " alpha " << a;
    }
  }
  EXPECT_GT(soft, 200) << "glow fades out";
  EXPECT_GT(dense, 10) << "the dense core is (nearly) opaque";
  // "Over" black and "screen" over black or white, in sRGB values: the frame rendered there.
  const Pixels black = render({0, 0, 0, 255}, core::SketchStyle::kGlow);
  EXPECT_LE(max_diff_where(over_srgb(straight, {0, 0, 0, 255}), black, straight, 0, 255), 1);
  EXPECT_LE(max_diff_where(screen_srgb(straight, {0, 0, 0, 255}), black, straight, 0, 255), 1);
  const Pixels white = render({255, 255, 255, 255}, core::SketchStyle::kGlow);
  EXPECT_LE(max_diff_where(screen_srgb(straight, {255, 255, 255, 255}), white, straight, 0, 255),
            1);
  // On a mid grey, screening in sRGB values only brightens, as the render (which screens in
  // linear light) does: never a dark fringe.
  const Rgba8 grey{128, 128, 128, 255};
  const Pixels on_grey = screen_srgb(straight, grey);
  for (std::size_t i = 0; i < on_grey.size(); i += 4) ASSERT_GE(on_grey[i], grey.r);
}

TEST_F(Alpha3DTest, PaintAlphaIsItsCoverage) {
  const Pixels straight = straight_of(render({0, 0, 0, 0}, core::SketchStyle::kPaint));
  EXPECT_EQ(pixel_at(straight, k3, 1, 1), (Rgba8{0, 0, 0, 0}));
  // Paint is for light backgrounds; near black, linear compositing magnifies the 8-bit
  // quantization of faint edges (docs/rendering.md), so black is not among these.
  for (const Rgba8 bg : {Rgba8{255, 255, 255, 255}, Rgba8{192, 192, 192, 255},
                         Rgba8{200, 120, 60, 255}}) {
    const Pixels direct = render(bg, core::SketchStyle::kPaint);
    int edge = 0;
    EXPECT_LE(max_diff_where(over_linear(straight, bg), direct, straight, 1, 254, &edge),
              3)
        << "over " << str(bg);
    EXPECT_GT(edge, 100);
  }
}

TEST_F(Alpha3DTest, OpaqueBackgroundsStayOpaque) {
  for (const auto mode : {core::SketchStyle::kGlow, core::SketchStyle::kPaint}) {
    const Pixels img = render({192, 192, 192, 255}, mode);
    for (std::size_t i = 3; i < img.size(); i += 4) ASSERT_EQ(img[i], 255);
  }
}

// ---------------------------------------------------------------------------------------------
// The scene's "background" forms (io)

namespace {

std::string scene_with(const std::string& background) {
  return R"({"container": {"min": [0, 0], "max": [1, 1]}, "spacing": 0.05,
  "fluid": [{"box": {"min": [0.1, 0.1], "max": [0.4, 0.4]}}],
  "view": {"size": [64, 48],
    "background": )" +
         background + "}}";
}

}  // namespace

TEST(SceneBackground, ColourGradientAndImageReadAndRoundTrip) {
  auto c = io::parse_scene(scene_with(R"("#102030")"), "c.json");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c.value().view.background, (Rgba8{0x10, 0x20, 0x30, 255}));
  EXPECT_EQ(c.value().view.backdrop.kind, core::Backdrop::Kind::kColor);

  auto g = io::parse_scene(scene_with(R"({"top": "#ff0000", "bottom": [0, 0, 255]})"), "g.json");
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_EQ(g.value().view.background, (Rgba8{255, 0, 0, 255}));
  EXPECT_EQ(g.value().view.backdrop.kind, core::Backdrop::Kind::kGradient);
  EXPECT_EQ(g.value().view.backdrop.bottom, (Rgba8{0, 0, 255, 255}));

  auto i = io::parse_scene(scene_with(R"({"image": "img/sky.jpg", "color": "#000000"})"), "i.json");
  ASSERT_TRUE(i.ok()) << i.error().message;
  EXPECT_EQ(i.value().view.backdrop.kind, core::Backdrop::Kind::kImage);
  EXPECT_EQ(i.value().view.backdrop.image, "img/sky.jpg");
  EXPECT_EQ(i.value().background_image, nullptr) << "parse_scene reads no file";

  for (const auto* f : {&c.value(), &g.value(), &i.value()}) {
    auto again = io::parse_scene(io::to_json(*f), f->path);
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_EQ(again.value().view.background, f->view.background);
    EXPECT_EQ(again.value().view.backdrop, f->view.backdrop);
  }
}

TEST(SceneBackground, BadFormsNameTheField) {
  struct Case {
    const char* background;
    const char* want;
  };
  for (const Case& k : {Case{R"({"top": "#ff0000"})", "view.background.bottom: missing"},
                        Case{R"({"top": "#ff0000", "bottom": "blue"})", "view.background.bottom"},
                        Case{R"({"image": 3})", "view.background.image: wrong type"},
                        Case{R"({"image": "a.png", "top": "#000000"})", "view.background.image"},
                        Case{R"({"color": "#000000"})", "view.background.color"},
                        Case{R"({"imgae": "a.png"})", "view.background"},
                        Case{"true", "view.background: wrong type"}}) {
    auto r = io::parse_scene(scene_with(k.background), "bad.json");
    ASSERT_FALSE(r.ok()) << k.background;
    const std::string& m = r.error().message;
    EXPECT_EQ(m.rfind("bad.json:", 0), 0u) << m;
    EXPECT_NE(m.find(k.want), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(SceneBackground, LoadSceneReadsTheImageBesideTheSceneOrNamesIt) {
  const ScratchDir dir("alpha_scene");
  fs::create_directories(dir.path() / "img");
  const Pixels px{10, 20, 30, 255, 40, 50, 60, 255};
  ASSERT_TRUE(io::write_png((dir.path() / "img" / "bg.png").string(), 2, 1, px).ok());
  const fs::path scene = dir.path() / "s.json";
  std::ofstream(scene) << scene_with(R"({"image": "img/bg.png"})");
  auto ok = io::load_scene(scene.string());
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  ASSERT_NE(ok.value().background_image, nullptr);
  EXPECT_EQ(ok.value().background_image->w, 2);
  EXPECT_EQ(ok.value().background_image->rgba, px);

  const fs::path missing = dir.path() / "m.json";
  std::ofstream(missing) << scene_with(R"({"image": "img/nope.png"})");
  auto no = io::load_scene(missing.string());
  ASSERT_FALSE(no.ok());
  const std::string& m = no.error().message;
  EXPECT_EQ(m.rfind(missing.string() + ":4:", 0), 0u) << m;  // file:line:column
  EXPECT_NE(m.find("view.background.image"), std::string::npos) << m;
  EXPECT_NE(m.find("img/nope.png"), std::string::npos) << m;
  EXPECT_NE(m.find("No such file"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;

  std::ofstream(dir.path() / "img" / "junk.jpg") << "not an image";
  const fs::path junk = dir.path() / "j.json";
  std::ofstream(junk) << scene_with(R"({"image": "img/junk.jpg"})");
  auto bad = io::load_scene(junk.string());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("cannot decode"), std::string::npos) << bad.error().message;
}

TEST(ReadImage, ReadsJpegAndPng) {
  const ScratchDir dir("alpha_jpeg");
  // A 16x8 baseline JPEG, written by ffmpeg when it is there (stb writes no JPEG reader test).
  if (!flowsculpt::test::on_path("ffmpeg")) GTEST_SKIP() << "ffmpeg not found";
  const fs::path jpg = dir.path() / "red.jpg";
  const Ran made = flowsculpt::test::run_shell(
      "ffmpeg -v error -f lavfi -i color=c=0xdc1e1e:s=16x8 -frames:v 1 -y '" + jpg.string() +
      "' 2>&1");
  ASSERT_EQ(made.code, 0) << made.output;
  auto img = io::read_image(jpg.string());
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img.value().w, 16);
  EXPECT_EQ(img.value().h, 8);
  const Rgba8 p = pixel_at(img.value().rgba, 16, 8, 4);
  EXPECT_NEAR(p.r, 220, 6) << str(p);
  EXPECT_NEAR(p.g, 30, 6) << str(p);
  EXPECT_EQ(p.a, 255);
  auto png_only = io::read_png(jpg.string());
  EXPECT_FALSE(png_only.ok()) << "read_png stays PNG only";
}

// ---------------------------------------------------------------------------------------------
// The CLI

namespace {

/// ffprobe's "key=value" lines for the first video stream of `path`, frames counted.
std::string probe(const fs::path& path) {
  return flowsculpt::test::run_shell(
             "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
             "stream=codec_name,profile,width,height,pix_fmt,nb_read_frames -of default=nw=1 '" +
             path.string() + "' 2>&1")
      .output;
}

}  // namespace

TEST(AlphaCli, RendersRgbaPngsAndProRes4444WithAlpha) {
  if (!flowsculpt::test::on_path("ffprobe"))
    GTEST_SKIP() << "ffprobe not found on PATH (Debian package ffmpeg): the .mov is not checked";
  const ScratchDir dir("alpha_cli");
  const Ran r = run_cli("render " + flowsculpt::test::scene_path("violent.json") +
                        " --frames 4 --size 96x72 --alpha --out " + (dir.path() / "f").string() +
                        " --video " + (dir.path() / "clip.mov").string());
  ASSERT_EQ(r.code, 0) << r.output;
  auto png = io::read_png((dir.path() / "f" / "frame_00003.png").string());
  ASSERT_TRUE(png.ok()) << png.error().message;
  int transparent = 0, opaque = 0, partial = 0;
  for (std::size_t i = 3; i < png.value().rgba.size(); i += 4) {
    const int a = png.value().rgba[i];
    transparent += a == 0, opaque += a == 255, partial += a > 0 && a < 255;
    if (a == 0) {
      ASSERT_EQ(png.value().rgba[i - 1] | png.value().rgba[i - 2] | png.value().rgba[i - 3], 0);
    }
  }
  EXPECT_GT(transparent, 500) << "the background is transparent";
  EXPECT_GT(opaque, 500) << "walls and liquid are opaque";
  EXPECT_GT(partial, 20) << "soft edges";

  const std::string p = probe(dir.path() / "clip.mov");
  EXPECT_NE(p.find("codec_name=prores"), std::string::npos) << p;
  EXPECT_NE(p.find("profile=4444"), std::string::npos) << p;
  EXPECT_NE(p.find("pix_fmt=yuva444p"), std::string::npos) << "an alpha pixel format: " << p;
  EXPECT_NE(p.find("width=96"), std::string::npos) << p;
  EXPECT_NE(p.find("nb_read_frames=4"), std::string::npos) << p;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"clip.mov", "f"})) << "temporary files left";

  // The alpha plane survives: ffmpeg decodes frame 3's alpha back to the PNG's, within the
  // codec's loss.
  const fs::path back = dir.path() / "back.png";
  const Ran dec = flowsculpt::test::run_shell(
      "ffmpeg -v error -i '" + (dir.path() / "clip.mov").string() +
      "' -vf 'select=eq(n\\,3)' -frames:v 1 -pix_fmt rgba -y '" + back.string() + "' 2>&1");
  ASSERT_EQ(dec.code, 0) << dec.output;
  auto decoded = io::read_png(back.string());
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  int worst = 0;
  for (std::size_t i = 3; i < decoded.value().rgba.size(); i += 4)
    worst = std::max(worst, std::abs(decoded.value().rgba[i] - png.value().rgba[i]));
  EXPECT_LE(worst, 2) << "alpha after the ProRes round trip";
}

TEST(AlphaCli, AlphaWithMp4IsOneLineNamingTheOptionAndWritesNothing) {
  const ScratchDir dir("alpha_mp4");
  const Ran r = run_cli("render " + flowsculpt::test::scene_path("violent.json") +
                        " --frames 2 --size 64x48 --alpha --out " + (dir.path() / "f").string() +
                        " --video " + (dir.path() / "clip.mp4").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("--alpha"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("MP4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(".mov"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_TRUE(dir.entries().empty()) << "nothing written";
}

namespace {

/// A sketch scene without preset, with the "background" given and the stream `commands`
/// (beside it, or null).
std::string sketch_with(const std::string& background, const std::string& commands = "null") {
  return R"({"sketch": {"volume": {"min": [-1, 0, -1], "max": [1, 2, 1]}, "commands": )" +
         commands + R"(},
  "view": {"size": [64, 48],
    "background": )" +
         background + "}}";
}

Pixels frame_png(const fs::path& path) {
  auto png = io::read_png(path.string());
  EXPECT_TRUE(png.ok()) << png.error().message;
  return png.ok() ? png.value().rgba : Pixels(64 * 64 * 4);
}

}  // namespace

TEST(AlphaCli, MissingBackgroundImageIsOneLineWithSceneFieldAndPath) {
  const ScratchDir dir("alpha_missing");
  const fs::path scene = dir.path() / "scene.json";
  // A 2D scene (the background on line 4) and a sketch scene (line 3).
  for (const auto& [text, line] :
       {std::pair{scene_with(R"({"image": "backdrops/gone.jpg"})"), ":4:"},
        std::pair{sketch_with(R"({"image": "backdrops/gone.jpg"})"), ":3:"}}) {
    std::ofstream(scene) << text;
    const Ran r = run_cli("render " + scene.string() + " --frames 1 --out " +
                          (dir.path() / "f").string() + " --video " +
                          (dir.path() / "v.mp4").string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find(scene.string() + line), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("view.background.image"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("backdrops/gone.jpg"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"scene.json"}) << "nothing written";
  }

  const Ran opt = run_cli("render " + flowsculpt::test::scene_path("violent.json") +
                          " --frames 1 --background " + (dir.path() / "no.png").string() +
                          " --out " + (dir.path() / "g").string());
  EXPECT_EQ(opt.code, 1) << opt.output;
  EXPECT_EQ(opt.output.rfind("flowsculpt render: --background: cannot read image", 0), 0u)
      << opt.output;
  EXPECT_NE(opt.output.find("no.png"), std::string::npos) << opt.output;
  EXPECT_FALSE(fs::exists(dir.path() / "g"));
}

TEST(AlphaCli, BackgroundOptionOverridesTheScene) {
  const ScratchDir dir("alpha_bg");
  const std::string scene = flowsculpt::test::scene_path("violent.json");
  // A colour, then a gradient, then an image file.
  ASSERT_EQ(run_cli("render " + scene + " --frames 1 --size 64x48 --background '#ff00ff' --out " +
                    (dir.path() / "c").string())
                .code,
            0);
  auto c = io::read_png((dir.path() / "c" / "frame_00000.png").string());
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(pixel_at(c.value().rgba, 64, 0, 0), (Rgba8{255, 0, 255, 255}));

  ASSERT_EQ(run_cli("render " + scene + " --frames 1 --size 64x48 --background '#ffffff,#000000' "
                    "--out " + (dir.path() / "g").string())
                .code,
            0);
  auto g = io::read_png((dir.path() / "g" / "frame_00000.png").string());
  ASSERT_TRUE(g.ok());
  EXPECT_GT(pixel_at(g.value().rgba, 64, 0, 0).r, 240);
  EXPECT_LT(pixel_at(g.value().rgba, 64, 0, 47).r, 15);

  const Pixels px(8 * 8 * 4, 200);  // light grey, alpha 200, over the default paper colour
  ASSERT_TRUE(io::write_png((dir.path() / "bg.png").string(), 8, 8, px).ok());
  ASSERT_EQ(run_cli("render " + scene + " --frames 1 --size 64x48 --background " +
                    (dir.path() / "bg.png").string() + " --out " + (dir.path() / "i").string())
                .code,
            0);
  auto i = io::read_png((dir.path() / "i" / "frame_00000.png").string());
  ASSERT_TRUE(i.ok());
  const Rgba8 corner = pixel_at(i.value().rgba, 64, 0, 0);
  EXPECT_NEAR(corner.r, 210, 2) << str(corner);  // 200 · 200/255 + 246 · 55/255
  EXPECT_EQ(corner.a, 255);

  const Ran both = run_cli("render " + scene + " --frames 1 --alpha --background '#000000' --out " +
                           (dir.path() / "x").string());
  EXPECT_EQ(both.code, 1);
  EXPECT_NE(both.output.find("--alpha"), std::string::npos) << both.output;
  const Ran bad = run_cli("render " + scene + " --frames 1 --background '#12345' --out " +
                          (dir.path() / "y").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.output.find("--background: expected"), std::string::npos) << bad.output;
}

TEST(AlphaCli, SketchSceneRendersWithAlpha) {
  const ScratchDir dir("alpha_sketch");
  const Ran r = run_cli("render " + flowsculpt::test::scene_path("sketch-swirl.json") +
                        " --frames 20 --size 64x64 --alpha --out " + (dir.path() / "f").string());
  ASSERT_EQ(r.code, 0) << r.output;
  auto png = io::read_png((dir.path() / "f" / "frame_00019.png").string());
  ASSERT_TRUE(png.ok()) << png.error().message;
  EXPECT_EQ(pixel_at(png.value().rgba, 64, 0, 0), (Rgba8{0, 0, 0, 0}));
  int lit = 0;
  for (std::size_t i = 3; i < png.value().rgba.size(); i += 4) lit += png.value().rgba[i] > 0;
  EXPECT_GT(lit, 0) << "the sketch shows (its stream draws within 20 frames)";

  // --background takes a gradient (or an image, below) for a sketch scene too.
  const Ran grad = run_cli("render " + flowsculpt::test::scene_path("sketch-swirl.json") +
                           " --frames 1 --size 64x64 --background '#000000,#ffffff' --out " +
                           (dir.path() / "g").string());
  ASSERT_EQ(grad.code, 0) << grad.output;
  const Pixels g = frame_png(dir.path() / "g" / "frame_00000.png");
  EXPECT_LT(pixel_at(g, 64, 0, 0).r, 6) << str(pixel_at(g, 64, 0, 0));
  EXPECT_GT(pixel_at(g, 64, 0, 63).r, 249) << str(pixel_at(g, 64, 0, 63));
}

// ---------------------------------------------------------------------------------------------
// Sketch scenes' own gradient and image backgrounds through the CLI


TEST(AlphaCli, SketchSceneGradientAndImageShowAndAlphaStaysTransparent) {
  const ScratchDir dir("alpha_sketch_bg");
  const fs::path scene = dir.path() / "grad.json";
  std::ofstream(scene) << sketch_with(R"({"top": "#ff0000", "bottom": "#0000ff"})");
  const Ran r = run_cli("render " + scene.string() + " --frames 1 --out " +
                        (dir.path() / "g").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Pixels g = frame_png(dir.path() / "g" / "frame_00000.png");
  EXPECT_GT(pixel_at(g, 64, 5, 0).r, 250) << str(pixel_at(g, 64, 5, 0));
  EXPECT_GT(pixel_at(g, 64, 5, 47).b, 250) << str(pixel_at(g, 64, 5, 47));
  EXPECT_LT(pixel_at(g, 64, 5, 47).r, 5) << str(pixel_at(g, 64, 5, 47));

  const Ran a = run_cli("render " + scene.string() + " --frames 1 --alpha --out " +
                        (dir.path() / "a").string());
  ASSERT_EQ(a.code, 0) << a.output;
  const Pixels t = frame_png(dir.path() / "a" / "frame_00000.png");
  for (const int row : {0, 24, 47})
    EXPECT_EQ(pixel_at(t, 64, 5, row), (Rgba8{0, 0, 0, 0})) << "--alpha: transparent, row " << row;

  fs::create_directories(dir.path() / "img");
  Pixels px(4 * 2 * 4, 0);  // 4 x 2: the top row green, the bottom row yellow
  for (std::size_t i = 0; i < px.size(); i += 4) {
    const bool top = i < 16;
    px[i] = top ? 0 : 250, px[i + 1] = 200, px[i + 2] = 0, px[i + 3] = 255;
  }
  ASSERT_TRUE(io::write_png((dir.path() / "img" / "bg.png").string(), 4, 2, px).ok());
  std::ofstream(dir.path() / "image.json") << sketch_with(R"({"image": "img/bg.png"})");
  const Ran i = run_cli("render " + (dir.path() / "image.json").string() + " --frames 1 --out " +
                        (dir.path() / "i").string());
  ASSERT_EQ(i.code, 0) << i.output;
  const auto near = [](Rgba8 got, Rgba8 want) {  // the linear-light round trip may round
    return std::abs(got.r - want.r) <= 1 && std::abs(got.g - want.g) <= 1 &&
           std::abs(got.b - want.b) <= 1 && got.a == want.a;
  };
  const Pixels im = frame_png(dir.path() / "i" / "frame_00000.png");
  EXPECT_TRUE(near(pixel_at(im, 64, 32, 2), {0, 200, 0, 255})) << str(pixel_at(im, 64, 32, 2));
  EXPECT_TRUE(near(pixel_at(im, 64, 32, 45), {250, 200, 0, 255})) << str(pixel_at(im, 64, 32, 45));

  // --background IMAGE over the scene's gradient.
  const Ran o = run_cli("render " + scene.string() + " --frames 1 --background " +
                        (dir.path() / "img" / "bg.png").string() + " --out " +
                        (dir.path() / "o").string());
  ASSERT_EQ(o.code, 0) << o.output;
  const Rgba8 over = pixel_at(frame_png(dir.path() / "o" / "frame_00000.png"), 64, 32, 2);
  EXPECT_TRUE(near(over, {0, 200, 0, 255})) << str(over);
}

TEST(AlphaCli, SketchScenePausedIsGreyOverAGradient) {
  const ScratchDir dir("alpha_sketch_pause");
  std::ofstream(dir.path() / "pause.jsonl") << R"({"t": 0, "cmd": "pause", "on": true})" << "\n";
  const fs::path scene = dir.path() / "paused.json";
  std::ofstream(scene) << sketch_with(R"({"top": "#ff0000", "bottom": "#0000ff"})",
                                      R"("pause.jsonl")");
  const Ran r = run_cli("render " + scene.string() + " --frames 1 --out " +
                        (dir.path() / "f").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Pixels f = frame_png(dir.path() / "f" / "frame_00000.png");
  // [seed001 §4.6]: the pause grey is a colour, not the gradient.
  for (const int row : {0, 47})
    EXPECT_EQ(pixel_at(f, 64, 5, row), render::BillboardStyle::kBackgroundPaused) << row;
}
