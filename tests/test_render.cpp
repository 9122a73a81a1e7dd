// Offscreen rendering (EGL + SplatRenderer2D) against a golden image, MP4 export checked with
// ffprobe, and PNG round trips.
//
// Regenerate the golden image after an intended visual change with
//   FLOWSCULPT_UPDATE_GOLDEN=1 ./build/release/tests/test_render
// and look at tests/golden/splats_basic.png before committing it (support/golden.hpp).
// Without any usable EGL/OpenGL 3.3 the GL tests skip; set FLOWSCULPT_REQUIRE_GL=1 (CI on a
// machine with Mesa) to make that a failure instead.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/frame_view.hpp"
#include "core/math.hpp"
#include "core/view.hpp"
#include "io/png.hpp"
#include "io/video.hpp"
#include "render/gl_context_egl.hpp"
#include "render/splat_renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/files.hpp"
#include "support/golden.hpp"
#include "support/pixels.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using flowsculpt::core::Rgba8;
using flowsculpt::core::Vec2;
namespace core = flowsculpt::core;
namespace io = flowsculpt::io;
namespace render = flowsculpt::render;
using flowsculpt::test::pixel_at;
using flowsculpt::test::ScratchDir;

namespace {

int max_channel_diff(Rgba8 a, Rgba8 b) {
  return std::max(
      {std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

::testing::AssertionResult near_color(Rgba8 got, Rgba8 want, int tol) {
  if (max_channel_diff(got, want) <= tol) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "got (" << int(got.r) << "," << int(got.g) << "," << int(got.b) << "," << int(got.a)
         << ") want (" << int(want.r) << "," << int(want.g) << "," << int(want.b) << ","
         << int(want.a) << ") within " << tol;
}

/// The golden scene: three single particles of distinct colours, a row of five overlapping
/// same-coloured particles (a tiny liquid body), the container walls along the image edges
/// and one triangular obstacle, 128x96 px.
struct BasicScene {
  static constexpr int kW = 128;
  static constexpr int kH = 96;
  static constexpr float kSpacing = 0.075f;  // diameter 1.6 * 0.075 m = 15.4 px
  std::vector<float> x{0.2f, 0.5f, 0.8f, 0.20f, 0.26f, 0.32f, 0.38f, 0.44f};
  std::vector<float> y{0.2f, 0.2f, 0.2f, 0.52f, 0.52f, 0.52f, 0.52f, 0.52f};
  std::vector<std::uint32_t> rgba;
  std::vector<std::vector<Vec2>> polygons{{{0.58f, 0.40f}, {0.86f, 0.40f}, {0.72f, 0.64f}}};
  core::View2D view;
  static constexpr Rgba8 kRed{220, 50, 47, 255};
  static constexpr Rgba8 kGreen{60, 170, 80, 255};
  static constexpr Rgba8 kBlue{38, 110, 210, 255};
  static constexpr Rgba8 kTeal{20, 150, 160, 255};

  BasicScene() {
    rgba = {kRed.packed(),  kGreen.packed(), kBlue.packed(), kTeal.packed(),
            kTeal.packed(), kTeal.packed(),  kTeal.packed(), kTeal.packed()};
    view.center = {0.5f, 0.375f};
    view.width = 1.0f;  // 128 px per metre; world y 0..0.75 spans the 96 rows
    view.pixels_w = kW;
    view.pixels_h = kH;
  }
  core::ParticleView2D particles() const {
    return {std::uint32_t(x.size()), x.data(), y.data(), rgba.data(), kSpacing};
  }
  core::SolidsView2D solids() const { return {{{0.04f, 0.04f}, {0.96f, 0.71f}}, polygons}; }
  /// Pixel (column, row from the top) containing world point p.
  static std::array<int, 2> to_pixel(Vec2 p) {
    return {int(std::floor(p.x * 128.0f)), int(std::floor((0.75f - p.y) * 128.0f))};
  }
};

class RenderTest
    : public flowsculpt::test::GlFixture<render::SplatRenderer2D, BasicScene::kW, BasicScene::kH> {
 protected:

  std::vector<std::uint8_t> render(const core::ParticleView2D& p, const core::SolidsView2D& s,
                                   const core::View2D& v) {
    ctx_->bind();
    renderer_.draw(p, s, v, ctx_->width(), ctx_->height());
    return read();
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Rendering

TEST_F(RenderTest, ContextIsHeadlessGl33WithMsaa) {
  std::printf("GL renderer: %s, %d samples\n", ctx_->renderer_name().c_str(), ctx_->samples());
  EXPECT_FALSE(ctx_->renderer_name().empty());
  EXPECT_EQ(ctx_->width(), BasicScene::kW);
  EXPECT_EQ(ctx_->height(), BasicScene::kH);
  EXPECT_GT(ctx_->samples(), 1);
}

// Against the golden image, within the tolerance of support/golden.hpp.
TEST_F(RenderTest, BasicSceneMatchesGolden) {
  const BasicScene scene;
  const std::vector<std::uint8_t> got = render(scene.particles(), scene.solids(), scene.view);
  flowsculpt::test::expect_matches_golden("splats_basic", BasicScene::kW, BasicScene::kH, got);
}

TEST_F(RenderTest, UserVisibleColoursAreWhereTheyBelong) {
  const BasicScene scene;
  const std::vector<std::uint8_t> img = render(scene.particles(), scene.solids(), scene.view);
  const int w = BasicScene::kW;
  auto at = [&](Vec2 p) {
    const auto [col, row] = BasicScene::to_pixel(p);
    return pixel_at(img, w, col, row);
  };
  // Each particle's centre shows its own colour, fully opaque.
  EXPECT_TRUE(near_color(at({0.2f, 0.2f}), BasicScene::kRed, 1));
  EXPECT_TRUE(near_color(at({0.5f, 0.2f}), BasicScene::kGreen, 1));
  EXPECT_TRUE(near_color(at({0.8f, 0.2f}), BasicScene::kBlue, 1));
  // (The red particle sits low in the image, its mirror image row holds teal: a readback
  // that forgot to flip would fail the red check above.)
  // Between overlapping same-coloured particles the liquid is continuous: body colour, no rim.
  EXPECT_TRUE(near_color(at({0.29f, 0.52f}), BasicScene::kTeal, 1));
  EXPECT_TRUE(near_color(at({0.35f, 0.50f}), BasicScene::kTeal, 1));
  // Open space inside the container shows the background.
  EXPECT_TRUE(near_color(at({0.35f, 0.30f}), scene.view.background, 0));
  EXPECT_TRUE(near_color(at({0.65f, 0.20f}), scene.view.background, 0));
  // Solids are grey: the obstacle's interior and the container's floor and walls.
  EXPECT_TRUE(near_color(at({0.72f, 0.47f}), render::SplatRenderer2D::kObstacleColor, 0));
  EXPECT_TRUE(near_color(at({0.5f, 0.03f}), render::SplatRenderer2D::kWallColor, 0));
  EXPECT_TRUE(near_color(at({0.03f, 0.3f}), render::SplatRenderer2D::kWallColor, 0));
  EXPECT_TRUE(near_color(at({0.97f, 0.3f}), render::SplatRenderer2D::kWallColor, 0));
  EXPECT_TRUE(near_color(at({0.5f, 0.725f}), render::SplatRenderer2D::kWallColor, 0));
  // Beyond the walls lies background again.
  EXPECT_TRUE(near_color(at({0.003f, 0.3f}), scene.view.background, 0));
  // The free surface of a splat is darker than its body (the rim), and blends into the
  // background outside it.
  const Rgba8 rim = at({0.2f + 0.5f * 1.6f * BasicScene::kSpacing + 0.5f / 128.0f, 0.2f});
  EXPECT_LT(rim.r, BasicScene::kRed.r);
  EXPECT_LT(rim.g, scene.view.background.g);
}

TEST_F(RenderTest, RenderingIsDeterministic) {
  const BasicScene scene;
  const auto a = render(scene.particles(), scene.solids(), scene.view);
  render::SplatRenderer2D other;
  ASSERT_TRUE(other.init().ok());
  ctx_->bind();
  other.draw(scene.particles(), scene.solids(), scene.view, ctx_->width(), ctx_->height());
  std::vector<std::uint8_t> b;
  ctx_->read_rgba(b);
  EXPECT_TRUE(a == b) << "two renders of the same scene differ";
  EXPECT_TRUE(a == render(scene.particles(), scene.solids(), scene.view));
}

TEST_F(RenderTest, EmptySceneIsAllBackground) {
  core::View2D view;
  view.background = {30, 40, 50, 255};
  const auto img = render(core::ParticleView2D{}, core::SolidsView2D{}, view);
  for (int row = 0; row < BasicScene::kH; ++row) {
    for (int col = 0; col < BasicScene::kW; ++col) {
      ASSERT_TRUE(near_color(pixel_at(img, BasicScene::kW, col, row), view.background, 0))
          << "at " << col << "," << row;
    }
  }
}

TEST_F(RenderTest, ConcaveObstacleLeavesItsNotchOpen) {
  // A "U" opening upwards: the notch between the arms must stay background.
  const std::vector<std::vector<Vec2>> polys{{{0.2f, 0.1f},
                                              {0.8f, 0.1f},
                                              {0.8f, 0.6f},
                                              {0.6f, 0.6f},
                                              {0.6f, 0.3f},
                                              {0.4f, 0.3f},
                                              {0.4f, 0.6f},
                                              {0.2f, 0.6f}}};
  const core::SolidsView2D solids{{}, polys};
  core::View2D view;
  view.center = {0.5f, 0.375f};
  view.width = 1.0f;
  const auto img = render(core::ParticleView2D{}, solids, view);
  auto at = [&](Vec2 p) {
    const auto [col, row] = BasicScene::to_pixel(p);
    return pixel_at(img, BasicScene::kW, col, row);
  };
  const Rgba8 grey = render::SplatRenderer2D::kObstacleColor;
  EXPECT_TRUE(near_color(at({0.5f, 0.45f}), view.background, 0)) << "notch filled";
  EXPECT_TRUE(near_color(at({0.3f, 0.5f}), grey, 0)) << "left arm";
  EXPECT_TRUE(near_color(at({0.7f, 0.5f}), grey, 0)) << "right arm";
  EXPECT_TRUE(near_color(at({0.5f, 0.2f}), grey, 0)) << "base";
  EXPECT_TRUE(near_color(at({0.5f, 0.65f}), view.background, 0)) << "above";
}

TEST_F(RenderTest, ResizeChangesTheReadbackSize) {
  ASSERT_TRUE(ctx_->resize(64, 32).ok());
  const BasicScene scene;
  ctx_->bind();
  renderer_.draw(scene.particles(), scene.solids(), scene.view, 64, 32);
  std::vector<std::uint8_t> img;
  ctx_->read_rgba(img);
  EXPECT_EQ(img.size(), std::size_t(64 * 32 * 4));
  const core::Status bad = ctx_->resize(0, 32);
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(ctx_->width(), 64);  // the old framebuffer is kept
}

TEST(Triangulate, ConcaveAndClockwiseOutlinesCoverTheirArea) {
  const std::vector<Vec2> u{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  for (bool reversed : {false, true}) {
    std::vector<Vec2> poly = u;
    if (reversed) {
      std::reverse(poly.begin(), poly.end());
    }
    std::vector<std::uint32_t> tris;
    render::triangulate_polygon(poly, tris);
    ASSERT_EQ(tris.size(), 3 * (poly.size() - 2));
    double area = 0.0;
    for (std::size_t t = 0; t < tris.size(); t += 3) {
      const Vec2 a = poly[tris[t]], b = poly[tris[t + 1]], c = poly[tris[t + 2]];
      const double cr = core::cross(b - a, c - a);
      EXPECT_GT(cr, 0.0) << "triangle " << t / 3 << " not counter-clockwise";
      area += 0.5 * cr;
    }
    EXPECT_NEAR(area, 7.0, 1e-9);  // 3x3 minus the 1x2 notch
  }
}

TEST(Triangulate, DegenerateOutlinesTerminate) {
  std::vector<std::uint32_t> tris;
  render::triangulate_polygon(std::vector<Vec2>{{0, 0}, {1, 0}}, tris);
  EXPECT_TRUE(tris.empty());
  render::triangulate_polygon(std::vector<Vec2>{{0, 0}, {1, 0}, {2, 0}}, tris);
  EXPECT_TRUE(tris.empty());
  // Repeated and collinear vertices: a unit square with extra points still gives area 1.
  const std::vector<Vec2> sq{{0, 0}, {0.5f, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
  render::triangulate_polygon(sq, tris);
  double area = 0.0;
  for (std::size_t t = 0; t < tris.size(); t += 3) {
    area += 0.5 * core::cross(sq[tris[t + 1]] - sq[tris[t]], sq[tris[t + 2]] - sq[tris[t]]);
  }
  EXPECT_NEAR(area, 1.0, 1e-9);
  // A self-intersecting bow tie must not hang.
  tris.clear();
  render::triangulate_polygon(std::vector<Vec2>{{0, 0}, {1, 1}, {1, 0}, {0, 1}}, tris);
  EXPECT_LE(tris.size(), 6u);
}

// ---------------------------------------------------------------------------------------------
// MP4 export

namespace {

/// Runs a command and returns its stdout, or nullopt if it could not run or exited non-zero.
std::optional<std::string> run_capture(const std::string& cmd) {
  const flowsculpt::test::Ran r = flowsculpt::test::run_shell(cmd);
  if (r.code != 0) {
    return std::nullopt;
  }
  return r.output;
}

/// A 64x48 frame: dark blue background with a yellow square moving right by 1 px per frame.
std::vector<std::uint8_t> moving_frame(int i, int w, int h) {
  std::vector<std::uint8_t> f(std::size_t(w) * std::size_t(h) * 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool in_square = x >= 4 + i && x < 20 + i && y >= 16 && y < 32;
      std::uint8_t* p = &f[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4];
      p[0] = in_square ? 250 : 20;
      p[1] = in_square ? 210 : 30;
      p[2] = in_square ? 40 : 90;
      p[3] = 255;
    }
  }
  return f;
}

}  // namespace

TEST(Mp4Writer, WritesH264Yuv420pThatFfprobeReads) {
  if (!run_capture("ffprobe -version > /dev/null 2>&1")) {
    GTEST_SKIP() << "ffprobe not found";
  }
  const ScratchDir dir("render");
  const std::string path = (dir.path() / "clip.mp4").string();
  auto writer = io::Mp4Writer::open(path, 64, 48, 30);
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  for (int i = 0; i < 30; ++i) {
    const core::Status st = writer.value()->add_frame(moving_frame(i, 64, 48));
    ASSERT_TRUE(st.ok()) << st.error().message;
  }
  EXPECT_FALSE(fs::exists(path)) << "the final name must not exist before finish()";
  const core::Status fin = writer.value()->finish();
  ASSERT_TRUE(fin.ok()) << fin.error().message;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"clip.mp4"}) << "temporary file left over";

  const auto json = run_capture(
      "ffprobe -v error -show_entries stream=codec_name,width,height,nb_frames,pix_fmt "
      "-of json '" +
      path + "'");
  ASSERT_TRUE(json.has_value()) << "ffprobe failed on " << path;
  const nlohmann::json j = nlohmann::json::parse(*json);
  ASSERT_EQ(j.at("streams").size(), 1u) << *json;
  const auto& s = j.at("streams").at(0);
  EXPECT_EQ(s.at("codec_name"), "h264");
  EXPECT_EQ(s.at("width"), 64);
  EXPECT_EQ(s.at("height"), 48);
  EXPECT_EQ(s.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(s.at("nb_frames"), "30");

  // +faststart: the index (moov) comes before the media data, so browsers can stream it.
  std::ifstream f(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto moov = bytes.find("moov");
  const auto mdat = bytes.find("mdat");
  ASSERT_NE(moov, std::string::npos);
  ASSERT_NE(mdat, std::string::npos);
  EXPECT_LT(moov, mdat);
}

TEST(Mp4Writer, DestructorFinishesTheFile) {
  const ScratchDir dir("render");
  const std::string path = (dir.path() / "auto.mp4").string();
  {
    auto writer = io::Mp4Writer::open(path, 32, 32, 24);
    ASSERT_TRUE(writer.ok()) << writer.error().message;
    ASSERT_TRUE(writer.value()->add_frame(moving_frame(0, 32, 32)).ok());
  }
  EXPECT_TRUE(fs::exists(path));
  EXPECT_GT(fs::file_size(path), 100u);
}

TEST(Mp4Writer, RejectsOddSizesAndWrongFramesClearly) {
  const ScratchDir dir("render");
  const std::string path = (dir.path() / "odd.mp4").string();
  auto odd = io::Mp4Writer::open(path, 65, 48, 30);
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.error().message.find("odd.mp4"), std::string::npos) << odd.error().message;
  EXPECT_NE(odd.error().message.find("even"), std::string::npos) << odd.error().message;
  EXPECT_TRUE(dir.entries().empty());

  auto writer = io::Mp4Writer::open(path, 64, 48, 30);
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  const std::vector<std::uint8_t> short_frame(10);
  EXPECT_FALSE(writer.value()->add_frame(short_frame).ok());
  // No frame was accepted: finishing writes nothing and leaves no temporary file.
  EXPECT_FALSE(writer.value()->finish().ok());
  EXPECT_TRUE(dir.entries().empty());

  auto missing = io::Mp4Writer::open((dir.path() / "no/such/dir/x.mp4").string(), 64, 48, 30);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no/such/dir/x.mp4"), std::string::npos)
      << missing.error().message;
}

// ---------------------------------------------------------------------------------------------
// PNG

TEST(Png, RoundTripsEveryByte) {
  const ScratchDir dir("render");
  const int w = 37, h = 11;  // odd sizes catch stride mistakes
  std::vector<std::uint8_t> rgba(std::size_t(w) * h * 4);
  for (std::size_t i = 0; i < rgba.size(); ++i) {
    rgba[i] = std::uint8_t((i * 7919u) >> 3);
  }
  const std::string path = (dir.path() / "img.png").string();
  const core::Status st = io::write_png(path, w, h, rgba);
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"img.png"}) << "temporary file left over";
  auto back = io::read_png(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().w, w);
  EXPECT_EQ(back.value().h, h);
  EXPECT_TRUE(back.value().rgba == rgba);

  // Overwriting replaces the file completely.
  std::vector<std::uint8_t> one{1, 2, 3, 4};
  ASSERT_TRUE(io::write_png(path, 1, 1, one).ok());
  auto again = io::read_png(path);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.value().w, 1);
  EXPECT_TRUE(again.value().rgba == one);
}

TEST(Png, ErrorsNameTheFile) {
  const ScratchDir dir("render");
  const std::string path = (dir.path() / "missing_dir" / "out.png").string();
  const std::vector<std::uint8_t> px(64, 128);  // 4x4 RGBA
  const core::Status st = io::write_png(path, 4, 4, px);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find(path), std::string::npos) << st.error().message;

  const core::Status wrong = io::write_png((dir.path() / "w.png").string(), 5, 4, px);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("w.png"), std::string::npos) << wrong.error().message;
  EXPECT_TRUE(dir.entries().empty());

  auto none = io::read_png(path);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find(path), std::string::npos) << none.error().message;

  const std::string junk = (dir.path() / "junk.png").string();
  std::ofstream(junk) << "not a png";
  auto bad = io::read_png(junk);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find(junk), std::string::npos) << bad.error().message;
}
