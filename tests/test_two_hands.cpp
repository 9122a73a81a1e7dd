// Both hands (issue 17, item 5): the hand id of the "hand" and "touch" Commands in the stream
// (old lines without it are hand 0), two hand spheres in the 3D sketch ([seed001 eq.2]) and
// two touch outlines in the 2D liquid ([seed000 §4.6]) that push two places at once, each
// released on its own; the Leap's left-hand touch and right palm as hand 1.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/polygon.hpp"
#include "input/gesture_table.hpp"
#include "input/leap/frame.hpp"
#include "input/leap/tracker.hpp"
#include "io/command_stream.hpp"
#include "session/commands.hpp"
#include "session/player.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/shape.hpp"
#include "support/canvas.hpp"
#include "support/commands.hpp"
#include "support/leap_poses.hpp"
#include "support/play.hpp"
#include "support/sketch.hpp"

namespace {

namespace fs = flowsculpt;
using fs::core::Command;
using fs::core::CommandKind;
using fs::core::Vec2;
using fs::core::Vec3;

// --- The stream --------------------------------------------------------------------------------

TEST(TwoHandsStream, AnOldLineWithoutAHandIdIsHandZero) {
  // As streams were written before two hands (docs/command-stream.md's own example line).
  auto c = fs::io::parse_command(R"({"t": 0.5, "cmd": "hand", "on": true, "pos": [0, 1.2, 0.4]})");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c.value().hand, 0);
  auto t = fs::io::parse_command(R"({"t": 1, "cmd": "touch", "on": false})");
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t.value().hand, 0);
  // ... and hand 0 is written as before: without the field.
  EXPECT_EQ(fs::io::to_json_line(c.value()),
            R"({"t": 0.5, "cmd": "hand", "on": true, "pos": [0, 1.2, 0.4]})");
}

TEST(TwoHandsStream, HandOneIsReadWrittenAndKeptWhenOff) {
  const std::string on =
      R"({"t": 0.5, "cmd": "hand", "on": true, "pos": [0, 1.2, 0.4], "hand": 1})";
  const std::string off = R"({"t": 0.7, "cmd": "hand", "on": false, "hand": 1})";
  for (const std::string& line : {on, off}) {
    auto c = fs::io::parse_command(line);
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c.value().hand, 1);
    EXPECT_EQ(fs::io::to_json_line(c.value()), line);
    EXPECT_EQ(fs::session::normalized(c.value()).hand, 1) << "off keeps which hand lets go";
  }
  Command touch = fs::test::on_off(0.1, CommandKind::kTouch, true);
  touch.points = {{0, 0}, {1, 0}, {0, 1}};
  touch.hand = 1;
  auto back = fs::io::parse_command(fs::io::to_json_line(touch));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value(), fs::session::normalized(touch));
}

TEST(TwoHandsStream, ABadHandIdIsOneLineNamingTheField) {
  auto two =
      fs::io::parse_command(R"({"t": 0, "cmd": "hand", "on": false, "hand": 2})", "a.jsonl", 3);
  ASSERT_FALSE(two.ok());
  EXPECT_EQ(two.error().message, "a.jsonl:3:46: hand: 2 is out of range 0..1 for \"hand\"");
  auto half =
      fs::io::parse_command(R"({"t": 0, "cmd": "hand", "on": false, "hand": 0.5})", "a.jsonl", 3);
  ASSERT_FALSE(half.ok());
  EXPECT_EQ(half.error().message, "a.jsonl:3:46: hand: 0.5 is not a whole number for \"hand\"");
  auto erase =
      fs::io::parse_command(R"({"t": 0, "cmd": "erase", "on": false, "hand": 1})", "a.jsonl", 3);
  ASSERT_FALSE(erase.ok()) << "only hand and touch have hands";
  EXPECT_NE(erase.error().message.find("a.jsonl:3:39: hand"), std::string::npos)
      << erase.error().message;
}

// --- 3D: two hand spheres ----------------------------------------------------------------------

Command hand(double t, bool on, Vec3 pos, std::uint8_t id) {
  Command c = fs::test::on_off(t, CommandKind::kHand, on);
  c.position = on ? pos : Vec3{};
  c.hand = id;
  return c;
}

