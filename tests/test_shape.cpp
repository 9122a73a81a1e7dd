// The shape-design operators of seed 000 §4.1–§4.6, tested by what a user would see, and the
// heart demo (fig. 9) that is the main job.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include "core/parallel.hpp"
#include "core/polygon.hpp"
#include "core/random.hpp"
#include "io/command_stream.hpp"
#include "io/scene_json.hpp"
#include "session/commands.hpp"
#include "session/player.hpp"
#include "sph2d/analysis.hpp"
#include "sph2d/shape.hpp"
#include "sph2d/shape_metrics.hpp"
#include "support/canvas.hpp"
#include "support/commands.hpp"
#include "support/files.hpp"
#include "support/play.hpp"

using namespace flowsculpt;
using core::Command;
using core::CommandKind;
using core::CommandTarget;
using core::Vec2;
using test::command;
using test::on_off;
using test::play;
using test::scene_path;
using test::set_param;
using test::stroke;
using test::valued;
using test::weightless_canvas;

namespace {

/// A straight control stroke from a to b drawn at time t.
void draw_line(std::vector<Command>& out, double t, Vec2 a, Vec2 b, CommandTarget target) {
  out.push_back(stroke(t, CommandKind::kStrokeBegin, a, target));
  for (int k = 1; k <= 20; ++k) {
    const float s = float(k) / 20.0f;
    out.push_back(stroke(t, CommandKind::kStrokeExtend, a + (b - a) * s));
  }
  out.push_back(command(t, CommandKind::kStrokeEnd));
}

/// A closed polygonal stroke (lasso or outline) at time t.
void draw_loop(std::vector<Command>& out, double t, const std::vector<Vec2>& pts,
               CommandTarget target) {
  out.push_back(stroke(t, CommandKind::kStrokeBegin, pts[0], target));
  for (std::size_t k = 1; k <= pts.size(); ++k)
    out.push_back(stroke(t, CommandKind::kStrokeExtend, pts[k % pts.size()]));
  out.push_back(command(t, CommandKind::kStrokeEnd));
}

std::vector<Vec2> rect(float x0, float y0, float x1, float y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// The shape demo's scene (scenes/heart.json) played with a stream, sampled every 0.25 s of
/// simulated time as the heart bench does: the liquid as drawn (the render's pixel and splat
/// radius, sph2d/shape_metrics.hpp) against the stream's control strokes (even-odd), in the
/// phases of seed 000 fig. 9.
struct ShapeRun {
  sph2d::ShapeMetrics shaped;  ///< (a) just before the first scale command
  sph2d::ShapeMetrics ball;    ///< (c) where the scaling is narrowest
  sph2d::ShapeMetrics last;    ///< (d) the last frame
  float narrowest = 2;         ///< the control interval relative to the drawn one there
  float area_lo = 1, area_hi = 1;  ///< drawn area over the run relative to the start
  float worst_void = 0, worst_void_at = 0;  ///< largest void inside the liquid [spacing²]
  float worst_compression = 0;
  float iou0 = 0;  ///< the start's IoU with the target
  bool escaped = false, warned = false;
};

ShapeRun play_shape(const std::vector<Command>& stream) {
  ShapeRun r;
  auto scene = io::load_scene(scene_path("heart.json"));
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  if (!scene.ok()) return r;
  sph2d::ShapeEngine e(scene.value().scene);  // the shipped scene as it is: 20k, DFSPH
  const auto target_shape = session::strokes(stream, CommandTarget::kControl);
  double t_shape = -1;
  for (const Command& c : stream)
    if (c.kind == CommandKind::kScale && c.on) {
      t_shape = c.t;
      break;
    }
  const float dx = e.solver().spacing();
  const float pixel = scene.value().view.width / float(scene.value().view.pixels_w);
  const float splat = 0.5f * scene.value().view.splat_scale * dx;
  const sph2d::Raster target =
      sph2d::outline_raster(target_shape, sph2d::liquid_raster(e.solver(), pixel, splat));
  auto measure = [&] { return sph2d::shape_metrics(sph2d::liquid_raster(e.solver(), pixel, splat), target); };
  const sph2d::ShapeMetrics m0 = measure();
  r.iou0 = m0.iou;
  session::Player p(e, stream, "stream");
  for (double t = 0.25; t < scene.value().duration + 0.25; t += 0.25) {
    p.advance_to(std::min(t, double(scene.value().duration)));
    const float v = sph2d::largest_void_area(e.solver()) / (dx * dx);
    if (v > r.worst_void) r.worst_void = v, r.worst_void_at = float(t);
    r.worst_compression = std::max(r.worst_compression, sph2d::compression(e.solver()).largest);
    const sph2d::ShapeMetrics m = measure();
    r.area_lo = std::min(r.area_lo, m.area / m0.area), r.area_hi = std::max(r.area_hi, m.area / m0.area);
    if (t <= t_shape) r.shaped = m;
    if (e.scale() < r.narrowest) r.narrowest = e.scale(), r.ball = m;
  }
  r.last = measure();
  r.escaped = sph2d::count_escaped_or_invalid(e.solver()) != 0;
  r.warned = !p.warnings().empty() || !p.done();
  return r;
}

std::vector<Command> load_stream(const std::string& file) {
  auto cmds = io::load_command_stream(scene_path(file));
  EXPECT_TRUE(cmds.ok()) << cmds.error().message;
  return cmds.ok() ? cmds.value() : std::vector<Command>{};
}

/// `stream` with its first control stroke redrawn as the closed `outline` (the stroke's points,
/// as many as before, walk it once).
std::vector<Command> redrawn(std::vector<Command> stream, const std::vector<Vec2>& outline) {
  std::size_t k = 0, n = 0;
  bool open = false;
  for (const Command& c : stream) {
    if (!open && c.kind == CommandKind::kStrokeBegin && c.target == CommandTarget::kControl) open = true;
    else if (open && c.kind != CommandKind::kStrokeExtend) break;
    n += open;
  }
  open = false;
  for (Command& c : stream) {
    if (!open && c.kind == CommandKind::kStrokeBegin && c.target == CommandTarget::kControl) open = true;
    else if (open && c.kind != CommandKind::kStrokeExtend) break;
    if (open) c.point = outline[(k++ * outline.size() / (n - 1)) % outline.size()];
  }
  return stream;
}

}  // namespace

TEST(HeartDemo, PoolBecomesHeartBallAndHeartAgain) {
  // Seed 000 fig. 9 as the shipped main job: (a) the drawn heart's control particles shape the
  // striped pool into the heart; (b) they are specified with a lasso and (c) scaled together
  // until the liquid is a ball; (d) spread again, the ball deforms back into the heart.
  const std::vector<Command> stream = load_stream("heart.jsonl");
  ASSERT_GT(session::first_stroke(stream, CommandTarget::kControl).size(), 100u);
  const ShapeRun r = play_shape(stream);
  // (a) the heart, before any scaling.
  EXPECT_GE(r.shaped.inside, 0.95f);
  EXPECT_GE(r.shaped.notch, 0.70f);
  // (c) the ball, at the narrowest interval.
  EXPECT_LE(r.narrowest, 0.35f);
  EXPECT_GE(r.ball.disc_iou, 0.92f) << "best-fit disc IoU at the narrowest scaling";
  // (d) issue [W2 2/8]: the last frame is the drawn heart, cusp and tip included.
  EXPECT_GE(r.last.inside, 0.97f);
  EXPECT_GE(r.last.notch, 0.70f) << "the cusp's depth relative to the drawn heart's";
  EXPECT_LE(r.last.tip_error, 0.02f);
  EXPECT_LE(r.last.outline_mean, 0.015f);
  EXPECT_LE(r.last.outline_p95, 0.04f);
  EXPECT_GT(r.last.iou, r.iou0 + 0.1f) << "the demo must deform the pool, not start as the heart";
  // The liquid keeps its drawn area throughout, stays one filled body (no void larger than a
  // few spacings² at any quarter second: the ball's folding lobes must not trap one) and no
  // particle is compressed by more than the 1% (the solve bounds it at 0.3%).
  EXPECT_GE(r.area_lo, 0.98f);
  EXPECT_LE(r.area_hi, 1.02f);
  EXPECT_LT(r.worst_void, 4.0f) << "largest void inside the fluid [spacing²], at t = " << r.worst_void_at << " s";
  EXPECT_LT(r.worst_compression, 0.005f) << "largest compression (ρ − ρ0)/ρ0 of any particle";
  EXPECT_FALSE(r.escaped);
  EXPECT_FALSE(r.warned);
}

class ShippedShape : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedShape, SameOperatorsGiveTheDrawnShape) {
  // scenes/<shape>.jsonl is the heart's stream with the control strokes redrawn (same area and
  // centre): every other command is the heart's, at the heart's time.
  const std::vector<Command> heart = load_stream("heart.jsonl");
  const std::vector<Command> stream = load_stream(std::string(GetParam()) + ".jsonl");
  auto without_strokes = [](const std::vector<Command>& s) {
    std::vector<std::string> out;
    bool open = false;
    for (const Command& c : s) {
      if (c.kind == CommandKind::kStrokeBegin) open = c.target == CommandTarget::kControl;
      const bool stroke = open && (c.kind == CommandKind::kStrokeBegin ||
                                   c.kind == CommandKind::kStrokeExtend || c.kind == CommandKind::kStrokeEnd);
      if (c.kind == CommandKind::kStrokeEnd) open = false;
      if (!stroke) out.push_back(io::to_json_line(c));
    }
    return out;
  };
  EXPECT_EQ(without_strokes(stream), without_strokes(heart));
  const ShapeRun r = play_shape(stream);
  EXPECT_GE(r.shaped.inside, 0.95f) << "(a) before scaling";
  EXPECT_GE(r.ball.disc_iou, 0.92f) << "(c) the ball";
  EXPECT_GE(r.last.inside, 0.95f);
  EXPECT_LE(r.last.outline_p95, 0.05f) << "of the shape's width";
  if (std::string(GetParam()) == "ring") EXPECT_GE(r.last.hole_empty, 0.80f) << "the ring's hole";
  else EXPECT_LT(r.last.hole_empty, 0.0f) << "a shape without a hole has none";
  EXPECT_LT(r.worst_compression, 0.005f);
  EXPECT_FALSE(r.escaped);
  EXPECT_FALSE(r.warned);
}

