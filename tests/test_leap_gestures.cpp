// Leap frames end to end (seed 000 §3, Table 1): synthetic v6 frames built here from hand
// poses go through the parser, the finger rules, the canvas projection and GestureRecognizer
// into a real ShapeEngine (and, for Sketch mode, a real Sketch), and each of the seven
// gesture commands has its effect. Also: a one-frame flicker never fires, and a command
// follows the pose within 100 ms of frame time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "input/gesture_table.hpp"
#include "input/leap/frame.hpp"
#include "input/leap/recording.hpp"
#include "input/leap/tracker.hpp"
#include "session/player.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/shape.hpp"
#include "support/canvas.hpp"
#include "support/leap_poses.hpp"
#include "support/play.hpp"

namespace {

namespace leap = flowsculpt::input::leap;
namespace finger = flowsculpt::input::finger;
using flowsculpt::core::Command;
using flowsculpt::core::CommandKind;
using flowsculpt::core::CommandTarget;
using flowsculpt::core::Vec2;
using flowsculpt::core::Vec3;
using K = CommandKind;

using flowsculpt::test::build_hand;
using flowsculpt::test::frame_text;
using flowsculpt::test::Hands;
using flowsculpt::test::play;
using flowsculpt::test::Pose;

// Frames through parser → HandTracker → GestureRecognizer. Commands keep their frame index.
class Pipeline {
 public:
  explicit Pipeline(double fps = 110.0) : fps_(fps) {}
  // Appends `n` frames; `move(k, hands)` may change the hands for the k-th of them.
  template <class F>
  void add(int n, Hands h, F&& move) {
    for (int k = 0; k < n; ++k) {
      Hands hk = h;
      move(k, hk);
      push(hk);
    }
  }
  void add(int n, const Hands& h) {
    add(n, h, [](int, Hands&) {});
  }
  const std::vector<Command>& commands() const { return commands_; }
  std::vector<Command> of(K kind) const {
    std::vector<Command> v;
    for (const Command& c : commands_) {
      if (c.kind == kind) v.push_back(c);
    }
    return v;
  }
  int frames() const { return frame_; }
  double t(int frame) const { return double(frame) / fps_; }
  double fps() const { return fps_; }
  const flowsculpt::input::GestureRecognizer& recognizer() const { return *g_; }
  const leap::TrackedFrame& last() const { return last_; }

 private:
  void push(const Hands& h) {
    const leap::ParseResult p = leap::parse_frame(frame_text(frame_, fps_, h));
    ASSERT_TRUE(p.ok()) << p.error.message;
    last_ = tracker_.update(p.frame);
    if (!g_) g_.emplace(leap::leap_gesture_options(tracker_.mapping()));
    for (Command& c : g_->update(last_.hands)) commands_.push_back(std::move(c));
    ++frame_;
  }
  double fps_;
  leap::HandTracker tracker_;
  std::optional<flowsculpt::input::GestureRecognizer> g_;
  std::vector<Command> commands_;
  leap::TrackedFrame last_;
  int frame_ = 0;
};

Hands right(const std::string& fingers, Vec3 palm = {60, 200, 0}) {
  Hands h;
  h.right = true;
  h.right_pose.fingers = fingers;
  h.right_palm = palm;
  return h;
}
Hands with_left(Hands h, const std::string& fingers) {
  h.left = true;
  h.left_pose.fingers = fingers;
  return h;
}

// A weightless canvas with a square of fluid in the middle, the size the mapping fits.
flowsculpt::sph2d::SceneDesc canvas_scene() {
  return flowsculpt::test::weightless_canvas({{{0.35f, 0.35f}, {0.65f, 0.65f}}}, 0.01f);
}

// The right index tip on the canvas sits 22 mm to the thumb side (−x) of the palm.
Vec3 palm_for_tip(Vec2 canvas_tip) {
  return {(canvas_tip.x - 0.5f) * 235.0f + 22.0f, 200.0f + (canvas_tip.y - 0.5f) * 235.0f, 0};
}

// Draws with the right index along `path` (canvas points), one frame per 2 mm of the hand.
void draw(Pipeline& p, Hands base, const std::vector<Vec2>& path) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec2 a = path[i], b = path[i + 1];
    const int n = std::max(1, int(std::ceil(length(b - a) * 235.0f / 2.0f)));
    p.add(n, base, [&](int k, Hands& h) {
      h.right_palm = palm_for_tip(a + (b - a) * (float(k) / float(n)));
    });
  }
}

