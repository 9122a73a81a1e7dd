// Symmetric drawing (issue 17, item 7): the "symmetry" Command in the stream, the maps of
// core/symmetry.hpp, brush strokes (3D) and control strokes (2D) drawn once per copy — a
// 4-fold stroke is four rotated copies, mirror x mirrors — and a recorded stream with symmetry
// replays bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/symmetry.hpp"
#include "io/command_stream.hpp"
#include "session/commands.hpp"
#include "session/player.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/shape.hpp"
#include "support/canvas.hpp"
#include "support/commands.hpp"
#include "support/files.hpp"
#include "support/play.hpp"
#include "support/sketch.hpp"

namespace {

namespace fs = flowsculpt;
using fs::core::Command, fs::core::CommandKind, fs::core::Vec3;

Command symmetry(double t, int radial, std::uint8_t mirror, Vec3 centre, Vec3 axis = {0, 1, 0}) {
  Command c = fs::test::command(t, CommandKind::kSymmetry);
  c.value = float(radial), c.mirror = mirror, c.position = centre, c.direction = axis;
  return c;
}

TEST(SymmetryStream, TheCommandIsReadAndWrittenExactly) {
  const std::string line =
      R"({"t": 0, "cmd": "symmetry", "value": 4, "pos": [0, 1, 0], "dir": [0, 1, 0], "mirror": "xz"})";
  auto c = fs::io::parse_command(line);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c.value().mirror, fs::core::kMirrorX | fs::core::kMirrorZ);
  EXPECT_EQ(c.value().value, 4.0f);
  EXPECT_EQ(fs::io::to_json_line(c.value()), line);
  auto plain = fs::io::parse_command(
      R"({"t": 0, "cmd": "symmetry", "value": 1, "pos": [0, 0, 0], "dir": [0, 0, 1]})");
  ASSERT_TRUE(plain.ok()) << "mirror is optional: " << plain.error().message;
  EXPECT_EQ(plain.value().mirror, 0);
}

TEST(SymmetryStream, BadValuesAreOneLineNamingTheField) {
  const auto error = [](const std::string& line) {
    auto c = fs::io::parse_command(line, "s.jsonl", 2);
    return c.ok() ? std::string("ok") : c.error().message;
  };
  const std::string head = R"({"t": 0, "cmd": "symmetry", "pos": [0, 0, 0], "dir": [0, 1, 0], )";
  EXPECT_EQ(error(head + R"("value": 4, "mirror": "xx"})"),
            "s.jsonl:2:87: mirror: invalid planes \"xx\" (expected mirror planes, each of \"x\", "
            "\"y\", \"z\" at most once, e.g. \"xz\")");
  EXPECT_EQ(error(head + R"("value": 25})"),
            "s.jsonl:2:74: value: 25 is out of range 1..24 for \"symmetry\"");
  EXPECT_EQ(error(head + R"("value": 2.5})"),
            "s.jsonl:2:74: value: 2.5 is not a whole number for \"symmetry\"");
}

TEST(SymmetryMaps, RadialAndMirrorCopiesAreListedOnceIdentityFirst) {
  using fs::core::symmetry_maps;
  EXPECT_EQ(symmetry_maps({}).size(), 1u);
  EXPECT_EQ(symmetry_maps({.radial = 4}).size(), 4u);
  EXPECT_EQ(symmetry_maps({.mirror = fs::core::kMirrorAll}).size(), 8u);
  // 2-fold about y is mirror x then mirror z: D2 has 4 elements, not 2 x 4.
  EXPECT_EQ(symmetry_maps({.mirror = fs::core::kMirrorX | fs::core::kMirrorZ, .radial = 2}).size(),
            4u);
  const auto m = symmetry_maps({.radial = 4, .centre = {1, 2, 3}});
  const Vec3 p = m[1].point({2, 2, 3});  // a quarter turn about y through (1, 2, 3)
  EXPECT_EQ(p, (Vec3{1, 2, 2})) << p.x << " " << p.y << " " << p.z;
}

/// The active particles of a sketch, in order.
std::vector<Vec3> positions(const fs::sketch3d::Sketch& s) {
  const fs::sketch3d::Particles& p = s.engine().particles();
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.flags[i] & fs::sketch3d::kActive) out.push_back({p.x[i], p.y[i], p.z[i]});
  return out;
}