/// A stroke along x from x0 to x1 at height y (z = 0), sampled at 60 Hz over 0.3 s.
std::vector<Command> stroke(double t0, float x0, float x1, float y) {
  std::vector<Command> s;
  for (int k = 0; k <= 18; ++k)
    s.push_back(fs::test::brush(t0 + k / 60.0,
                                k == 0 ? CommandKind::kBrushBegin : CommandKind::kBrushExtend,
                                {x0 + (x1 - x0) * float(k) / 18.0f, y, 0.0f}));
  s.push_back(fs::test::brush(t0 + 0.3, CommandKind::kBrushEnd, {}));
  return s;
}

/// Mean height of the active particles on one side of x = 0.
float mean_y(const fs::sketch3d::Sketch& s, bool right) {
  const fs::sketch3d::Particles& p = s.engine().particles();
  double y = 0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if ((p.flags[i] & fs::sketch3d::kActive) && (p.x[i] > 0) == right) y += p.y[i], ++n;
  return n ? float(y / n) : 0.0f;
}

fs::sketch3d::Sketch still_sketch() {
  fs::sketch3d::Preset still;
  still.fluid.diffusion_speed = 0.0f;  // no noise: only the hands move particles
  return fs::test::make_sketch(fs::test::small_volume(), still);
}

TEST(TwoHandsSketch, TwoHandSpheresPushTwoPlacesAtOnce) {
  fs::sketch3d::Sketch s = still_sketch();
  std::vector<Command> cmds = stroke(0.0, -0.7f, -0.3f, 1.0f);
  for (const Command& c : stroke(0.35, 0.3f, 0.7f, 1.0f)) cmds.push_back(c);
  fs::session::Player(s, cmds, "strokes").advance_to(0.7);
  const float left0 = mean_y(s, false), right0 = mean_y(s, true);
  std::vector<Command> push;  // both hands sweep up through their stroke, in the same frames
  for (int k = 0; k <= 30; ++k) {
    const float y = 0.85f + 0.01f * float(k);
    push.push_back(hand(0.7 + k / 60.0, true, {-0.5f, y, 0}, 0));
    push.push_back(hand(0.7 + k / 60.0, true, {0.5f, y, 0}, 1));
  }
  fs::session::Player play(s, push, "push");
  play.advance_to(1.2);
  EXPECT_TRUE(play.warnings().empty());
  EXPECT_TRUE(s.tools().hand[0] && s.tools().hand[1]);
  EXPECT_GT(mean_y(s, false) - left0, 0.005f) << "hand 0 pushed the left stroke up";
  EXPECT_GT(mean_y(s, true) - right0, 0.005f) << "hand 1 pushed the right stroke up";
}

TEST(TwoHandsSketch, ReleasingHandOneLeavesHandZeroPushing) {
  fs::sketch3d::Sketch s = still_sketch();
  std::vector<Command> cmds = stroke(0.0, -0.7f, -0.3f, 1.0f);
  for (const Command& c : stroke(0.35, 0.3f, 0.7f, 1.0f)) cmds.push_back(c);
  cmds.push_back(hand(0.7, true, {-0.5f, 0.85f, 0}, 0));
  cmds.push_back(hand(0.7, true, {0.5f, 0.85f, 0}, 1));
  cmds.push_back(hand(0.75, false, {}, 1));  // hand 1 lets go
  fs::session::Player(s, cmds, "setup").advance_to(0.76);
  EXPECT_TRUE(s.tools().hand[0]) << "hand 0 still on";
  EXPECT_FALSE(s.tools().hand[1]);
  const float left0 = mean_y(s, false), right0 = mean_y(s, true);
  std::vector<Command> push;
  for (int k = 1; k <= 30; ++k)
    push.push_back(hand(0.76 + k / 60.0, true, {-0.5f, 0.85f + 0.01f * k, 0}, 0));
  fs::session::Player(s, push, "push").advance_to(1.3);
  EXPECT_GT(mean_y(s, false) - left0, 0.005f) << "hand 0 goes on pushing";
  EXPECT_LT(std::fabs(mean_y(s, true) - right0), 1e-4f) << "nothing pushes the right stroke";
}

// --- 2D: two touch outlines --------------------------------------------------------------------

Command touch(double t, float x, float y, std::uint8_t id) {
  Command c = fs::test::on_off(t, CommandKind::kTouch, true);
  c.points = {{x - 0.05f, y}, {x + 0.05f, y}, {x + 0.07f, y + 0.12f}, {x - 0.07f, y + 0.12f}};
  c.hand = id;
  return c;
}

std::uint32_t inside(const fs::sph2d::ShapeEngine& e, const std::vector<Vec2>& outline) {
  std::uint32_t n = 0;
  for (std::uint32_t i = 0; i < e.solver().count(); ++i)
    n += fs::core::inside(outline, {e.solver().x()[i], e.solver().y()[i]});
  return n;
}