INSTANTIATE_TEST_SUITE_P(HeartDemo, ShippedShape, ::testing::Values("star", "s", "ring"));

TEST(HeartDemo, AnOutlineNobodyShippedIsTheShapeTheLiquidTakes) {
  // The target is whatever the stream's control stroke draws: the heart's stream with that
  // stroke redrawn as a seeded random blob of the heart's area and centre (bumps and dents of
  // several sizes: concave and convex features nothing in the operators knows) gives the blob.
  const std::vector<Command> heart_stream = load_stream("heart.jsonl");
  const std::vector<Vec2> heart = session::first_stroke(heart_stream, CommandTarget::kControl);
  ASSERT_GT(heart.size(), 100u);
  double cx = 0, cy = 0;
  for (const Vec2 q : heart) cx += q.x, cy += q.y;
  const Vec2 centre{float(cx / heart.size()), float(cy / heart.size())};
  const float area = std::abs(core::signed_area(heart));
  // r(θ) = 1 + Σ_k a_k cos(kθ + φ_k), k = 2..6, seeded (the same blob every run).
  core::SplitMix64 rng(20261217u);
  auto uniform = [&] { return rng.uniform(); };
  float a[7] = {}, phi[7] = {};
  for (int k = 2; k <= 6; ++k) a[k] = 0.18f / float(k - 1) * (0.5f + uniform()), phi[k] = 6.2831853f * uniform();
  std::vector<Vec2> blob;
  for (int i = 0; i < 240; ++i) {
    const float th = 6.2831853f * float(i) / 240.0f;
    float r = 1.0f;
    for (int k = 2; k <= 6; ++k) r += a[k] * std::cos(float(k) * th + phi[k]);
    blob.push_back({r * std::cos(th), r * std::sin(th)});
  }
  const Vec2 c0 = core::area_centroid(blob);
  const float scale = std::sqrt(area / std::abs(core::signed_area(blob)));
  for (Vec2& q : blob) q = centre + (q - c0) * scale;
  const ShapeRun r = play_shape(redrawn(heart_stream, blob));
  EXPECT_GE(r.shaped.inside, 0.95f) << "(a) before scaling";
  EXPECT_GE(r.ball.disc_iou, 0.92f) << "(c) the ball";
  EXPECT_GE(r.last.inside, 0.95f);
  EXPECT_LE(r.last.outline_p95, 0.05f) << "of the blob's width";
  EXPECT_FALSE(r.escaped);
  EXPECT_FALSE(r.warned);
}

