// The 3D sketch driven by Commands (seed 001 §4): what a user does with the brush, hand,
// blow, eraser, freeze, pause, presets and parameters, and that a replay of the same
// Commands gives the same sketch, bit for bit, with one or two threads.
#include <gtest/gtest.h>

#include <numbers>
#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "session/player.hpp"
#include "sketch3d/sketch.hpp"
#include "support/commands.hpp"
#include "support/sketch.hpp"

namespace {

using flowsculpt::core::Command;
using flowsculpt::core::CommandKind;
using flowsculpt::core::Vec3;
using namespace flowsculpt::sketch3d;
using namespace flowsculpt::test;

/// A hand, eraser or pause switched on or off, at `pos` [m].
Command tool(CommandKind kind, double t, bool on, Vec3 pos = {}) {
  Command c = flowsculpt::test::on_off(t, kind, on);
  c.position = pos;
  return c;
}

/// A horizontal stroke from x = -0.4 to 0.4 at y = 1, sampled at 60 Hz over 0.5 s.
std::vector<Command> stroke(double t0) {
  std::vector<Command> s;
  for (int k = 0; k <= 30; ++k) {
    const double t = t0 + k / 60.0;
    s.push_back(brush(t, k == 0 ? CommandKind::kBrushBegin : CommandKind::kBrushExtend,
                      {-0.4f + 0.8f * float(k) / 30.0f, 1.0f, 0.0f}));
  }
  s.push_back(brush(t0 + 0.5, CommandKind::kBrushEnd, {}));
  return s;
}

Vec3 centroid(const Sketch& s) {
  const Particles& p = s.engine().particles();
  double x = 0, y = 0, z = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    x += p.x[i], y += p.y[i], z += p.z[i], ++n;
  }
  return n ? Vec3{float(x / n), float(y / n), float(z / n)} : Vec3{};
}

TEST(Sketch, AStrokeEmitsDensityCubedParticlesPerMetre) {
  Sketch s = make_sketch();
  flowsculpt::session::Player play(s, stroke(0.0), "stroke");
  play.advance_to(0.6);
  EXPECT_TRUE(play.warnings().empty());
  const float density = s.settings().brush.density;
  const double expected = std::pow(density, 3.0) * 0.8;  // n = f³·‖p1 − p0‖ over 0.8 m
  EXPECT_NEAR(double(s.engine().active_count()), expected, 0.02 * expected);
}

TEST(Sketch, ReplayGivesTheSameSketchWithOneOrTwoThreads) {
  std::vector<Command> cmds = stroke(0.0);
  cmds.push_back(tool(CommandKind::kHand, 0.6, true, {0, 1, 0.3f}));
  for (int k = 1; k <= 20; ++k) cmds.push_back(tool(CommandKind::kHand, 0.6 + k / 60.0, true,
                                                    {0, 1, 0.3f - 0.03f * k}));
  cmds.push_back(tool(CommandKind::kHand, 1.0, false));
  Command blow;
  blow.t = 1.1, blow.kind = CommandKind::kBlow, blow.value = 1.0f;
  blow.position = {0, 1, 1}, blow.direction = {0, 0, -1};
  cmds.push_back(blow);
  std::uint64_t hashes[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Sketch s = make_sketch();
    flowsculpt::session::Player play(s, cmds, "replay");
    play.advance_to(2.0);
    hashes[threads - 1] = s.state_hash();
  }
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(hashes[0], hashes[1]);
  Sketch again = make_sketch();
  flowsculpt::session::Player play(again, cmds, "replay");
  play.advance_to(2.0);
  EXPECT_EQ(again.state_hash(), hashes[0]);
}

TEST(Sketch, HandCommandsPushTheStrokeTheWayTheHandMoves) {
  Preset still;
  still.fluid.diffusion_speed = 0.0f;  // no noise: only the hand moves particles
  Sketch s = make_sketch(small_volume(), still);
  flowsculpt::session::Player(s, stroke(0.0), "stroke").advance_to(0.6);
  const Vec3 before = centroid(s);
  std::vector<Command> push;
  for (int k = 0; k <= 30; ++k)  // sweep the hand through the stroke along +y
    push.push_back(tool(CommandKind::kHand, 0.6 + k / 60.0, true, {0, 0.85f + 0.01f * k, 0}));
  push.push_back(tool(CommandKind::kHand, 1.2, false));
  flowsculpt::session::Player(s, push, "push").advance_to(2.0);
  const Vec3 after = centroid(s);
  EXPECT_GT(after.y - before.y, 0.005f) << "the hand moved up through the stroke";
  EXPECT_LT(std::fabs(after.z - before.z), 0.5f * (after.y - before.y));
}

TEST(Sketch, EraserCommandRemovesWhatItTouchesAndPauseFreezesTime) {
  Preset still;
  still.fluid.diffusion_speed = 0.0f;
  Sketch s = make_sketch(small_volume(), still);
  std::vector<Command> cmds = {tool(CommandKind::kPause, 0.0, true)};
  for (const Command& c : stroke(0.0)) cmds.push_back(c);  // drawing works while paused
  cmds.push_back(tool(CommandKind::kErase, 0.6, true, {0.4f, 1.0f, 0.0f}));
  cmds.push_back(tool(CommandKind::kErase, 0.7, false));
  flowsculpt::session::Player(s, cmds, "erase").advance_to(1.0);
  const Particles& p = s.engine().particles();
  const float r = s.settings().tools.eraser_radius;
  std::size_t inside = 0, active = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    ++active;
    const Vec3 d = Vec3{p.x[i], p.y[i], p.z[i]} - Vec3{0.4f, 1.0f, 0.0f};
    if (flowsculpt::core::length(d) <= r) ++inside;
  }
  EXPECT_GT(active, 1000u);
  EXPECT_EQ(inside, 0u);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.vx[i], 0.0f);  // paused: no motion
}