std::vector<Command> brush_stroke(double t0) {
  std::vector<Command> s;
  for (int k = 0; k <= 12; ++k)
    s.push_back(fs::test::brush(t0 + k / 60.0,
                                k == 0 ? CommandKind::kBrushBegin : CommandKind::kBrushExtend,
                                {0.2f + 0.02f * float(k), 1.2f, 0.1f + 0.01f * float(k)}));
  s.push_back(fs::test::brush(t0 + 0.25, CommandKind::kBrushEnd, {}));
  return s;
}

/// What the sketch holds right after `cmds` (no step: the positions are as emitted).
std::vector<Vec3> drawn(const std::vector<Command>& cmds) {
  fs::sketch3d::Sketch s = fs::test::make_sketch();
  for (const Command& c : cmds) EXPECT_TRUE(s.apply(c).ok());
  return positions(s);
}

TEST(SymmetrySketch, AFourFoldStrokeIsFourRotatedCopies) {
  const std::vector<Vec3> one = drawn(brush_stroke(0));
  std::vector<Command> cmds = {symmetry(0, 4, 0, {0, 1, 0})};
  for (const Command& c : brush_stroke(0)) cmds.push_back(c);
  const std::vector<Vec3> four = drawn(cmds);
  ASSERT_GT(one.size(), 50u);
  ASSERT_EQ(four.size(), 4 * one.size());
  // Copy k of each particle is it turned k·90° about the vertical axis through (0, 1, 0):
  // (x, z) → (z, −x) per quarter turn.
  std::size_t checked = 0;
  for (const Vec3& p : one) {
    const Vec3 turned[4] = {p, {p.z, p.y, -p.x}, {-p.x, p.y, -p.z}, {-p.z, p.y, p.x}};
    for (const Vec3& q : turned) {
      bool found = false;
      for (const Vec3& r : four)
        found =
            found || (std::fabs(r.x - q.x) < 1e-6f && r.y == q.y && std::fabs(r.z - q.z) < 1e-6f);
      ASSERT_TRUE(found) << "no copy at " << q.x << " " << q.y << " " << q.z;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4 * one.size());
}

TEST(SymmetrySketch, MirrorXGivesMirroredPositions) {
  const std::vector<Vec3> one = drawn(brush_stroke(0));
  std::vector<Command> cmds = {symmetry(0, 1, fs::core::kMirrorX, {0.1f, 1, 0})};
  for (const Command& c : brush_stroke(0)) cmds.push_back(c);
  const std::vector<Vec3> two = drawn(cmds);
  ASSERT_EQ(two.size(), 2 * one.size());
  for (const Vec3& p : one) {
    const Vec3 q{0.2f - p.x, p.y, p.z};  // across the plane x = 0.1
    bool found = false;
    for (const Vec3& r : two)
      found = found || (std::fabs(r.x - q.x) < 1e-6f && r.y == q.y && r.z == q.z);
    ASSERT_TRUE(found) << "no mirror image of " << p.x << " " << p.y << " " << p.z;
  }
  // Off again: one copy per stroke.
  cmds.push_back(symmetry(0.3, 1, 0, {0, 1, 0}));
  for (const Command& c : brush_stroke(0.4)) cmds.push_back(c);
  EXPECT_EQ(drawn(cmds).size(), 3 * one.size());
}

// --- 2D control strokes ------------------------------------------------------------------------

std::vector<Command> control_stroke(double t0) {
  using fs::test::stroke;
  return {stroke(t0, CommandKind::kStrokeBegin, {0.6f, 0.5f}, fs::core::CommandTarget::kControl),
          stroke(t0 + 0.05, CommandKind::kStrokeExtend, {0.7f, 0.55f}),
          stroke(t0 + 0.1, CommandKind::kStrokeExtend, {0.8f, 0.6f}),
          stroke(t0 + 0.15, CommandKind::kStrokeEnd)};
}

TEST(SymmetryShape, AFourFoldControlStrokeIsFourRotatedSets) {
  fs::sph2d::ShapeEngine one(fs::test::weightless_canvas({{{0.1f, 0.1f}, {0.3f, 0.3f}}}, 0.01f));
  for (const Command& c : control_stroke(0)) ASSERT_TRUE(one.apply(c).ok());
  fs::sph2d::ShapeEngine four(fs::test::weightless_canvas({{{0.1f, 0.1f}, {0.3f, 0.3f}}}, 0.01f));
  ASSERT_TRUE(four.apply(symmetry(0, 4, 0, {0.5f, 0.5f, 0}, {0, 0, 1})).ok());
  for (const Command& c : control_stroke(0)) ASSERT_TRUE(four.apply(c).ok());
  const auto a = one.controls(), b = four.controls();
  const std::size_t n = a.x.size();
  ASSERT_GT(n, 2u);
  ASSERT_EQ(b.x.size(), 4 * n);
  for (std::size_t k = 0; k < 4; ++k)
    for (std::size_t i = 0; i < n; ++i) {
      // Copy k is a set of its own, the stroke turned k·90° about (0.5, 0.5).
      const float dx = a.x[i] - 0.5f, dy = a.y[i] - 0.5f;
      const float ex[4] = {dx, -dy, -dx, dy}, ey[4] = {dy, dx, -dy, -dx};
      EXPECT_NEAR(b.x[k * n + i], 0.5f + ex[k], 1e-6f);
      EXPECT_NEAR(b.y[k * n + i], 0.5f + ey[k], 1e-6f);
      EXPECT_EQ(b.set[k * n + i], b.set[k * n]);
    }
  EXPECT_NE(b.set[0], b.set[n]);
  EXPECT_FALSE(four.apply(symmetry(0.2, 1, fs::core::kMirrorZ, {0.5f, 0.5f, 0})).ok())
      << "no z plane in 2D";
}

TEST(SymmetryShape, MirrorXMirrorsTheControlParticles) {
  fs::sph2d::ShapeEngine e(fs::test::weightless_canvas({{{0.1f, 0.1f}, {0.3f, 0.3f}}}, 0.01f));
  ASSERT_TRUE(e.apply(symmetry(0, 1, fs::core::kMirrorX, {0.5f, 0.5f, 0}, {0, 0, 1})).ok());
  for (const Command& c : control_stroke(0)) ASSERT_TRUE(e.apply(c).ok());
  const auto v = e.controls();
  const std::size_t n = v.x.size() / 2;
  ASSERT_EQ(v.x.size(), 2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(v.x[n + i], 1.0f - v.x[i], 1e-6f);
    EXPECT_EQ(v.y[n + i], v.y[i]);
  }
}

// --- Replay ------------------------------------------------------------------------------------

TEST(SymmetryReplay, ARecordedStreamWithSymmetryReplaysBitForBit) {
  const auto dir = fs::test::fresh_temp_dir("symmetry_replay");
  // 3D: record, save, load, play again.
  std::vector<Command> cmds = {symmetry(0, 3, fs::core::kMirrorX, {0, 1, 0})};
  for (const Command& c : brush_stroke(0.1)) cmds.push_back(c);
  cmds.push_back(symmetry(0.4, 6, 0, {0, 1.2f, 0}, {0, 0, 1}));
  for (const Command& c : brush_stroke(0.45)) cmds.push_back(c);
  fs::session::CommandRecorder rec;
  fs::sketch3d::Sketch live = fs::test::make_sketch();
  for (const Command& c : cmds) {
    live.advance_to(c.t);
    ASSERT_TRUE(live.apply(c).ok());
    ASSERT_TRUE(rec.record(c).ok());
  }
  live.advance_to(0.8);
  const std::string path = (dir / "sketch.jsonl").string();
  ASSERT_TRUE(fs::io::save_command_stream(path, rec.commands()).ok());
  auto loaded = fs::io::load_command_stream(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  fs::sketch3d::Sketch again = fs::test::make_sketch();
  fs::session::Player play(again, loaded.value(), path);
  play.advance_to(0.8);
  EXPECT_TRUE(play.warnings().empty());
  EXPECT_EQ(again.state_hash(), live.state_hash());
  EXPECT_EQ(positions(again), positions(live));
  // 2D the same way.
  std::vector<Command> strokes = {symmetry(0, 2, fs::core::kMirrorY, {0.5f, 0.5f, 0}, {0, 0, 1})};
  for (const Command& c : control_stroke(0.1)) strokes.push_back(c);
  strokes.push_back(fs::test::on_off(0.26, CommandKind::kAttract, true));
  const std::string path2 = (dir / "shape.jsonl").string();
  ASSERT_TRUE(fs::io::save_command_stream(path2, strokes).ok());
  auto loaded2 = fs::io::load_command_stream(path2);
  ASSERT_TRUE(loaded2.ok()) << loaded2.error().message;
  fs::sph2d::ShapeEngine a(fs::test::weightless_canvas({{{0.4f, 0.4f}, {0.6f, 0.6f}}}, 0.01f));
  fs::sph2d::ShapeEngine b(fs::test::weightless_canvas({{{0.4f, 0.4f}, {0.6f, 0.6f}}}, 0.01f));
  fs::test::play(a, strokes, 0.35);
  fs::test::play(b, loaded2.value(), 0.35);
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(b.control_count(), a.control_count());
  EXPECT_GT(a.control_count(), 0u);
}

}  // namespace