TEST(Replay, StreamFileReproducesTheLiveRunBitForBit) {
  // "Live": commands applied one by one as a person would, recorded; then saved, loaded and
  // replayed in a fresh engine. Both hashes must match at every command time.
  std::vector<Command> script;
  script.push_back(set_param(0.0, "control_radius", 0.04f));
  draw_line(script, 0.05, {0.3f, 0.5f}, {0.7f, 0.5f}, CommandTarget::kControl);
  script.push_back(on_off(0.1, CommandKind::kAttract, true));
  script.push_back(valued(0.2, CommandKind::kFlow, 0.2f));
  script.push_back(valued(0.3, CommandKind::kViscosityBegin, 0.01f));
  script.push_back(valued(0.35, CommandKind::kViscosity, 0.5f));
  const auto scene = weightless_canvas({{{0.35f, 0.4f}, {0.65f, 0.6f}}}, 0.008f);

  sph2d::ShapeEngine live(scene);
  session::CommandRecorder recorder;
  for (const Command& c : script) {
    live.advance_to(c.t);
    ASSERT_TRUE(live.apply(c).ok());
    ASSERT_TRUE(recorder.record(c).ok());
  }
  live.advance_to(0.6);

  const auto path = (std::filesystem::temp_directory_path() / "flowsculpt_replay.jsonl").string();
  ASSERT_TRUE(io::save_command_stream(path, recorder.commands()).ok());
  auto loaded = io::load_command_stream(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  std::filesystem::remove(path);
  sph2d::ShapeEngine replay(scene);
  play(replay, loaded.value(), 0.6);
  EXPECT_EQ(replay.state_hash(), live.state_hash());
  EXPECT_GT(live.solver().steps(), 10u);
}

TEST(Reset, ReturnsToTheInitialStateBitForBit) {
  const auto scene = weightless_canvas({{{0.35f, 0.4f}, {0.65f, 0.6f}}}, 0.008f);
  sph2d::ShapeEngine e(scene);
  const std::uint64_t initial = e.state_hash();
  std::vector<Command> s;
  draw_line(s, 0.0, {0.2f, 0.5f}, {0.8f, 0.5f}, CommandTarget::kControl);
  s.push_back(on_off(0.0, CommandKind::kAttract, true));
  s.push_back(valued(0.0, CommandKind::kFlow, 0.3f));
  s.push_back(set_param(0.0, "attraction", 50.0f));
  play(e, s, 0.3);
  ASSERT_NE(e.state_hash(), initial);
  ASSERT_TRUE(e.apply(command(e.time(), CommandKind::kReset)).ok());
  EXPECT_EQ(e.state_hash(), initial);
  EXPECT_EQ(e.control_count(), 0u);
  EXPECT_EQ(e.params().attraction, sph2d::ShapeParams{}.attraction);
}

TEST(Flow, SpeedAlongTheTrajectoryGrowsWithHandSpeed) {
  auto mean_along = [](float hand_speed) {
    sph2d::ShapeEngine e(weightless_canvas({{{0.2f, 0.45f}, {0.8f, 0.55f}}}, 0.008f));
    std::vector<Command> s;
    draw_line(s, 0.0, {0.2f, 0.5f}, {0.8f, 0.5f}, CommandTarget::kControl);  // tangent +x
    s.push_back(valued(0.0, CommandKind::kFlow, hand_speed));
    play(e, s, 0.4);
    double vx = 0;
    for (float v : e.solver().vx()) vx += v;
    return vx / e.solver().count();
  };
  const double slow = mean_along(0.05f), fast = mean_along(0.2f);
  EXPECT_GT(slow, 0.01);
  EXPECT_GT(fast, 2.0 * slow);
  EXPECT_LT(fast, 0.25);  // follows the hand, does not run away
}

TEST(Range, UnselectedFluidIsNotAttracted) {
  // Two blobs far apart; a control stroke runs past both; only blob A is selected.
  const auto scene =
      weightless_canvas({{{0.2f, 0.4f}, {0.35f, 0.6f}}, {{0.65f, 0.4f}, {0.8f, 0.6f}}}, 0.005f);
  auto blob_b_positions = [&](bool attract) {
    sph2d::ShapeEngine e(scene);
    std::vector<Command> s;
    s.push_back(set_param(0.0, "control_radius", 0.04f));
    draw_loop(s, 0.0, rect(0.1f, 0.3f, 0.45f, 0.7f), CommandTarget::kLasso);
    s.push_back(stroke(0.0, CommandKind::kSelect, {}, CommandTarget::kFluid));
    draw_line(s, 0.0, {0.1f, 0.65f}, {0.9f, 0.65f}, CommandTarget::kControl);
    s.push_back(on_off(0.0, CommandKind::kAttract, attract));
    play(e, s, 0.5);
    std::vector<float> pos;
    float a_top = 0;
    for (std::uint32_t i = 0; i < e.solver().count(); ++i) {
      if (e.solver().x()[i] > 0.5f) pos.push_back(e.solver().x()[i]), pos.push_back(e.solver().y()[i]);
      else a_top = std::max(a_top, e.solver().y()[i]);
    }
    return std::make_pair(pos, a_top);
  };
  const auto [with, a_with] = blob_b_positions(true);
  const auto [without, a_without] = blob_b_positions(false);
  ASSERT_EQ(with.size(), without.size());
  float worst = 0;
  for (std::size_t k = 0; k < with.size(); ++k) worst = std::max(worst, std::abs(with[k] - without[k]));
  // Not bit-equal: DFSPH's solve stops on the mean density error over all particles, so A's
  // motion changes B's iteration count; 10 µm is 0.2% of a particle spacing.
  EXPECT_LT(worst, 1e-5f) << "blob B moved although it is not selected";
  EXPECT_GT(a_with, a_without + 0.01f) << "the selected blob A is attracted toward the stroke";
}

TEST(Scaling, IntervalNarrowsToTheMinimumThenSpreadsAndStops) {
  sph2d::ShapeEngine e(weightless_canvas({{{0.4f, 0.4f}, {0.6f, 0.6f}}}, 0.008f));
  std::vector<Command> s;
  draw_line(s, 0.0, {0.2f, 0.3f}, {0.8f, 0.3f}, CommandTarget::kControl);
  s.push_back(on_off(0.0, CommandKind::kScale, true));
  play(e, s, 0.0);
  auto interval = [&] {  // mean distance between neighbouring control particles
    const auto c = e.controls();
    double sum = 0;
    for (std::size_t k = 1; k < c.x.size(); ++k) sum += std::hypot(c.x[k] - c.x[k - 1], c.y[k] - c.y[k - 1]);
    return sum / double(c.x.size() - 1);
  };
  const double d0 = interval();
  const auto& p = e.params();
  const double t_turn = (1.0 - p.scale_min) / p.scale_rate;
  e.advance_to(0.5 * t_turn);
  EXPECT_NEAR(interval(), d0 * (1.0 - p.scale_rate * 0.5 * t_turn), 1e-3 * d0) << "narrowing";
  e.advance_to(t_turn);
  EXPECT_NEAR(interval(), d0 * p.scale_min, 1e-3 * d0) << "the minimum interval";
  e.advance_to(t_turn + 0.4);
  const double spread = interval();
  EXPECT_NEAR(spread, d0 * (p.scale_min + p.scale_rate * 0.4), 1e-3 * d0) << "spreading again";
  ASSERT_TRUE(e.apply(on_off(e.time(), CommandKind::kScale, false)).ok());
  e.advance_to(t_turn + 1.0);
  EXPECT_NEAR(interval(), spread, 1e-6 * d0) << "stopped on command";
  EXPECT_FALSE(e.scaling());
}

TEST(ShapeControl, AClosedStrokeInsideAnotherCutsAHoleTheLiquidLeaves) {
  // Even-odd fill, as drawing programs and fonts do: a square drawn inside a drawn square is a
  // hole. Its control particles ring it from the liquid's side; the outer square's fill inside
  // it goes, and liquid in it is pushed out (sph2d/shape.cpp, ShapeEngine::confine).
  sph2d::ShapeEngine e(weightless_canvas({{{0.3f, 0.3f}, {0.7f, 0.7f}}}, 0.008f));
  std::vector<Command> s;
  s.push_back(set_param(0.0, "control_spacing", 0.03f));
  s.push_back(set_param(0.0, "control_radius", 0.05f));
  draw_loop(s, 0.0, rect(0.25f, 0.25f, 0.75f, 0.75f), CommandTarget::kControl);
  play(e, s, 0.0);
  const std::size_t filled = e.control_count();
  const auto hole = rect(0.42f, 0.42f, 0.58f, 0.58f);
  std::vector<Command> h;
  draw_loop(h, 0.0, hole, CommandTarget::kControl);
  h.push_back(on_off(0.0, CommandKind::kAttract, true));
  play(e, h, 0.0);
  const auto c = e.controls();
  std::size_t in_hole = 0;
  for (std::size_t k = 0; k < c.x.size(); ++k) in_hole += core::inside(hole, {c.x[k], c.y[k]});
  EXPECT_EQ(in_hole, 0u) << "no control particle pulls liquid into the hole";
  EXPECT_LT(e.control_count(), filled) << "the hole removed more of the outer fill than its rim adds";
  EXPECT_EQ(std::set<std::uint32_t>(c.set.begin(), c.set.end()).size(), 1u)
      << "the hole belongs to the shape it cuts (it moves and scales with it)";
  auto fraction_in_hole = [&] {
    std::size_t n = 0;
    for (std::uint32_t i = 0; i < e.solver().count(); ++i)
      n += core::inside(hole, {e.solver().x()[i], e.solver().y()[i]});
    return float(n) / float(e.solver().count());
  };
  const float before = fraction_in_hole();
  EXPECT_GT(before, 0.1f);
  e.advance_to(2.0);
  EXPECT_LT(fraction_in_hole(), 0.03f) << "the liquid leaves the hole (it held " << before << ")";
  EXPECT_EQ(sph2d::count_escaped_or_invalid(e.solver()), 0u);
}

TEST(Polygon, AreaCentroidIsTheCentreOfTheArea) {
  // An L of two unit squares and one more on top: not the vertex mean.
  const std::vector<Vec2> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const Vec2 c = core::area_centroid(l);
  EXPECT_NEAR(c.x, 5.0f / 6.0f, 1e-6f);
  EXPECT_NEAR(c.y, 5.0f / 6.0f, 1e-6f);
  std::vector<Vec2> cw(l.rbegin(), l.rend());
  EXPECT_NEAR(core::area_centroid(cw).x, 5.0f / 6.0f, 1e-6f) << "either orientation";
  const std::vector<Vec2> line = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_NEAR(core::area_centroid(line).x, 1.0f, 1e-6f) << "degenerate: the vertex mean";
}

TEST(Viscosity, HigherViscositySplashesLowerAndCalmsFaster) {
  // A column collapses against the right wall; the run-up height and the kinetic energy
  // afterwards compare a thin and a thick liquid set by the viscosity command (§4.5).
  auto run = [](float s) {
    sph2d::SceneDesc sc;
    sc.container = {{0, 0}, {0.5f, 0.4f}};
    sc.spacing = 0.006f;
    sc.physics.solver = sph2d::PressureSolver::kDfsph;
    sc.blocks.push_back({{{0.0f, 0.0f}, {0.12f, 0.24f}}});
    sph2d::ShapeEngine e(sc);
    std::vector<Command> cmds{valued(0.0, CommandKind::kViscosityBegin, 0.05f),
                              valued(0.0, CommandKind::kViscosity, s)};
    play(e, cmds, 0.0);
    float run_up = 0;
    for (double t = 0.02; t <= 0.8; t += 0.02) {
      e.advance_to(t);
      for (std::uint32_t i = 0; i < e.solver().count(); ++i)
        if (e.solver().x()[i] > 0.45f) run_up = std::max(run_up, e.solver().y()[i]);
    }
    e.advance_to(1.2);
    return std::make_pair(run_up, sph2d::kinetic_energy(e.solver()));
  };
  const auto [thin_up, thin_ke] = run(0.002f);  // ν = 1e-4 m²/s
  const auto [thick_up, thick_ke] = run(1.0f);  // ν = 0.05 m²/s
  EXPECT_LT(thick_up, 0.8f * thin_up) << "run-up height [m]";
  EXPECT_LT(thick_ke, 0.5 * thin_ke) << "kinetic energy after 1.2 s [J/m]";
}

TEST(Touch, NoFluidInsideTheHandAfterContact) {
  sph2d::ShapeEngine e(weightless_canvas({{{0.3f, 0.3f}, {0.7f, 0.6f}}}, 0.006f));
  // A hand outline pushed down into the fluid over 0.5 s.
  std::vector<Command> s;
  for (int k = 0; k <= 25; ++k) {
    Command c = on_off(0.02 * k, CommandKind::kTouch, true);
    const float y = 0.75f - 0.012f * k;
    c.points = {{0.45f, y}, {0.55f, y}, {0.57f, y + 0.12f}, {0.43f, y + 0.12f}};
    s.push_back(c);
  }
  play(e, s, 0.5);
  e.advance_to(0.6);
  const std::vector<Vec2> hand = s.back().points;
  std::uint32_t inside = 0;
  for (std::uint32_t i = 0; i < e.solver().count(); ++i)
    inside += core::inside(hand, {e.solver().x()[i], e.solver().y()[i]});
  EXPECT_EQ(inside, 0u);
  // Every particle finite and in the box (a NaN position is never "inside" the hand).
  EXPECT_EQ(sph2d::count_escaped_or_invalid(e.solver()), 0u);
  float min_y = 1;  // the hand really went into the fluid's former place
  for (Vec2 p : hand) min_y = std::min(min_y, p.y);
  EXPECT_LT(min_y, 0.5f);
  ASSERT_TRUE(e.apply(on_off(e.time(), CommandKind::kTouch, false)).ok());
  EXPECT_FALSE(e.solver().has_moving_obstacle());
}

TEST(Commands, InapplicableCommandsAreRefusedWithAReason) {
  sph2d::ShapeEngine e(weightless_canvas({{{0.4f, 0.4f}, {0.6f, 0.6f}}}, 0.01f));
  const std::uint64_t before = e.state_hash();
  auto err = [&](const Command& c) {
    auto st = e.apply(c);
    return st.ok() ? std::string() : st.error().message;
  };
  EXPECT_EQ(err(stroke(0, CommandKind::kSelect, {}, CommandTarget::kFluid)),
            "select: no range drawn (draw a lasso first)");
  EXPECT_EQ(err(on_off(0, CommandKind::kScale, true)), "scale: no control particles drawn");
  EXPECT_EQ(err(valued(0, CommandKind::kViscosity, 0.5f)),
            "viscosity: no viscosity_begin before it");
  EXPECT_EQ(err(command(0, CommandKind::kStrokeExtend)), "stroke_extend: no stroke begun");
  EXPECT_EQ(err(set_param(0, "scale_min", 2.0f)), "scale_min: must be in [0.05, 1], got 2");
  EXPECT_NE(err(set_param(0, "gravity", 1.0f)).find("unknown parameter \"gravity\""),
            std::string::npos);
  EXPECT_EQ(e.state_hash(), before);  // refused commands change nothing
}

// Blowing on the liquid (seed 001 §4.5.2, eq. 3 in 2D): a kBlow Command's cone pushes the
// fluid inside it away from the apex and leaves the fluid well outside it alone.
namespace {

struct Polar {
  float dist, angle;  // from the apex [m], to the axis [rad]
};
Polar polar(Vec2 p, Vec2 apex, Vec2 axis) {
  const Vec2 d = p - apex;
  const float r = core::length(d);
  return {r, std::acos(std::clamp((d.x * axis.x + d.y * axis.y) / r, -1.0f, 1.0f))};
}

Command blow(double t, float level, Vec2 apex, Vec2 axis) {
  Command c = valued(t, CommandKind::kBlow, level);
  c.position = {apex.x, apex.y, 0.0f};
  c.direction = {axis.x, axis.y, 0.0f};
  return c;
}

}  // namespace

TEST(Blow, ConePushesFluidAwayFromTheApexInsideAndNotOutside) {
  const Vec2 apex{0.5f, 0.3f}, axis{0.0f, 1.0f};
  sph2d::ShapeEngine e(weightless_canvas({{{0.1f, 0.35f}, {0.9f, 0.55f}}}, 0.01f));
  // Where each particle (by id) started.
  std::vector<Vec2> start(e.solver().count());
  for (std::uint32_t i = 0; i < e.solver().count(); ++i)
    start[e.solver().id()[i]] = {e.solver().x()[i], e.solver().y()[i]};
  std::vector<Command> s{set_param(0.0, "blow_range", 0.6f), blow(0.0, 1.0f, apex, axis)};
  play(e, s, 0.25);
  EXPECT_EQ(e.blow_level(), 1.0f);
  double inside_out = 0, outside_move = 0;
  int inside = 0, outside = 0;
  for (std::uint32_t i = 0; i < e.solver().count(); ++i) {
    const Vec2 p0 = start[e.solver().id()[i]], p1{e.solver().x()[i], e.solver().y()[i]};
    const Polar a = polar(p0, apex, axis);
    if (a.angle < 0.25f && a.dist < 0.2f) {  // well inside the 30° half angle, within range
      ++inside;
      inside_out += polar(p1, apex, axis).dist - a.dist;  // moved away from the apex
    } else if (a.angle > 1.0f) {  // ≥ 57°: far outside the cone
      ++outside;
      outside_move += core::length(p1 - p0);
    }
  }
  ASSERT_GT(inside, 50);
  ASSERT_GT(outside, 50);
  inside_out /= inside, outside_move /= outside;
  std::printf("blow: inside moved %.4f m away from the apex, outside moved %.4f m\n", inside_out,
              outside_move);
  EXPECT_GT(inside_out, 0.02) << "fluid inside the cone is pushed away from the apex";
  EXPECT_LT(outside_move, 0.2 * inside_out) << "fluid well outside the cone stays";

  // Level 0 stops it; without blowing the canvas stays at rest.
  ASSERT_TRUE(e.apply(blow(e.time(), 0.0f, apex, axis)).ok());
  EXPECT_EQ(e.blow_level(), 0.0f);
  sph2d::ShapeEngine calm(weightless_canvas({{{0.1f, 0.35f}, {0.9f, 0.55f}}}, 0.01f));
  play(calm, {}, 0.25);
  float vmax = 0;
  for (float v : calm.solver().vy()) vmax = std::max(vmax, std::abs(v));
  EXPECT_LT(vmax, 0.01f);
}

TEST(Blow, FartherFluidIsPushedLessAndReplayIsBitIdentical) {
  const Vec2 apex{0.5f, 0.1f}, axis{0.0f, 1.0f};
  auto run = [&](float range) {
    // Two small blobs on the axis, 0.1–0.16 m and 0.4–0.46 m from the apex.
    sph2d::ShapeEngine e(weightless_canvas(
        {{{0.47f, 0.2f}, {0.53f, 0.26f}}, {{0.47f, 0.5f}, {0.53f, 0.56f}}}, 0.005f));
    std::vector<Command> s{set_param(0.0, "blow_range", range), blow(0.0, 1.0f, apex, axis),
                           blow(0.1, 2.0f, apex, {0.1f, 1.0f}), blow(0.2, 0.0f, apex, axis)};
    play(e, s, 0.04);
    double near_vy = 0, far_vy = 0;
    int nn = 0, nf = 0;
    for (std::uint32_t i = 0; i < e.solver().count(); ++i) {
      if (e.solver().y()[i] < 0.45f) near_vy += e.solver().vy()[i], ++nn;
      else far_vy += e.solver().vy()[i], ++nf;
    }
    play(e, s, 0.3);
    return std::tuple{near_vy / nn, far_vy / nf, e.state_hash()};
  };
  const auto [near_vy, far_vy, hash] = run(0.6f);
  std::printf("blow: near blob %.3f m/s, far blob %.3f m/s\n", near_vy, far_vy);
  EXPECT_GT(near_vy, 0.2);
  // Eq. 3's distance weight: (1 − 0.13/0.6)/(1 − 0.43/0.6) ≈ 2.8.
  EXPECT_GT(near_vy, 1.8 * far_vy) << "eq. 3 falls off with distance from the apex";
  EXPECT_GT(far_vy, 0.02);
  EXPECT_EQ(std::get<2>(run(0.6f)), hash) << "the same Commands replay bit for bit";
  core::set_thread_count(1);
  EXPECT_EQ(std::get<2>(run(0.6f)), hash) << "one thread gives the same bits";
  core::set_thread_count(0);
  EXPECT_NE(std::get<2>(run(0.5f)), hash) << "the range changes the run";
}

TEST(Blow, BadBlowCommandsAreRefused) {
  sph2d::ShapeEngine e(weightless_canvas({{{0.4f, 0.4f}, {0.6f, 0.6f}}}, 0.01f));
  const std::uint64_t before = e.state_hash();
  Command c = blow(0, 1.0f, {0.5f, 0.1f}, {0.0f, 0.0f});
  c.direction = {0, 0, -1};  // a 3D axis with no x, y part
  EXPECT_EQ(e.apply(c).error().message, "blow: the cone axis (dir) has no x, y component");
  EXPECT_EQ(e.apply(set_param(0, "blow_range", 0.0f)).error().message,
            "blow_range: must be in [0.01, 100] m, got 0");
  EXPECT_EQ(e.state_hash(), before);
}
