// The emitter ("emit" Commands, sph2d::Emitter): how much it pours, at what velocity, stop,
// the particle cap, reset, determinism, undo, its stream lines and errors, and the shipped
// pour scene (scenes/pour.json + pour.jsonl).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "io/command_stream.hpp"
#include "io/scene_json.hpp"
#include "session/commands.hpp"
#include "session/history.hpp"
#include "session/player.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/analysis.hpp"
#include "sph2d/shape.hpp"
#include "support/canvas.hpp"
#include "support/files.hpp"
#include "support/play.hpp"

namespace {

using namespace flowsculpt;
using core::Command;
using core::CommandKind;
using core::Vec2;
using test::play;

/// A weightless 1 m box with a small resting block in a corner, far from the nozzles below.
sph2d::SceneDesc box(float dx = 0.01f) {
  return test::weightless_box({core::Box2{{0.02f, 0.02f}, {0.12f, 0.12f}}}, dx);
}

Command emit(double t, Vec2 centre, Vec2 dir, float speed, float width, std::uint32_t rgba = 0) {
  Command c;
  c.t = t, c.kind = CommandKind::kEmit, c.on = true, c.point = centre;
  c.direction = {dir.x, dir.y, 0.0f};
  c.value = speed, c.width = width, c.rgba = rgba;
  return c;
}
Command emit_off(double t) {
  Command c;
  c.t = t, c.kind = CommandKind::kEmit;
  return c;
}

// --- what it pours -----------------------------------------------------------------------------

TEST(Emit, PoursOneRowPerSpacingTheLiquidAdvances) {
  // 1 m/s through a 5 cm nozzle at 1 cm spacing for 0.3 s: a row at once, then one every
  // 0.01 s, 5 particles each: 31 rows = 155 particles (±1 row).
  sph2d::ShapeEngine e(box());
  const std::uint32_t n0 = e.solver().count();
  play(e, {emit(0.1, {0.5f, 0.8f}, {0, -1}, 1.0f, 0.05f)}, 0.4);
  const int added = int(e.solver().count() - n0);
  EXPECT_NEAR(added, 155, 5) << "rows of 5 across, one per 1 cm advanced";
  // Twice the speed pours twice as fast.
  sph2d::ShapeEngine f(box());
  play(f, {emit(0.1, {0.5f, 0.8f}, {0, -1}, 2.0f, 0.05f)}, 0.4);
  EXPECT_NEAR(int(f.solver().count() - n0), 305, 5);
}

TEST(Emit, ParticlesLeaveTheNozzleWithItsVelocityAndColour) {
  sph2d::ShapeEngine e(box());
  const std::uint32_t n0 = e.solver().count();
  const Vec2 centre{0.5f, 0.5f};
  const float s = 0.70710677f;
  const core::Rgba8 red{230, 60, 40, 255};
  play(e, {emit(0.0, centre, {1, 1}, 1.5f, 0.05f, red.packed())}, 0.05);
  const sph2d::Solver& sv = e.solver();
  ASSERT_GT(sv.count(), n0 + 20);
  double mx = 0, my = 0;
  for (std::uint32_t i = 0; i < sv.count(); ++i) {
    if (sv.id()[i] < n0) continue;
    EXPECT_NEAR(sv.vx()[i], 1.5f * s, 0.015f) << "along the nozzle's direction";
    EXPECT_NEAR(sv.vy()[i], 1.5f * s, 0.015f);
    EXPECT_EQ(sv.rgba()[i], red.packed());
    // Every emitted particle lies on the nozzle's axis line within half its width, downstream.
    const float dx = sv.x()[i] - centre.x, dy = sv.y()[i] - centre.y;
    EXPECT_LE(std::fabs(-dx * s + dy * s), 0.025f + 1e-4f) << "within the nozzle's width";
    EXPECT_GE(dx * s + dy * s, -1e-4f) << "downstream of the nozzle";
    mx += dx, my += dy;
  }
  // The jet is centred on the nozzle: across the axis the offsets cancel.
  EXPECT_NEAR(-mx * s + my * s, 0.0, 1e-3);
  // Without a colour the liquid takes the scene's.
  sph2d::ShapeEngine g(box());
  play(g, {emit(0.0, centre, {1, 0}, 1.0f, 0.02f)}, 0.02);
  EXPECT_EQ(g.solver().rgba()[g.solver().count() - 1], sph2d::FluidBlock{}.color.packed());
}

TEST(Emit, StopsWhenOffAndHoldsTheCap) {
  sph2d::ShapeEngine e(box());
  play(e, {emit(0.0, {0.5f, 0.8f}, {0, -1}, 1.0f, 0.05f), emit_off(0.1)}, 0.1);
  const std::uint32_t at_stop = e.solver().count();
  EXPECT_FALSE(e.emitter().on);
  e.advance_to(0.3);
  EXPECT_EQ(e.solver().count(), at_stop) << "nothing pours after emit off";

  sph2d::SceneDesc capped = box();
  sph2d::ShapeEngine probe(capped);
  capped.max_particles = probe.solver().count() + 23;
  sph2d::ShapeEngine c(capped);
  EXPECT_EQ(c.max_particles(), capped.max_particles);
  play(c, {emit(0.0, {0.5f, 0.8f}, {0, -1}, 1.0f, 0.05f)}, 0.3);
  EXPECT_EQ(c.solver().count(), capped.max_particles) << "the cap holds, to the particle";
  // Without max_particles the cap is 4x the initial count, at least 10000.
  EXPECT_EQ(probe.max_particles(), 10000u);
  EXPECT_EQ(sph2d::default_max_particles(5000), 20000u);
}

TEST(Emit, ANozzleUnderTheSurfacePoursNothingInsteadOfStackingParticles) {
  // The nozzle on a particle in the middle of the resting block, one particle wide: each row
  // position lies within half a spacing of a particle there.
  sph2d::ShapeEngine e(box());
  const std::uint32_t n0 = e.solver().count();
  const sph2d::Solver& sv = e.solver();
  std::uint32_t mid = 0;
  for (std::uint32_t i = 1; i < n0; ++i)
    if (std::hypot(sv.x()[i] - 0.07f, sv.y()[i] - 0.07f) <
        std::hypot(sv.x()[mid] - 0.07f, sv.y()[mid] - 0.07f))
      mid = i;
  play(e, {emit(0.0, {sv.x()[mid], sv.y()[mid]}, {1, 0}, 1.0f, 0.01f)}, 0.2);
  EXPECT_EQ(e.solver().count(), n0) << "a submerged nozzle pours nothing";
  EXPECT_LT(e.solver().max_speed(), 0.05f) << "and the block stays at rest";
  EXPECT_EQ(sph2d::count_escaped_or_invalid(e.solver()), 0u);
}

TEST(Emit, ResetReturnsToTheInitialCondition) {
  sph2d::ShapeEngine fresh(box());
  sph2d::ShapeEngine e(box());
  play(e, {emit(0.0, {0.5f, 0.8f}, {0, -1}, 1.0f, 0.05f)}, 0.2);
  ASSERT_GT(e.solver().count(), fresh.solver().count());
  Command reset;
  reset.t = e.time(), reset.kind = CommandKind::kReset;
  ASSERT_TRUE(e.apply(reset).ok());
  EXPECT_FALSE(e.emitter().on);
  EXPECT_EQ(e.solver().count(), fresh.solver().count());
  EXPECT_EQ(e.state_hash(), fresh.state_hash());
  EXPECT_EQ(e.fluid_selected().size(), fresh.solver().count());
}

// --- determinism and undo ----------------------------------------------------------------------

std::vector<Command> moving_pour() {
  return {emit(0.0, {0.3f, 0.8f}, {1, -1}, 1.2f, 0.04f),
          emit(0.1, {0.4f, 0.8f}, {1, -2}, 0.8f, 0.03f),  // moved and changed
          emit_off(0.25)};
}

std::uint64_t pour_hash(int threads) {
  core::set_thread_count(threads);
  sph2d::SceneDesc s = box(0.01f);
  s.physics.gravity = {0, -9.81f};
  sph2d::ShapeEngine e(s);
  play(e, moving_pour(), 0.4);
  core::set_thread_count(0);
  return e.state_hash();
}

TEST(Emit, TheSameStreamGivesTheSameBitsOnOneAndTwoThreads) {
  const std::uint64_t h = pour_hash(2);
  EXPECT_EQ(pour_hash(2), h);
  EXPECT_EQ(pour_hash(1), h) << "one thread pours the same bits";
}

TEST(Emit, ASnapshotWhilePouringGoesOnBitForBit) {
  sph2d::ShapeEngine e(box());
  play(e, {emit(0.0, {0.5f, 0.8f}, {0, -1}, 1.0f, 0.05f)}, 0.1234);
  const auto snap = e.snapshot();
  const std::uint64_t at_snap = e.state_hash();
  e.advance_to(0.3);
  const std::uint64_t later = e.state_hash();
  const std::uint32_t count = e.solver().count();
  e.restore(snap);
  EXPECT_EQ(e.state_hash(), at_snap);
  EXPECT_TRUE(e.emitter().on);
  e.advance_to(0.3);
  EXPECT_EQ(e.solver().count(), count);
  EXPECT_EQ(e.state_hash(), later);
}

TEST(Emit, UndoOfAPourEqualsARunThatNeverPoured) {
  sph2d::ShapeEngine live(box()), fresh(box());
  session::History<sph2d::ShapeEngine> h(live);
  ASSERT_TRUE(h.record(emit(0.1, {0.5f, 0.8f}, {0, -1}, 1.0f, 0.05f)).ok());
  h.advance_to(0.2);
  ASSERT_TRUE(h.record(emit(0.2, {0.6f, 0.8f}, {0, -1}, 1.0f, 0.05f)).ok());  // moved
  h.advance_to(0.3);
  ASSERT_TRUE(h.record(emit_off(0.3)).ok());
  h.advance_to(0.4);
  EXPECT_EQ(h.action_count(), 1u) << "emit on ... off is one gesture";
  ASSERT_GT(live.solver().count(), fresh.solver().count());
  ASSERT_TRUE(h.undo().ok());
  session::History<sph2d::ShapeEngine> f(fresh);
  f.advance_to(h.time());
  fresh.advance_to(h.time());
  EXPECT_EQ(live.solver().count(), fresh.solver().count());
  EXPECT_EQ(live.state_hash(), fresh.state_hash());
}

TEST(Emit, BadEmittersAreRefusedAndChangeNothing) {
  sph2d::ShapeEngine e(box());
  const std::uint64_t before = e.state_hash();
  EXPECT_EQ(e.apply(emit(0, {1.5f, 0.5f}, {0, -1}, 1.0f, 0.05f)).error().message,
            "emit: the nozzle centre (x, y) lies outside the container");
  EXPECT_EQ(e.apply(emit(0, {0.5f, 0.5f}, {0, 0}, 1.0f, 0.05f)).error().message,
            "emit: dir must be a direction [x, y], not zero");
  EXPECT_EQ(e.apply(emit(0, {0.5f, 0.5f}, {0, -1}, 1.0f, 2.0f)).error().message,
            "emit: width must be positive and at most the container's larger side");
  EXPECT_EQ(e.apply(emit(0, {0.5f, 0.5f}, {0, -1}, 0.0f, 0.05f)).error().message,
            "emit: speed (value) must be in (0, 100] m/s");
  EXPECT_EQ(e.state_hash(), before);
}

// --- stream lines ------------------------------------------------------------------------------

TEST(EmitStream, WritesAndReadsBackTheSameCommands) {
  const std::vector<Command> s = {
      emit(0.25, {0.175f, 0.885f}, {1, -0.2f}, 1.5f, 0.045f,
           core::Rgba8{231, 111, 81, 255}.packed()),
      emit(0.5, {-0.0f, 1e4f}, {1e-30f, -1}, 100.0f, 1000.0f, core::Rgba8{1, 2, 3, 4}.packed()),
      emit(0.75, {0.5f, 0.5f}, {0, -1}, 1e-30f, 1e-30f),  // no colour: the scene's
      emit_off(1.0)};
  EXPECT_EQ(io::to_json_line(s[0]),
            "{\"t\": 0.25, \"cmd\": \"emit\", \"x\": 0.175, \"y\": 0.885, \"on\": true, "
            "\"value\": 1.5, \"dir\": [1, -0.2], \"width\": 0.045, \"color\": \"#e76f51\"}");
  EXPECT_EQ(io::to_json_line(s[2]).find("color"), std::string::npos);
  EXPECT_EQ(io::to_json_line(s[3]), "{\"t\": 1, \"cmd\": \"emit\", \"on\": false}");
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "flowsculpt_emit_stream.jsonl";
  ASSERT_TRUE(io::save_command_stream(path.string(), s).ok());
  auto back = io::load_command_stream(path.string());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value(), s);
  std::filesystem::remove(path);
  // Fields an off emitter does not use normalize away.
  Command noisy = emit(2, {0.1f, 0.2f}, {0, 1}, 1, 1);
  noisy.on = false;
  EXPECT_EQ(session::normalized(noisy), emit_off(2));
}

