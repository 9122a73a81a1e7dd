// The 2D looks (render/look_renderer.hpp, docs/rendering.md): a golden image per look, and what
// a person would notice — a smooth silhouette where the splats are bumpy, no grain inside the
// water, highlights that move with the liquid, water that shows what lies behind it, foam on
// fast liquid, droplets for isolated particles, premultiplied alpha over a transparent
// background — plus the one-line errors of an unknown look on the command line.
//
// Regenerate the goldens after an intended visual change with
//   FLOWSCULPT_UPDATE_GOLDEN=1 ./build/release/tests/test_render_looks
// and look at tests/golden/looks_*.png before committing them.
#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/frame_view.hpp"
#include "core/math.hpp"
#include "core/random.hpp"
#include "core/view.hpp"
#include "io/png.hpp"
#include "render/gl_context_egl.hpp"
#include "render/look_renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/files.hpp"
#include "support/golden.hpp"
#include "support/pixels.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace flowsculpt;  // NOLINT(google-build-using-namespace): core::, render::, test::
using core::Look2D, core::Rgba8, core::Vec2, test::pixel_at;

namespace {

/// Particles as the engine lends them, built in the test.
struct Liquid {
  std::vector<float> x, y, vx, vy;
  std::vector<std::uint32_t> rgba;
  float spacing = 0.02f;
  void add(Vec2 p, Rgba8 c, Vec2 v = {}) {
    x.push_back(p.x), y.push_back(p.y), vx.push_back(v.x), vy.push_back(v.y);
    rgba.push_back(c.packed());
  }
  /// A jittered lattice (±`jitter` spacings, seeded) over the points of `inside`.
  template <class Inside>
  void fill(core::Box2 bounds, Rgba8 c, float jitter, std::uint64_t seed, Inside inside,
            Vec2 v = {}) {
    core::SplitMix64 rng(seed);
    for (float py = bounds.lo.y; py <= bounds.hi.y; py += spacing) {
      for (float px = bounds.lo.x; px <= bounds.hi.x; px += spacing) {
        const Vec2 p{px + jitter * spacing * (2.0f * float(rng.uniform()) - 1.0f),
                     py + jitter * spacing * (2.0f * float(rng.uniform()) - 1.0f)};
        if (inside(p)) add(p, c, v);
      }
    }
  }
  void disc(Vec2 centre, float r, Rgba8 c, float jitter, std::uint64_t seed, Vec2 v = {}) {
    fill(
        {centre - Vec2{r, r}, centre + Vec2{r, r}}, c, jitter, seed,
        [&](Vec2 p) { return core::length(p - centre) <= r; }, v);
  }
  core::ParticleView2D view() const {
    return {
        std::uint32_t(x.size()), x.data(), y.data(), rgba.data(), spacing, vx.data(), vy.data()};
  }
};

constexpr Rgba8 kBlue{29, 78, 137, 255};
constexpr Rgba8 kCoral{231, 111, 81, 255};
constexpr Rgba8 kPaper{246, 244, 240, 255};

/// The golden scene, 192x144 px, 1 m across: a pool, a blob against an obstacle, a fast thin
/// jet and three isolated droplets, inside the container walls.
struct GoldenScene {
  static constexpr int kW = 192, kH = 144;
  Liquid liquid;
  std::vector<std::vector<Vec2>> polygons{
      {{0.42f, 0.30f}, {0.50f, 0.30f}, {0.50f, 0.70f}, {0.42f, 0.70f}}};
  core::View2D view;
  GoldenScene() {
    liquid.fill({{0.05f, 0.05f}, {0.95f, 0.22f}}, kBlue, 0.2f, 1, [](Vec2) { return true; });
    liquid.disc({0.62f, 0.48f}, 0.11f, kCoral, 0.2f, 2);
    for (int k = 0; k < 30; ++k) {  // a jet one particle wide, falling fast
      const float t = float(k) / 29.0f;
      liquid.add({0.15f + 0.12f * t, 0.62f - 0.3f * t}, kBlue, {1.0f, -3.0f});
    }
    for (Vec2 p : {Vec2{0.36f, 0.58f}, Vec2{0.40f, 0.66f}, Vec2{0.84f, 0.62f}}) {
      liquid.add(p, kBlue, {0.5f, 2.5f});
    }
    view.center = {0.5f, 0.375f};
    view.width = 1.0f;
    view.pixels_w = kW;
    view.pixels_h = kH;
    view.background = kPaper;
  }
  core::SolidsView2D solids() const { return {{{0.02f, 0.02f}, {0.98f, 0.73f}}, polygons}; }
};

class LooksTest
    : public flowsculpt::test::GlFixture<render::LookRenderer2D, GoldenScene::kW, GoldenScene::kH> {
 protected:
  std::vector<std::uint8_t> render(const Liquid& l, const core::SolidsView2D& solids,
                                   core::View2D view, Look2D look, int w, int h) {
    if (ctx_->width() != w || ctx_->height() != h) {
      EXPECT_TRUE(ctx_->resize(w, h).ok());
    }
    ctx_->bind();
    view.look = look;
    const core::Status st = renderer_.draw(l.view(), solids, view, w, h);
    EXPECT_TRUE(st.ok()) << st.error().message;
    return read();
  }
};

float luminance(Rgba8 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

/// A disc of jittered particles (radius 0.3 m, spacing 1.2 cm: 3 px) in the middle of a
/// 256x256 px, 1 m view.
struct DiscScene {
  static constexpr int kSize = 256;
  static constexpr float kRadius = 0.3f;
  Liquid liquid;
  core::View2D view;
  explicit DiscScene(Rgba8 background, Rgba8 colour = kBlue, Vec2 shift = {}) {
    liquid.spacing = 0.012f;
    liquid.disc(Vec2{0.5f, 0.5f} + shift, kRadius, colour, 0.3f, 7);
    view.center = {0.5f, 0.5f};
    view.width = 1.0f;
    view.background = background;
  }
};

/// The silhouette's roughness [px]: along 720 rays from the disc's centre, the outermost radius
/// where the alpha crosses 1/2 (bilinear), minus its own ±2.5° moving average (±3.3 px of
/// arc: what is left are bumps shorter than about two particle spacings, the grain a person
/// sees on an edge; the liquid's own wobble at larger scales stays out); the RMS of that.
double silhouette_roughness(const std::vector<std::uint8_t>& img, int size, float centre_px,
                            float radius_px) {
  auto alpha = [&](float cx, float cy) {  // bilinear, image rows from the top
    const int x0 = int(std::floor(cx)), y0 = int(std::floor(cy));
    const float fx = cx - float(x0), fy = cy - float(y0);
    auto a = [&](int x, int y) {
      x = std::clamp(x, 0, size - 1), y = std::clamp(y, 0, size - 1);
      return float(img[(std::size_t(y) * std::size_t(size) + std::size_t(x)) * 4 + 3]) / 255.0f;
    };
    return (1 - fy) * ((1 - fx) * a(x0, y0) + fx * a(x0 + 1, y0)) +
           fy * ((1 - fx) * a(x0, y0 + 1) + fx * a(x0 + 1, y0 + 1));
  };
  constexpr int kRays = 720;
  std::vector<double> r(kRays, 0.0);
  for (int k = 0; k < kRays; ++k) {
    const double th = 2.0 * 3.14159265358979 * k / kRays;
    for (float s = 1.4f * radius_px; s > 0.5f * radius_px; s -= 0.05f) {
      const float px = centre_px + s * float(std::cos(th)) - 0.5f;
      const float py = centre_px - s * float(std::sin(th)) - 0.5f;
      if (alpha(px, py) >= 0.5f) {
        r[std::size_t(k)] = s;
        break;
      }
    }
  }
  double sq = 0.0;
  for (int k = 0; k < kRays; ++k) {
    double avg = 0.0;
    for (int j = -5; j <= 5; ++j) avg += r[std::size_t((k + j + kRays) % kRays)];
    avg /= 11.0;
    sq += (r[std::size_t(k)] - avg) * (r[std::size_t(k)] - avg);
  }
  return std::sqrt(sq / kRays);
}

/// The luminance's high-frequency part inside a circle (RMS of L minus its 5x5 box mean, in
/// 8-bit levels): particle grain, speckled highlights.
double grain(const std::vector<std::uint8_t>& img, int size, float centre_px, float radius_px) {
  double sq = 0.0;
  int n = 0;
  for (int row = 2; row < size - 2; ++row) {
    for (int col = 2; col < size - 2; ++col) {
      if (std::hypot(col + 0.5f - centre_px, row + 0.5f - centre_px) > radius_px) continue;
      double box = 0.0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) box += luminance(pixel_at(img, size, col + dx, row + dy));
      const double d = luminance(pixel_at(img, size, col, row)) - box / 25.0;
      sq += d * d;
      ++n;
    }
  }
  return std::sqrt(sq / std::max(n, 1));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Golden images, one per look. Tolerance as in test_render: another Mesa version or a GPU may
// round edges and float maths a little differently; a wrong colour, shape or missing stage
// moves the mean by far more than the limit.

TEST_F(LooksTest, EachLookMatchesItsGolden) {
  const GoldenScene scene;
  struct Case {
    Look2D look;
    const char* golden;
    double mean;
    int max;
  };
  for (const Case& c :
       {Case{Look2D::kStripes, "looks_stripes", 1.0, 48}, Case{Look2D::kDye, "looks_dye", 1.5, 64},
        Case{Look2D::kWater, "looks_water", 1.5, 64}}) {
    const auto got =
        render(scene.liquid, scene.solids(), scene.view, c.look, GoldenScene::kW, GoldenScene::kH);
    SCOPED_TRACE(std::string(core::look_name(c.look)));
    flowsculpt::test::expect_matches_golden(c.golden, GoldenScene::kW, GoldenScene::kH, got,
                                            {c.mean, c.max});
  }
}

TEST_F(LooksTest, LooksAreDeterministicAndDistinct) {
  const GoldenScene scene;
  const int w = GoldenScene::kW, h = GoldenScene::kH;
  const auto water = render(scene.liquid, scene.solids(), scene.view, Look2D::kWater, w, h);
  const auto dye = render(scene.liquid, scene.solids(), scene.view, Look2D::kDye, w, h);
  EXPECT_TRUE(water == render(scene.liquid, scene.solids(), scene.view, Look2D::kWater, w, h));
  EXPECT_FALSE(water == dye);
  EXPECT_FALSE(dye == render(scene.liquid, scene.solids(), scene.view, Look2D::kStripes, w, h));
}

// ---------------------------------------------------------------------------------------------
// What a person sees.

TEST_F(LooksTest, SurfaceSilhouetteIsSmoothWhereSplatsAreBumpy) {
  // Over a transparent background the alpha is the liquid's coverage.
  const DiscScene scene(Rgba8{0, 0, 0, 0});
  const int n = DiscScene::kSize;
  const float centre = 0.5f * n, radius = DiscScene::kRadius * n;
  const double splats = silhouette_roughness(
      render(scene.liquid, {}, scene.view, Look2D::kStripes, n, n), n, centre, radius);
  const double dye = silhouette_roughness(render(scene.liquid, {}, scene.view, Look2D::kDye, n, n),
                                          n, centre, radius);
  std::printf("silhouette roughness: splats %.3f px, surface %.3f px\n", splats, dye);
  EXPECT_GT(splats, 0.3) << "the metric must see the splats' bumps";
  EXPECT_LT(dye, 0.15) << "the surface's edge is as smooth as a drawn curve";
  EXPECT_LT(dye, 0.4 * splats);
}

TEST_F(LooksTest, WaterShowsNoParticleGrain) {
  const DiscScene scene(kPaper);
  const int n = DiscScene::kSize;
  const float centre = 0.5f * n, inner = 0.8f * DiscScene::kRadius * n;
  const auto water = render(scene.liquid, {}, scene.view, Look2D::kWater, n, n);
  const double smooth = grain(water, n, centre, inner);
  // The same particles without smoothing and with a small kernel: the grain comes back, so
  // the measure can see it.
  const render::WaterStyle kept = renderer_.water_style();
  renderer_.water_style().blur_sigma = 0.0f;
  renderer_.water_style().kernel_radius = 1.0f;
  const double grainy =
      grain(render(scene.liquid, {}, scene.view, Look2D::kWater, n, n), n, centre, inner);
  renderer_.water_style() = kept;
  std::printf("interior grain: smoothed %.3f, unsmoothed %.3f levels\n", smooth, grainy);
  EXPECT_LT(smooth, 0.6);
  EXPECT_GT(grainy, 3.0 * smooth);
}

TEST_F(LooksTest, HighlightsMoveWithTheLiquid) {
  const int n = DiscScene::kSize;
  const int shift_px = 8;
  const DiscScene a(kPaper, kBlue), b(kPaper, kBlue, Vec2{float(shift_px) / n, 0.0f});
  const auto ia = render(a.liquid, {}, a.view, Look2D::kWater, n, n);
  const auto ib = render(b.liquid, {}, b.view, Look2D::kWater, n, n);
  // There is a highlight: near-white pixels on the liquid, far above its body's brightness.
  float brightest = 0.0f;
  for (int i = 0; i < n * n; ++i) {
    const Rgba8 c = pixel_at(ia, n, i % n, i / n);
    if (c.b > c.r + 8) continue;  // the paper is warm; a highlight on blue water is not
    brightest = std::max(brightest, luminance(c));
  }
  const float body = luminance(pixel_at(ia, n, n / 2, n / 2));
  EXPECT_GT(brightest, body + 60.0f) << "no highlight on the water";
  // The picture of the liquid, highlights included, moves with it: of the shifts 0..16 px,
  // the one that best maps the first render onto the second is the liquid's own.
  int best = -1;
  double best_diff = 1e30;
  for (int s = 0; s <= 16; ++s) {
    double diff = 0.0;
    for (int row = 0; row < n; ++row)
      for (int col = 16; col < n; ++col)
        diff += std::abs(luminance(pixel_at(ib, n, col, row)) -
                         luminance(pixel_at(ia, n, col - s, row)));
    if (diff < best_diff) best_diff = diff, best = s;
  }
  EXPECT_EQ(best, shift_px) << "the look did not move with the liquid";
  EXPECT_LT(best_diff / (n * (n - 16)), 1.5);
}

TEST_F(LooksTest, WaterShowsWhatLiesBehindItAndDyeCoversIt) {
  // The same light blue liquid over a light and a dark background: water lets it through,
  // dye does not.
  const int n = DiscScene::kSize;
  constexpr Rgba8 kSky{110, 170, 220, 255};
  const DiscScene light(kPaper, kSky), dark(Rgba8{30, 30, 34, 255}, kSky);
  const int col = n / 2 - 30, row = n / 2;
  auto at = [&](const DiscScene& s, Look2D look) {
    return luminance(pixel_at(render(s.liquid, {}, s.view, look, n, n), n, col, row));
  };
  EXPECT_GT(at(light, Look2D::kWater) - at(dark, Look2D::kWater), 50.0f)
      << "the background does not show through the water";
  EXPECT_NEAR(at(light, Look2D::kDye), at(dark, Look2D::kDye), 1.0f) << "dye is opaque";
  // Deep water is darker and more saturated than the thin water at its rim.
  const auto water = render(light.liquid, {}, light.view, Look2D::kWater, n, n);
  const Rgba8 deep = pixel_at(water, n, col, row);
  const Rgba8 thin = pixel_at(water, n, n / 2 - int(DiscScene::kRadius * n) + 2, row);
  auto saturation = [](Rgba8 c) {
    const float hi = std::max({c.r, c.g, c.b}), lo = std::min({c.r, c.g, c.b});
    return (hi - lo) / std::max(hi, 1.0f);
  };
  EXPECT_LT(luminance(deep), luminance(thin) - 20.0f);
  EXPECT_GT(saturation(deep), saturation(thin) + 0.1f);
}

TEST_F(LooksTest, WaterRefractsThePictureBehindItAtItsRim) {
  // Vertical stripes 6 px wide behind a disc, drawn straight into the framebuffer; the water
  // renderer takes whatever is there as the picture behind it.
  const int n = DiscScene::kSize;
  const DiscScene scene(kPaper);
  render::WaterRenderer2D water;
  ASSERT_TRUE(water.init().ok());
  auto draw = [&](float refraction) {
    if (ctx_->width() != n) {
      EXPECT_TRUE(ctx_->resize(n, n).ok());
    }
    ctx_->bind();
    glClearColor(0.95f, 0.95f, 0.95f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_SCISSOR_TEST);
    glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
    for (int x = 0; x < n; x += 12) {
      glScissor(x, 0, 6, n);
      glClear(GL_COLOR_BUFFER_BIT);
    }
    glDisable(GL_SCISSOR_TEST);
    water.style().refraction = refraction;
    EXPECT_TRUE(water.draw(scene.liquid.view(), {}, scene.view, Look2D::kWater, n, n).ok());
    std::vector<std::uint8_t> out;
    ctx_->read_rgba(out);
    return out;
  };
  const auto bent = draw(render::WaterStyle{}.refraction);
  const auto straight = draw(0.0f);
  // Mean difference in a ring just inside the edge (the rounded rim) and in the flat middle.
  auto mean_diff = [&](float r0, float r1) {
    double sum = 0.0;
    int count = 0;
    for (int row = 0; row < n; ++row) {
      for (int col = 0; col < n; ++col) {
        const float r = std::hypot(col + 0.5f - 0.5f * n, row + 0.5f - 0.5f * n);
        if (r < r0 || r >= r1) continue;
        sum += std::abs(luminance(pixel_at(bent, n, col, row)) -
                        luminance(pixel_at(straight, n, col, row)));
        ++count;
      }
    }
    return sum / std::max(count, 1);
  };
  const float edge = DiscScene::kRadius * n;
  const double rim = mean_diff(edge - 6.0f, edge - 1.0f);
  const double middle = mean_diff(0.0f, 0.5f * edge);
  std::printf("refraction: rim %.2f, middle %.2f levels\n", rim, middle);
  EXPECT_GT(rim, 15.0) << "the stripes are not bent at the rim";
  EXPECT_LT(middle, 3.0)
      << "the middle (only gently rounded) must show the stripes nearly straight";
}

TEST_F(LooksTest, BreakingLiquidFoamsAndACoherentJetStaysClear) {
  const int n = DiscScene::kSize;
  DiscScene still(kPaper), jet(kPaper), breaking(kPaper);
  core::SplitMix64 rng(3);
  for (std::size_t k = 0; k < jet.liquid.vx.size(); ++k) {
    jet.liquid.vx[k] = 4.0f;                                              // fast, all together
    breaking.liquid.vx[k] = 2.0f * (2.0f * float(rng.uniform()) - 1.0f);  // apart
    breaking.liquid.vy[k] = 2.0f * (2.0f * float(rng.uniform()) - 1.0f);
  }
  auto at = [&](const DiscScene& s) {
    return luminance(
        pixel_at(render(s.liquid, {}, s.view, Look2D::kWater, n, n), n, n / 2, n / 2 - 40));
  };
  const float l_still = at(still), l_jet = at(jet), l_breaking = at(breaking);
  EXPECT_NEAR(l_jet, l_still, 2.0f) << "fast liquid that moves as one is not foam";
  EXPECT_GT(l_breaking, l_still + 40.0f) << "liquid breaking apart should whiten with foam";
}

TEST_F(LooksTest, IsolatedParticlesShowAsDroplets) {
  Liquid one;
  one.spacing = 0.012f;
  one.add({0.5f, 0.5f}, kBlue);
  core::View2D view;
  view.center = {0.5f, 0.5f};
  view.width = 1.0f;
  view.background = kPaper;
  const int n = 64;
  for (Look2D look : {Look2D::kDye, Look2D::kWater}) {
    const auto img = render(one, {}, view, look, n, n);
    const Rgba8 c = pixel_at(img, n, n / 2, n / 2);
    EXPECT_GT(std::abs(luminance(c) - luminance(kPaper)), 30.0f)
        << core::look_name(look) << ": a lone particle vanished";
  }
}

TEST_F(LooksTest, PremultipliedOverATransparentBackground) {
  const DiscScene scene(Rgba8{0, 0, 0, 0});
  const int n = DiscScene::kSize;
  for (Look2D look : {Look2D::kDye, Look2D::kWater}) {
    const auto img = render(scene.liquid, {}, scene.view, look, n, n);
    int over = 0;
    for (int i = 0; i < n * n; ++i) {
      const Rgba8 c = pixel_at(img, n, i % n, i / n);
      over += std::max({c.r, c.g, c.b}) > c.a + 1;
    }
    EXPECT_EQ(over, 0) << core::look_name(look) << ": colour above alpha (not premultiplied)";
    EXPECT_EQ(pixel_at(img, n, 4, 4).a, 0) << "background must stay transparent";
    EXPECT_GT(pixel_at(img, n, n / 2, n / 2).a, 150) << "the liquid must be there";
  }
}

// ---------------------------------------------------------------------------------------------
// The command line.

TEST(LooksCli, RenderTakesALookAndRejectsAnUnknownOne) {
  using flowsculpt::test::run_cli;
  const flowsculpt::test::ScratchDir dir("looks");
  const std::string scene = flowsculpt::test::scene_path("pour.json");
  for (const char* look : {"stripes", "water"}) {
    const fs::path out = dir.path() / look;
    const auto r = run_cli("render " + scene + " --frames 1 --size 96x96 --look " + look +
                           " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
  }
  const auto a = flowsculpt::test::read_text((dir.path() / "stripes" / "frame_00000.png").string());
  const auto b = flowsculpt::test::read_text((dir.path() / "water" / "frame_00000.png").string());
  EXPECT_FALSE(a.empty());
  EXPECT_FALSE(b.empty());
  EXPECT_NE(a, b) << "--look water drew the same picture as the splats";

  const fs::path bad = dir.path() / "bad";
  const auto r = run_cli("render " + scene + " --frames 1 --look glass --out " + bad.string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.output,
            "flowsculpt render: --look: unknown look \"glass\" (expected stripes, dye or water)\n");
  EXPECT_FALSE(fs::exists(bad)) << "nothing may be written for a bad option";
}

TEST(LooksCli, ASceneWithAnUnknownLookIsOneLineNamingFileAndField) {
  using flowsculpt::test::run_cli;
  const flowsculpt::test::ScratchDir dir("looks");
  const std::string scene = (dir.path() / "glass.json").string();
  {
    std::ofstream f(scene);
    f << "{\"container\": {\"min\": [0, 0], \"max\": [1, 1]}, \"spacing\": 0.05,\n"
         " \"fluid\": [{\"box\": {\"min\": [0, 0], \"max\": [1, 0.3]}}],\n"
         " \"view\": {\"look\": \"glass\"}}\n";
  }
  const fs::path out = dir.path() / "out";
  const auto r = run_cli("render " + scene + " --frames 1 --out " + out.string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.output, "flowsculpt render: " + scene +
                          ":3:19: view.look: unknown look \"glass\" (expected stripes, dye or "
                          "water)\n");
  EXPECT_FALSE(fs::exists(out));
}