TEST(TwoHandsShape, TwoTouchOutlinesPushTwoPlacesAtOnce) {
  fs::sph2d::ShapeEngine e(fs::test::weightless_canvas({{{0.1f, 0.3f}, {0.9f, 0.6f}}}, 0.008f));
  std::vector<Command> s;  // both hands pressed down into the liquid over 0.5 s
  for (int k = 0; k <= 25; ++k) {
    const float y = 0.75f - 0.012f * float(k);
    s.push_back(touch(0.02 * k, 0.25f, y, 0));
    s.push_back(touch(0.02 * k, 0.75f, y, 1));
  }
  fs::test::play(e, s, 0.5);
  e.advance_to(0.6);
  ASSERT_EQ(e.touch_outline(0).size(), 4u);
  ASSERT_EQ(e.touch_outline(1).size(), 4u);
  EXPECT_EQ(inside(e, s[s.size() - 2].points), 0u) << "hand 0's place is clear";
  EXPECT_EQ(inside(e, s.back().points), 0u) << "hand 1's place is clear";
  EXPECT_EQ(e.solver().solids().polygons.size(), 2u);
  // Released one by one: hand 1 first leaves hand 0's outline in the liquid.
  ASSERT_TRUE(e.apply([&] {
                 Command off = fs::test::on_off(e.time(), CommandKind::kTouch, false);
                 off.hand = 1;
                 return off;
               }())
                  .ok());
  EXPECT_TRUE(e.solver().has_moving_obstacle());
  EXPECT_EQ(e.touch_outline(0).size(), 4u);
  EXPECT_TRUE(e.touch_outline(1).empty());
  e.advance_to(0.8);
  EXPECT_EQ(inside(e, s[s.size() - 2].points), 0u) << "hand 0 still holds its place";
  ASSERT_TRUE(e.apply(fs::test::on_off(e.time(), CommandKind::kTouch, false)).ok());
  EXPECT_FALSE(e.solver().has_moving_obstacle());
}

// --- The Leap ----------------------------------------------------------------------------------

TEST(TwoHandsLeap, TheLeftHandsFingersTogetherTouchAsHandOne) {
  fs::input::GestureRecognizer r;
  fs::input::HandFrame f;
  f.left.present = true;
  f.left.up[1] = f.left.up[2] = f.left.up[3] = f.left.up[4] = true;  // .IMRP
  for (int k = 0; k < 5; ++k) f.left.tip[k] = {0.3f + 0.01f * float(k), 0.5f};
  f.left.palm = {0.32f, 0.4f};
  std::vector<Command> out;
  for (int k = 0; k < 4; ++k) {
    f.t = k / 60.0;
    for (const Command& c : r.update(f)) out.push_back(c);
  }
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, CommandKind::kTouch);
  EXPECT_TRUE(out[0].on);
  EXPECT_EQ(out[0].hand, 1);
  EXPECT_TRUE(r.touching(1));
  EXPECT_FALSE(r.touching(0));
  f.left.present = false;
  for (int k = 4; k < 8; ++k) {
    f.t = k / 60.0;
    for (const Command& c : r.update(f)) out.push_back(c);
  }
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[1].on);
  EXPECT_EQ(out[1].hand, 1);
}

TEST(TwoHandsLeap, BothOpenPalmsAreTwoHandSpheres) {
  fs::input::leap::HandTracker tracker;
  fs::input::leap::SketchHands hands(fs::core::Box3{{-1, 0, -1}, {1, 2, 1}});
  fs::test::Hands h;
  h.left = h.right = true;
  h.left_pose.fingers = h.right_pose.fingers = "TIMRP";
  std::vector<Command> cmds;
  for (int k = 0; k < 10; ++k) {
    h.left_palm.x = -80.0f + 2.0f * float(k), h.right_palm.x = 60.0f - 2.0f * float(k);
    const auto p = fs::input::leap::parse_frame(fs::test::frame_text(k, 110.0, h));
    ASSERT_TRUE(p.ok());
    for (const Command& c : hands.update(tracker.update(p.frame), p.frame)) cmds.push_back(c);
  }
  int ids[2] = {0, 0};
  for (const Command& c : cmds) {
    ASSERT_EQ(c.kind, CommandKind::kHand);
    ++ids[c.hand];
  }
  EXPECT_GE(ids[0], 5) << "the left palm: hand 0";
  EXPECT_GE(ids[1], 5) << "the right palm: hand 1";
}

}  // namespace