TEST(EmitStream, BadFieldsGiveOneLineNamingTheLineAndField) {
  const std::string ok = R"({"t": 0, "cmd": "emit", "on": true, "x": 0.5, "y": 0.9, )"
                         R"("dir": [0, -1], "value": 1, "width": 0.04})";
  ASSERT_TRUE(io::parse_command_stream(ok, "p.jsonl").ok());
  struct Case {
    std::string from, to;
    std::string at;        // where the error points: the column of this text ("": column 1)
    std::string expected;  // what follows "p.jsonl:2:<column>: "
  };
  const std::string colors = "(expected \"#rrggbb\" or \"#rrggbbaa\" in hex, alpha > 0)";
  const std::vector<Case> cases = {
      {R"(, "width": 0.04)", "", "",
       "width: missing required key for \"emit\" when \"on\" is true (expected nozzle width in "
       "metres, (0, 1000])"},
      {"\"width\": 0.04", "\"width\": 0", "0}", "width: 0 is out of range (0, 1000] for \"emit\""},
      {"\"width\": 0.04", "\"width\": \"4cm\"", "\"4cm\"",
       "width: wrong type: got a string (expected a number in metres)"},
      {"\"value\": 1", "\"value\": 0", "0, \"width\"",
       "value: 0 is out of range (0, 100] for \"emit\""},
      {"\"value\": 1", "\"value\": 1e-50", "1e-50",
       "value: 1e-50 is out of range (0, 100] for \"emit\" (it rounds to 0 as a float)"},
      {"[0, -1]", "[0, 0]", "[0, 0]",
       "dir: [0, 0] is the zero vector (expected a direction [x, y], not both zero)"},
      {"[0, -1]", "[0, -1, 0]", "[0, -1, 0]",
       "dir: has 3 numbers (expected a direction [x, y], not both zero, each -10000..10000)"},
      {"\"y\": 0.9", "\"y\": 2e4", "2e4", "y: 20000 is out of range -10000..10000 for \"emit\""},
      {R"("width": 0.04)", R"("width": 0.04, "color": "red")", "\"red\"",
       "color: invalid colour \"red\" " + colors},
      {R"("width": 0.04)", R"("width": 0.04, "color": "#ff000000")", "\"#ff000000\"",
       "color: \"#ff000000\" has alpha 0, which is invisible " + colors},
      {"\"on\": true", "\"on\": false", "0.5",
       "x: must be absent for \"emit\" when \"on\" is false"},
      {"\"on\": true", "\"on\": 1", "1, \"x\"",
       "on: wrong type: got a number (expected true or false)"},
      {R"("width": 0.04)", R"("width": 0.04, "rate": 2)", "\"rate\"",
       "rate: unknown key (expected one of \"t\", \"cmd\", \"x\", \"y\", \"on\", \"value\", "
       "\"dir\", \"width\", \"color\")"},
  };
  for (const Case& c : cases) {
    std::string line = ok;
    line.replace(line.find(c.from), c.from.size(), c.to);
    ASSERT_TRUE(c.at.empty() || line.find(c.at) == line.rfind(c.at)) << c.at << " in " << line;
    auto r = io::parse_command_stream("# pour\n" + line + "\n", "p.jsonl");
    ASSERT_FALSE(r.ok()) << line;
    EXPECT_EQ(
        r.error().message,
        "p.jsonl:2:" + std::to_string(c.at.empty() ? 1 : line.find(c.at) + 1) + ": " + c.expected);
  }
  // In memory, the same checks (validate_command, save, record).
  Command c = emit(0, {0.5f, 0.5f}, {0, -1}, 1, 0.05f, 0x00ffffffu);
  EXPECT_EQ(session::validate_command(c).error().message, "color: alpha 0 is invisible " + colors);
  c.rgba = 0, c.width = -1;
  EXPECT_EQ(session::validate_command(c).error().message,
            "width: -1 is out of range (0, 1000] for \"emit\"");
}