TEST(Sketch, ParametersAndPresetsChangeTheSettingsOrAreRefusedByName) {
  Sketch s = make_sketch();
  EXPECT_TRUE(s.apply(set_param(0, "brush_size", 0.05f)).ok());
  EXPECT_FLOAT_EQ(s.settings().brush.size, 0.05f);
  EXPECT_TRUE(s.apply(set_param(0, "fluid_turbulence", 0.8f)).ok());
  EXPECT_FLOAT_EQ(s.engine().params().noise.persistence, 0.8f);
  EXPECT_TRUE(s.apply(set_param(0, "fluid_settling", 1.0f)).ok());
  EXPECT_TRUE(s.engine().params().settling);
  auto bad = s.apply(set_param(0, "brush_sise", 0.05f));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("unknown parameter \"brush_sise\""), std::string::npos);
  auto range = s.apply(set_param(0, "brush_size", 7.0f));
  ASSERT_FALSE(range.ok());
  // Named as the Command names it (the parameter table's row, docs/parameters.md).
  EXPECT_NE(range.error().message.find("brush_size: must be in (0, 1] m, got 7"), std::string::npos) << range.error().message;
  EXPECT_FLOAT_EQ(s.settings().brush.size, 0.05f) << "a refused value changes nothing";

  Command preset;
  preset.kind = CommandKind::kPreset, preset.name = "honey";
  EXPECT_FALSE(s.apply(preset).ok()) << "no loader: refused";
  Preset honey;
  honey.brush.damping = 0.9f;
  s.set_preset_loader([&](const std::string& name) -> flowsculpt::core::Result<Preset> {
    if (name == "honey") return honey;
    return flowsculpt::core::Error{"presets/" + name + ".json: cannot open file"};
  });
  EXPECT_TRUE(s.apply(preset).ok());
  EXPECT_FLOAT_EQ(s.settings().brush.damping, 0.9f);
  preset.name = "tar";
  auto missing = s.apply(preset);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, "preset: presets/tar.json: cannot open file");
}

TEST(Sketch, RefusesCommandsThatDoNotApplyAndKeepsTheSketch) {
  Sketch s = make_sketch();
  flowsculpt::session::Player(s, stroke(0.0), "stroke").advance_to(0.6);
  const std::size_t n = s.engine().active_count();
  auto extend = s.apply(brush(0.7, CommandKind::kBrushExtend, {0, 1, 0}));
  ASSERT_FALSE(extend.ok());
  EXPECT_EQ(extend.error().message, "brush_extend: no brush stroke open (brush_begin first)");
  Command attract;
  attract.kind = CommandKind::kAttract, attract.on = true;
  EXPECT_FALSE(s.apply(attract).ok());
  EXPECT_EQ(s.engine().active_count(), n);
}

TEST(Sketch, ParticleLimitRefusesTheStrokeWithAMessageAndKeepsWhatWasDrawn) {
  EngineParams e = small_volume();
  e.capacity = 3000;
  Sketch s = make_sketch(e);
  flowsculpt::session::Player play(s, stroke(0.0), "stroke");
  play.advance_to(0.6);
  ASSERT_FALSE(play.warnings().empty()) << "8000 particles/m over 0.8 m exceed 3000";
  EXPECT_NE(play.warnings().front().find("capacity"), std::string::npos)
      << play.warnings().front();
  EXPECT_LE(s.engine().particles().size(), 3000u);
  EXPECT_GT(s.engine().active_count(), 1000u) << "what fitted is kept";
}

}  // namespace

TEST(Sketch, BlowStrengthIsTheLevelTimesTheModulatedFactorAnd60DegreesWithTheRange) {
  // Seed 001 §4.5.2: f_strength = microphone level × user factor; §5.2.1: the blow strength
  // is a modulation target (eq. 5), here bound to the joystick X of the brush.
  Preset p;
  p.tools.blow_strength = 2.0f;
  p.tools.blow_range = 1.25f;
  p.brush.modulations = {{ModSource::kJoystickX, ModTarget::kBlowStrength, 1.0f, 3.0f, {}}};
  Sketch s = make_sketch(small_volume(), p);
  Command blow;
  blow.t = 0.0, blow.kind = CommandKind::kBlow, blow.value = 0.5f;
  blow.position = {0, 1, 1}, blow.direction = {0, 0, -1};
  ASSERT_TRUE(s.apply(blow).ok());
  EXPECT_FLOAT_EQ(s.tools().blow, 0.5f * 2.0f);  // no brush sample yet: source 0
  EXPECT_FLOAT_EQ(s.tools().blow_range, 1.25f);
  Command tip;
  tip.t = 0.0, tip.kind = CommandKind::kBrushBegin;
  tip.position = {0, 1, 0}, tip.direction = {0, 0, -1}, tip.joystick = {0.5f, 0.0f};
  ASSERT_TRUE(s.apply(tip).ok());
  EXPECT_FLOAT_EQ(s.tools().blow, 0.5f * (2.0f + 0.5f * 1.0f * 3.0f));  // eq. 5
  EXPECT_FLOAT_EQ(flowsculpt::sketch3d::kConeHalfAngle * 2.0f, float(60.0 * std::numbers::pi / 180.0));
}
