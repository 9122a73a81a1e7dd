// The runs behind the studio's visual tooltips (apps/studio/tip_runs.hpp), headless: the two
// values each setting's tooltip compares, that they make two different pictures, that a run
// stays within its particle budget and starts again exactly after kTipLoopSeconds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <span>
#include <string>

#include "core/hash.hpp"
#include "core/param_table.hpp"
#include "sketch3d/preset.hpp"
#include "sph2d/params.hpp"
#include "tip_runs.hpp"

namespace {

using namespace flowsculpt;
using studio::LiquidTipRun;
using studio::PreviewPair;
using studio::SketchTipRun;

constexpr double kFrame = 1.0 / 60.0;
/// A whole loop but its last frame: every gesture of the scripts (the tools start at 1 s, the
/// blow ends at 2.5 s, Scale spreads again after about 3 s).
constexpr int kFrames = int(studio::kTipLoopSeconds * 60.0) - 1;

/// What the picture shows: the active particles' positions and colours.
std::uint64_t picture(const SketchTipRun& run) {
  const core::ParticleView3D v = run.view();
  core::Hasher h;
  for (std::uint32_t i = 0; i < v.count; ++i) {
    if (v.flags && !(v.flags[i] & v.active_mask)) continue;
    h.value(v.x[i]), h.value(v.y[i]), h.value(v.z[i]), h.value(v.rgba[i]);
  }
  return h.digest();
}

std::uint64_t picture(const LiquidTipRun& run) {
  const core::ParticleView2D v = run.engine().solver().view();
  core::Hasher h;
  h.span(std::span<const float>(v.x, v.count)), h.span(std::span<const float>(v.y, v.count));
  const sph2d::ControlView c = run.engine().controls();
  h.span(c.x), h.span(c.y);
  return h.digest();
}

template <class Run>
void play(Run& run, int frames) {
  for (int k = 0; k < frames; ++k) run.advance(kFrame);
}

const core::ParamInfo& shape_row(const char* name) { return *core::find(sph2d::shape_params(), name); }
const core::ParamInfo& sketch_row(const char* name) { return *core::find(sketch3d::float_params(), name); }

TEST(TipValues, ToggleIsOffAndOnLinearIsTheRangeAndLogIsATenthAndTenTimes) {
  const PreviewPair settling = studio::preview_values(sketch_row("fluid_settling"), 0.0f);
  EXPECT_EQ(settling.low, 0.0f);
  EXPECT_EQ(settling.high, 1.0f);
  const PreviewPair turbulence = studio::preview_values(sketch_row("fluid_turbulence"), 0.5f);
  EXPECT_EQ(turbulence.low, 0.0f);
  EXPECT_EQ(turbulence.high, 1.0f);
  // (0, 20]: just inside the open end, as the slider.
  const PreviewPair fastest = studio::preview_values(sketch_row("brush_max_stroke_speed"), 2.0f);
  EXPECT_GT(fastest.low, 0.0f);
  EXPECT_LT(fastest.low, 0.01f);
  EXPECT_EQ(fastest.high, 20.0f);
  const PreviewPair pull = studio::preview_values(shape_row("attraction"), 20.0f);
  EXPECT_FLOAT_EQ(pull.low, 2.0f);
  EXPECT_FLOAT_EQ(pull.high, 200.0f);
  const PreviewPair fall = studio::preview_values(shape_row("gravity_y"), -9.81f);
  EXPECT_FLOAT_EQ(fall.low, -0.981f);
  EXPECT_FLOAT_EQ(fall.high, -98.1f);
  // Clamped to the range: ten times 500 is past 1000.
  EXPECT_EQ(studio::preview_values(shape_row("attraction"), 500.0f).high, 1000.0f);
  // 0 (automatic) against 250 steps; a signed range both ways.
  const PreviewPair spacing = studio::preview_values(shape_row("control_spacing"), 0.0f);
  EXPECT_EQ(spacing.low, 0.0f);
  EXPECT_FLOAT_EQ(spacing.high, 0.25f);
  const PreviewPair tilt = studio::preview_values(shape_row("gravity_x"), 0.0f);
  EXPECT_FLOAT_EQ(tilt.low, -25.0f);
  EXPECT_FLOAT_EQ(tilt.high, 25.0f);
}

TEST(TipValues, EveryRowsPairIsInItsRangeAndTwoValues) {
  auto check = [](const core::ParamInfo& p) {
    const PreviewPair v = studio::preview_values(p, p.def);
    EXPECT_TRUE(core::in_range(p, v.low)) << p.name << " low " << v.low;
    EXPECT_TRUE(core::in_range(p, v.high)) << p.name << " high " << v.high;
    EXPECT_NE(v.low, v.high) << p.name;
    EXPECT_LE(std::abs(v.low), std::abs(v.high)) << p.name << ": the low one is the weaker";
  };
  for (const core::ParamInfo& p : sketch3d::float_params()) check(p);
  for (const core::ParamInfo& p : sph2d::shape_params()) check(p);
}

TEST(TipRuns, EverySketchSettingsTwoValuesPaintTwoPictures) {
  // The fastest stroke acts only through modulations bound to stroke speed, and the default
  // preset binds none: its two pictures are the same (docs/studio.md says so).
  const std::set<std::string> same = {"brush_max_stroke_speed"};
  const sketch3d::Preset base;
  for (const sketch3d::FloatParam& p : sketch3d::float_params()) {
    const PreviewPair v = studio::preview_values(p, p.get(base));
    std::uint64_t pictures[2] = {};
    std::size_t counts[2] = {};
    for (int k = 0; k < 2; ++k) {
      sketch3d::Preset at = base;
      p.set(at, k ? v.high : v.low);
      auto run = SketchTipRun::create(at, p.name);
      ASSERT_TRUE(run.ok()) << p.name << ": " << run.error().message;
      play(*run.value(), kFrames);
      pictures[k] = picture(*run.value());
      counts[k] = run.value()->sketch().engine().active_count();
      EXPECT_LE(counts[k], studio::kTipSketchParticles) << p.name;
    }
    if (same.count(std::string(p.name))) {
      EXPECT_EQ(pictures[0], pictures[1]) << p.name;
    } else {
      EXPECT_NE(pictures[0], pictures[1]) << p.name << " looks the same at " << v.low << " and " << v.high;
    }
    if (p.name != "brush_density") {
      EXPECT_GT(counts[0] + counts[1], 1000u) << p.name << ": the stroke paints";
    }
  }
}

TEST(TipRuns, EveryLiquidSettingsTwoValuesMoveTheLiquidDifferently) {
  const sph2d::ShapeParams params;
  const sph2d::Physics physics;
  for (const sph2d::ShapeParam& p : sph2d::shape_params()) {
    const PreviewPair v = studio::preview_values(p, sph2d::param_value(p, params, physics));
    std::uint64_t pictures[2] = {};
    for (int k = 0; k < 2; ++k) {
      sph2d::ShapeParams at = params;
      sph2d::Physics ph = physics;
      ASSERT_TRUE(sph2d::set_param(at, ph, std::string(p.name), k ? v.high : v.low).ok()) << p.name;
      auto run = LiquidTipRun::create(at, ph, p.name);
      play(*run, kFrames);
      pictures[k] = picture(*run);
      EXPECT_GT(run->engine().solver().view().count, 200u) << "a few hundred particles";
      EXPECT_LT(run->engine().solver().view().count, 400u);
    }
    EXPECT_NE(pictures[0], pictures[1]) << p.name << " looks the same at " << v.low << " and " << v.high;
  }
}

TEST(TipRuns, AWeightlessLiquidsThicknessIsShownFallingAndItsOtherSettingsAsTheyAre) {
  sph2d::Physics weightless;
  weightless.gravity = {0.0f, 0.0f};
  std::uint64_t pictures[2] = {};
  for (int k = 0; k < 2; ++k) {
    weightless.viscosity = k ? 0.1f : 1e-6f;
    auto run = LiquidTipRun::create({}, weightless, "viscosity");
    play(*run, kFrames);
    pictures[k] = picture(*run);
    EXPECT_FLOAT_EQ(run->engine().solver().physics().gravity.y, -9.81f);
  }
  EXPECT_NE(pictures[0], pictures[1]) << "water and honey fall differently";
  auto pulled = LiquidTipRun::create({}, weightless, "attraction");
  EXPECT_EQ(pulled->engine().solver().physics().gravity.y, 0.0f) << "weightless as the scene";
}

TEST(TipRuns, ARunStartsAgainExactlyAfterItsLoop) {
  auto sketch = SketchTipRun::create({}, "tools_hand_radius");
  ASSERT_TRUE(sketch.ok());
  auto liquid = LiquidTipRun::create({}, {}, "attraction");
  const int loop = int(studio::kTipLoopSeconds / kFrame + 0.5);
  play(*sketch.value(), 80), play(*liquid, 80);
  const std::uint64_t first[2] = {picture(*sketch.value()), picture(*liquid)};
  EXPECT_GT(sketch.value()->sketch().engine().active_count(), 0u) << "the stroke was drawn by then";
  play(*sketch.value(), loop), play(*liquid, loop);
  EXPECT_EQ(picture(*sketch.value()), first[0]) << "the sketch starts again where it started";
  EXPECT_EQ(picture(*liquid), first[1]) << "the liquid starts again where it started";
}

}  // namespace