TEST(EmitStream, ASketchRefusesTheEmitter) {
  sketch3d::EngineParams params;
  params.volume = {{-1, 0, -1}, {1, 2, 1}};
  auto sketch = sketch3d::Sketch::create(params);
  ASSERT_TRUE(sketch.ok()) << sketch.error().message;
  const auto st = sketch.value().apply(emit(0, {0.5f, 0.5f}, {0, -1}, 1, 0.05f));
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("a 2D liquid command"), std::string::npos)
      << st.error().message;
}

// --- the shipped pour scene --------------------------------------------------------------------

TEST(PourScene, LoadsPoursAndLosesNoParticle) {
  auto file = io::load_scene(test::scene_path("pour.json"));
  ASSERT_TRUE(file.ok()) << file.error().message;
  auto stream = io::load_command_stream(test::scene_path("pour.jsonl"));
  ASSERT_TRUE(stream.ok()) << stream.error().message;
  sph2d::SceneDesc scene = file.value().scene;
  EXPECT_EQ(scene.physics.solver, sph2d::PressureSolver::kIisph) << "the default solver";
  // A coarser copy keeps the test short: the same obstacles, nozzle and stream.
  scene.spacing *= 2.0f;
  sph2d::ShapeEngine e(scene);
  const std::uint32_t n0 = e.solver().count();
  play(e, stream.value(), 1.0);
  EXPECT_TRUE(e.emitter().on) << "pouring at 1 s";
  EXPECT_GT(e.solver().count(), n0 + 300) << "the nozzle pours";
  EXPECT_EQ(sph2d::count_escaped_or_invalid(e.solver()), 0u);
  EXPECT_LE(e.solver().count(), e.max_particles());
}

}  // namespace