std::vector<Vec2> circle(Vec2 c, float r, int n = 24) {
  std::vector<Vec2> v;
  for (int k = 0; k <= n; ++k) {
    const float a = 6.2831853f * float(k) / float(n);
    v.push_back(c + Vec2{std::cos(a), std::sin(a)} * r);
  }
  return v;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

TEST(LeapGestures, PoseBuilderGivesTheIntendedFingerStates) {
  for (const char* f : {".....", ".I...", ".IM..", "TI...", "TIM..", ".IMRP", "TIMRP"}) {
    Pipeline p;
    p.add(1, right(f));
    std::string got(5, '.');
    for (int k = 0; k < 5; ++k) {
      if (p.last().hands.right.up[k]) got[std::size_t(k)] = "TIMRP"[k];
    }
    EXPECT_EQ(got, f);
  }
  Pipeline p;
  Hands h = right("TI...");
  h.right_pose.pinch_gap = 10.0f;
  p.add(1, with_left(h, "TIM.."));
  EXPECT_TRUE(p.last().hands.right.up[0] && p.last().hands.right.up[1]);
  EXPECT_FALSE(p.last().hands.right.up[2]);
  EXPECT_NEAR(p.last().right.geometry.pinch_mm, 10.0f, 1e-3f);
  EXPECT_TRUE(p.last().hands.left.up[2]);
}

TEST(LeapGestures, ShapeControlDrawsControlParticlesAndTheLeftClenchAttracts) {
  // Table 1 No. 3 / §4.1: right index draws; left clench attracts.
  Pipeline p;
  p.add(4, right("....."));
  draw(p, right(".I..."), {{0.3f, 0.7f}, {0.7f, 0.7f}});
  p.add(4, right("....."));
  p.add(6, with_left(right("....."), "....."));
  ASSERT_EQ(p.of(K::kStrokeBegin).size(), 1u);
  EXPECT_EQ(p.of(K::kStrokeBegin)[0].target, CommandTarget::kControl);
  // The stroke begins once the pose has held for the debounce (2 frames on: 2 · 2 mm).
  EXPECT_NEAR(p.of(K::kStrokeBegin)[0].point.x, 0.3f + 2.0f * 2.0f / 235.0f, 1e-3f);
  EXPECT_NEAR(p.of(K::kStrokeBegin)[0].point.y, 0.7f, 0.01f);
  EXPECT_GE(p.of(K::kStrokeExtend).size(), 40u);
  ASSERT_EQ(p.of(K::kStrokeEnd).size(), 1u);
  ASSERT_EQ(p.of(K::kAttract).size(), 1u);
  EXPECT_TRUE(p.of(K::kAttract)[0].on);

  flowsculpt::sph2d::ShapeEngine e(canvas_scene());
  play(e, p.commands(), p.t(p.frames()));
  EXPECT_GE(e.control_count(), 8u);  // 0.4 m at 4 particle spacings
  EXPECT_TRUE(e.attracting());
}

TEST(LeapGestures, IndexAndMiddleGenerateFlowWithTheHandSpeed) {
  // No. 4 / §4.2: after a control stroke, right index+middle moving → flow at its speed.
  Pipeline p;
  draw(p, right(".I..."), {{0.3f, 0.6f}, {0.7f, 0.6f}});
  p.add(4, right("....."));
  const Vec3 start = palm_for_tip({0.4f, 0.4f});
  p.add(30, right(".IM..", start), [&](int k, Hands& h) {
    h.right_palm = start + Vec3{2.0f * float(k), 0, 0};  // 2 mm per frame at 110 fps
  });
  p.add(4, right("....."));
  const std::vector<Command> flow = p.of(K::kFlow);
  ASSERT_GE(flow.size(), 2u);
  // 2 mm/frame · 110 frames/s on a canvas of 1/235 m per mm.
  EXPECT_NEAR(flow.front().value, 0.002f * 110.0f * 1000.0f / 235.0f, 0.01f);
  EXPECT_EQ(flow.back().value, 0.0f);

  flowsculpt::sph2d::ShapeEngine e(canvas_scene());
  play(e, std::vector<Command>(p.commands().begin(), p.commands().end() - 1), p.t(p.frames() - 4));
  EXPECT_GT(e.flow_speed(), 0.5f);
}

TEST(LeapGestures, LeftThumbIndexSelectsFluidInsideTheLasso) {
  // No. 5 / §4.3 (fluid): left TI... held, right index draws a lasso, left clench selects.
  Pipeline p;
  p.add(4, with_left(right("....."), "TI..."));
  draw(p, with_left(right(".I..."), "TI..."), circle({0.4f, 0.4f}, 0.08f));
  p.add(4, with_left(right("....."), "TI..."));
  p.add(5, with_left(right("....."), "....."));
  ASSERT_EQ(p.of(K::kStrokeBegin).size(), 1u);
  EXPECT_EQ(p.of(K::kStrokeBegin)[0].target, CommandTarget::kLasso);
  ASSERT_EQ(p.of(K::kSelect).size(), 1u);
  EXPECT_EQ(p.of(K::kSelect)[0].target, CommandTarget::kFluid);
  EXPECT_TRUE(p.of(K::kAttract).empty()) << "the clench confirmed, it did not attract";

  flowsculpt::sph2d::ShapeEngine e(canvas_scene());
  play(e, p.commands(), p.t(p.frames()));
  const auto sel = e.fluid_selected();
  const auto on = std::count(sel.begin(), sel.end(), std::uint8_t(1));
  EXPECT_GT(on, 10);
  EXPECT_LT(on, std::ptrdiff_t(sel.size()) / 2) << "only the fluid inside the lasso";
}

TEST(LeapGestures, LeftThumbIndexMiddleSelectsControlThenRightScalesAndAllUpStops) {
  // No. 5 (control) and No. 6 / §4.4: select control particles, .IM.. → TIM.. scales,
  // TIMRP stops.
  Pipeline p;
  draw(p, right(".I..."), circle({0.5f, 0.5f}, 0.1f));  // control particles
  p.add(4, right("....."));
  p.add(4, with_left(right("....."), "TIM.."));
  draw(p, with_left(right(".I..."), "TIM.."), circle({0.5f, 0.5f}, 0.18f));
  p.add(4, with_left(right("....."), "TIM.."));
  p.add(5, with_left(right("....."), "....."));
  p.add(5, right(".IM.."));
  p.add(60, right("TIM.."));
  const int stop_at = p.frames();
  p.add(6, right("TIMRP"));
  ASSERT_EQ(p.of(K::kSelect).size(), 1u);
  EXPECT_EQ(p.of(K::kSelect)[0].target, CommandTarget::kControl);
  const std::vector<Command> scale = p.of(K::kScale);
  ASSERT_EQ(scale.size(), 2u);
  EXPECT_TRUE(scale[0].on);
  EXPECT_FALSE(scale[1].on);
  EXPECT_LE(scale[1].t - p.t(stop_at), 0.1);

  flowsculpt::sph2d::ShapeEngine e(canvas_scene());
  play(e, std::vector<Command>(p.commands().begin(), p.commands().end() - 1), scale[1].t);
  EXPECT_TRUE(e.scaling());
  EXPECT_LT(e.scale(), 0.9f) << "the selected control interval narrowed";
  ASSERT_TRUE(e.apply(scale[1]).ok());
  EXPECT_FALSE(e.scaling());
}

TEST(LeapGestures, ThumbIndexTouchAndDistanceSetTheViscosity) {
  // No. 7 / §4.5: tips together latch ν_max; the interval then sets ν = s · ν_max.
  Pipeline p;
  Hands h = right("TI...");
  h.right_pose.pinch_gap = 8.0f;
  p.add(5, h);
  p.add(40, h, [](int k, Hands& hk) { hk.right_pose.pinch_gap = 8.0f + 1.5f * float(k); });
  ASSERT_EQ(p.of(K::kViscosityBegin).size(), 1u);
  const std::vector<Command> v = p.of(K::kViscosity);
  ASSERT_GE(v.size(), 5u);
  for (std::size_t i = 1; i < v.size(); ++i) EXPECT_GT(v[i].value, v[i - 1].value);
  // 66.5 mm of a 125 mm hand (40 mm to the middle knuckle + 85 mm of finger), for the 115 mm
  // reference hand, over the 100 mm reference.
  EXPECT_NEAR(p.last().right.geometry.size_mm, 125.0f, 0.5f);
  EXPECT_NEAR(v.back().value, 66.5f / 125.0f * 115.0f / 100.0f, 0.02f);

  flowsculpt::sph2d::ShapeEngine e(canvas_scene());
  play(e, p.commands(), p.t(p.frames()));
  EXPECT_NEAR(e.solver().physics().viscosity, v.back().value * p.of(K::kViscosityBegin)[0].value,
              1e-6f);
}

TEST(LeapGestures, FingersTogetherExceptThumbToggleTouch) {
  // No. 1 / §4.6: .IMRP put together toggles the hand outline as a solid.
  // The hand is held above the fluid (the outline does not cover it).
  const Vec3 at = palm_for_tip({0.75f, 0.85f});
  Pipeline p;
  p.add(5, right(".IMRP", at));
  p.add(5, right(".....", at));
  ASSERT_FALSE(p.of(K::kTouch).empty());
  EXPECT_TRUE(p.of(K::kTouch).front().on);
  EXPECT_GE(p.of(K::kTouch).front().points.size(), 8u);
  {
    flowsculpt::sph2d::ShapeEngine e(canvas_scene());
    play(e, p.commands(), p.t(p.frames()));
    EXPECT_TRUE(e.solver().has_moving_obstacle());
  }
  p.add(5, right(".IMRP", at));
  EXPECT_FALSE(p.of(K::kTouch).back().on);
  flowsculpt::sph2d::ShapeEngine e(canvas_scene());
  play(e, p.commands(), p.t(p.frames()));
  EXPECT_FALSE(e.solver().has_moving_obstacle());
}

TEST(LeapGestures, BothHandsOpenForASecondReset) {
  // Table 1 No. 2.
  Pipeline p;
  draw(p, right(".I..."), {{0.3f, 0.7f}, {0.7f, 0.7f}});
  p.add(4, right("....."));
  p.add(130, with_left(right("TIMRP"), "TIMRP"));
  ASSERT_EQ(p.of(K::kReset).size(), 1u);
  flowsculpt::sph2d::ShapeEngine e(canvas_scene());
  play(e, p.commands(), p.t(p.frames()));
  EXPECT_EQ(e.control_count(), 0u);
}

TEST(LeapGestures, AOneFrameFlickerNeverFires) {
  for (const char* f : {".I...", ".IM..", "TIM..", "TIMRP", ".IMRP"}) {
    Pipeline p;
    p.add(6, right("....."));
    p.add(1, right(f));
    p.add(6, right("....."));
    EXPECT_TRUE(p.commands().empty()) << f;
  }
  Pipeline p;
  p.add(6, right("....."));
  p.add(1, with_left(right("....."), "....."));
  p.add(6, right("....."));
  EXPECT_TRUE(p.commands().empty()) << "left clench flicker";
}

TEST(LeapGestures, CommandsFollowThePoseWithin100msOfFrameTime) {
  // Frame time, not wall time: the pose changes on frame k; its command must carry a time
  // at most 100 ms later, at the rates of the shared recordings (110 and 49 fps).
  for (const double fps : {110.0, 49.0, 30.0}) {
    Pipeline p(fps);
    p.add(5, right("....."));
    const int begin = p.frames();
    p.add(10, right(".I..."));
    const int end = p.frames();
    p.add(10, right("....."));
    const int clench = p.frames();
    p.add(10, with_left(right("....."), "....."));
    ASSERT_EQ(p.of(K::kStrokeBegin).size(), 1u) << fps;
    ASSERT_EQ(p.of(K::kStrokeEnd).size(), 1u) << fps;
    ASSERT_EQ(p.of(K::kAttract).size(), 1u) << fps;
    const double lat[3] = {p.of(K::kStrokeBegin)[0].t - p.t(begin),
                           p.of(K::kStrokeEnd)[0].t - p.t(end),
                           p.of(K::kAttract)[0].t - p.t(clench)};
    for (double l : lat) {
      EXPECT_GE(l, 0.0);
      EXPECT_LE(l, 0.100 + 1e-9) << fps << " fps";
    }
  }
}

TEST(LeapGestures, ReplayingTheRecordingsGivesTheExpectedPoses) {
  const std::string dir = std::string(FLOWSCULPT_SHARED_DATA_DIR) + "/leap";
  if (!std::filesystem::exists(dir + "/gun.json")) {
    GTEST_SKIP() << "../shared/data/leap not found: " << dir;
  }
  // The debounced right-hand pose sequence from our finger states, and the same from the
  // tracker's own `extended` labels through the same recognizer: they must agree.
  auto poses = [&](const char* name, bool labels) {
    auto rec = leap::load_recording(dir + "/" + name + ".json");
    EXPECT_TRUE(rec.ok());
    leap::HandTracker tracker;
    std::optional<flowsculpt::input::GestureRecognizer> g;
    std::vector<std::string> seq;  // run-length: each debounced pose once
    for (const leap::LeapFrame& f : rec.value().frames) {
      leap::TrackedFrame t = tracker.update(f);
      if (!g) g.emplace(leap::leap_gesture_options(tracker.mapping()));
      if (labels) {
        for (auto* side : {&t.left, &t.right}) {
          if (!side->present) continue;
          auto& hs = side == &t.left ? t.hands.left : t.hands.right;
          for (int k = 0; k < 5; ++k) hs.up[k] = side->source->fingers[std::size_t(k)].extended;
        }
      }
      (void)g->update(t.hands);
      const std::string s =
          std::string(to_string(g->left_pose())) + "/" + std::string(to_string(g->right_pose()));
      if (seq.empty() || seq.back() != s) seq.push_back(s);
    }
    return seq;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(poses("gun", false), (V{"absent/absent", "absent/thumb_index"}));
  for (const char* name :
       {"grab", "pinch", "gun", "HandSplay-110fps", "confidence2-49fps", "waiting-short"}) {
    const V ours = poses(name, false), ref = poses(name, true);
    std::string s;
    for (const auto& x : ours) s += " " + x;
    std::printf("%s:%s\n", name, s.c_str());
    // Up to interludes of "other" on the right (a combination without a command of its own,
    // e.g. grab's fingers folding one by one a frame apart from the labels): same sequence.
    auto commanding = [](const V& v) {
      V out;
      for (const auto& x : v) {
        if (x.ends_with("/other")) continue;
        if (out.empty() || out.back() != x) out.push_back(x);
      }
      return out;
    };
    EXPECT_EQ(commanding(ours), commanding(ref)) << name;
  }
  const V grab = poses("grab", false);
  EXPECT_NE(std::find(grab.begin(), grab.end(), "absent/fist"), grab.end());
}

TEST(LeapGestures, SketchRightPinchDrawsAndLeftPalmIsTheHandSphere) {
  leap::HandTracker tracker;
  leap::SketchHands hands(flowsculpt::core::Box3{{-1, 0, -1}, {1, 2, 1}});
  std::vector<Command> cmds;
  std::int64_t frame_no = 0;
  auto feed = [&](int n, Hands h, auto move) {
    for (int k = 0; k < n; ++k) {
      Hands hk = h;
      move(k, hk);
      const leap::ParseResult p = leap::parse_frame(frame_text(frame_no++, 110.0, hk));
      ASSERT_TRUE(p.ok());
      for (Command& c : hands.update(tracker.update(p.frame), p.frame)) cmds.push_back(c);
    }
  };
  Hands open = right("TI...", {60, 200, 60});  // palm over the user's side: the tips inside
  open.right_pose.pinch_gap = 60.0f;
  Hands pinched = open;
  pinched.right_pose.pinch_gap = 10.0f;
  feed(5, open, [](int, Hands&) {});
  feed(1, pinched, [](int, Hands&) {});  // a one-frame pinch: nothing
  feed(3, open, [](int, Hands&) {});
  EXPECT_TRUE(cmds.empty());
  feed(40, with_left(pinched, "TIMRP"), [](int k, Hands& h) {
    h.right_palm = h.right_palm + Vec3{-2.0f * float(k), 0, 0};
    h.left_palm = h.left_palm + Vec3{1.0f * float(k), 0, 0};
  });
  feed(5, open, [](int, Hands&) {});
  auto count = [&](K kind) {
    return std::count_if(cmds.begin(), cmds.end(),
                         [&](const Command& c) { return c.kind == kind; });
  };
  EXPECT_EQ(count(K::kBrushBegin), 1);
  EXPECT_GE(count(K::kBrushExtend), 10);
  EXPECT_EQ(count(K::kBrushEnd), 1);
  EXPECT_GE(count(K::kHand), 10);
  EXPECT_FALSE(cmds.back().on);  // the left hand left: sphere off
  EXPECT_EQ(cmds.back().kind, K::kHand);
  for (const Command& c : cmds) {
    EXPECT_TRUE((flowsculpt::core::Box3{{-1, 0, -1}, {1, 2, 1}}).contains(c.position));
  }
  flowsculpt::sketch3d::EngineParams ep;
  ep.volume = {{-1, 0, -1}, {1, 2, 1}};
  auto sketch = flowsculpt::sketch3d::Sketch::create(ep);
  ASSERT_TRUE(sketch.ok()) << sketch.error().message;
  flowsculpt::session::Player player(sketch.value(), cmds, "leap sketch");
  player.advance_to(cmds.back().t + 0.05);
  EXPECT_TRUE(player.warnings().empty()) << player.warnings().front();
  EXPECT_GT(sketch.value().engine().active_count(), 100u);
}
