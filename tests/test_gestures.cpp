// Seed 000 Table 1 gesture commands: recorded finger-state sequences (built here with a small
// timeline helper) must produce exactly the expected Command sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/command.hpp"
#include "core/polygon.hpp"
#include "input/gesture_table.hpp"
#include "input/hand_state.hpp"
#include "support/commands.hpp"
#include "support/text.hpp"

// Readable gtest messages for the recognizer's enums.
namespace flowsculpt::input {
void PrintTo(HandPose p, std::ostream* os) { *os << to_string(p); }
void PrintTo(GestureMode m, std::ostream* os) { *os << to_string(m); }
}  // namespace flowsculpt::input

namespace {

using flowsculpt::core::Command;
using flowsculpt::core::CommandKind;
using flowsculpt::core::CommandTarget;
using flowsculpt::core::Vec2;
using flowsculpt::input::GestureMode;
using flowsculpt::input::GestureOptions;
using flowsculpt::input::GestureRecognizer;
using flowsculpt::input::HandFrame;
using flowsculpt::input::HandPose;
using flowsculpt::input::HandState;
using flowsculpt::input::Side;
namespace finger = flowsculpt::input::finger;

constexpr double kDt = 1.0 / 64.0;  // exact in binary, so frame times and hold times are exact
const Vec2 kLeftPalm{0.2f, 0.3f};
const Vec2 kRightPalm{0.5f, 0.3f};

// Tip offsets from the palm of a raised finger [m]; a lowered finger's tip is at 30 %. Raised
// neighbours are 3.2–3.6 cm apart, so ".IMRP" with these tips is spread, not together.
constexpr Vec2 kUpTip[5] = {
    {-0.06f, 0.03f}, {-0.03f, 0.09f}, {0.0f, 0.10f}, {0.03f, 0.09f}, {0.06f, 0.07f}};

// A present hand whose raised fingers are spelled thumb..pinky, '.' for lowered: ".I..".
HandState hand(std::string_view fingers, Vec2 palm) {
  HandState h;
  h.present = true;
  h.palm = palm;
  for (int f = 0; f < 5; ++f) {
    h.up[f] = fingers[std::size_t(f)] != '.';
    h.tip[f] = palm + kUpTip[f] * (h.up[f] ? 1.0f : 0.3f);
  }
  h.pinch = length(h.tip[finger::kThumb] - h.tip[finger::kIndex]);
  return h;
}
HandState R(std::string_view fingers) { return hand(fingers, kRightPalm); }
HandState L(std::string_view fingers) { return hand(fingers, kLeftPalm); }
HandState absent() { return {}; }

// Right ".IMRP" with the four tips 1.5 cm apart: "put together" (§4.6).
HandState together(Vec2 palm = kRightPalm) {
  HandState h = hand(".IMRP", palm);
  for (int f = finger::kIndex; f <= finger::kPinky; ++f) {
    h.tip[f] = palm + Vec2{-0.015f + 0.015f * float(f - finger::kIndex), 0.09f};
  }
  return h;
}

// Right "TI..." with the thumb and index tips `d` metres apart (§4.5).
HandState pinch(float d, Vec2 palm = kRightPalm) {
  HandState h = hand("TI...", palm);
  h.tip[finger::kIndex] = h.tip[finger::kThumb] + Vec2{d, 0.0f};
  h.pinch = d;
  return h;
}

// Moves a whole hand (palm and tips) by `d`.
HandState shifted(HandState h, Vec2 d) {
  h.palm = h.palm + d;
  for (Vec2& tip : h.tip) tip = tip + d;
  return h;
}

// A recorded session under construction: frame i is at t = i · kDt.
class Timeline {
 public:
  // Appends `n` frames with these hands.
  Timeline& add(int n, const HandState& left, const HandState& right) {
    for (int i = 0; i < n; ++i) push(left, right);
    return *this;
  }
  // Appends `n` frames in which the right hand moves by `step` per frame from `right`; the
  // first appended frame is already one step on.
  Timeline& move(int n, const HandState& left, const HandState& right, Vec2 step) {
    for (int i = 1; i <= n; ++i) push(left, shifted(right, step * float(i)));
    return *this;
  }
  int size() const { return int(frames_.size()); }
  const HandFrame& operator[](int i) const { return frames_[std::size_t(i)]; }
  const std::vector<HandFrame>& frames() const { return frames_; }

 private:
  void push(const HandState& left, const HandState& right) {
    HandFrame f;
    f.t = double(frames_.size()) * kDt;
    f.left = left;
    f.right = right;
    frames_.push_back(f);
  }
  std::vector<HandFrame> frames_;
};

std::vector<Command> run(GestureRecognizer& g, const Timeline& tl) {
  std::vector<Command> out;
  for (const HandFrame& f : tl.frames()) {
    for (Command& c : g.update(f)) out.push_back(std::move(c));
  }
  return out;
}
std::vector<Command> run(const Timeline& tl, GestureOptions o = {}) {
  GestureRecognizer g(o);
  return run(g, tl);
}

// Expected commands, stamped with the time of frame `f`.
Command at(int f, CommandKind kind) { return flowsculpt::test::command(double(f) * kDt, kind); }
Command stroke(int f, CommandKind kind, CommandTarget target, Vec2 p = {}) {
  return flowsculpt::test::stroke(double(f) * kDt, kind, p, target);
}
Command onoff(int f, CommandKind kind, bool on) {
  return flowsculpt::test::on_off(double(f) * kDt, kind, on);
}
Command valued(int f, CommandKind kind, float value) {
  return flowsculpt::test::valued(double(f) * kDt, kind, value);
}
Command select(int f, CommandTarget target) {
  Command c = at(f, CommandKind::kSelect);
  c.target = target;
  return c;
}
Command touch_on(int f, const HandState& h, float margin = GestureOptions{}.touch_margin) {
  Command c = onoff(f, CommandKind::kTouch, true);
  c.points = flowsculpt::input::hand_outline(h, margin);
  return c;
}

std::string describe(const Command& c) {
  std::ostringstream s;
  s << "t=" << c.t << " " << flowsculpt::core::to_string(c.kind)
    << " target=" << flowsculpt::core::to_string(c.target) << " on=" << c.on << " value=" << c.value
    << " point=(" << c.point.x << "," << c.point.y << ")"
    << " points=" << c.points.size();
  return s.str();
}
std::string describe(const std::vector<Command>& v) {
  std::string s;
  for (const Command& c : v) s += "\n  " + describe(c);
  return s.empty() ? "\n  (none)" : s;
}

bool near(float a, float b) { return std::fabs(a - b) <= 1e-6f + 1e-4f * std::fabs(b); }
bool near(Vec2 a, Vec2 b) { return near(a.x, b.x) && near(a.y, b.y); }

// Full comparison of two command sequences; floats within a 1e-4 relative tolerance.
::testing::AssertionResult same(const std::vector<Command>& got, const std::vector<Command>& want) {
  bool ok = got.size() == want.size();
  for (std::size_t i = 0; ok && i < got.size(); ++i) {
    const Command& a = got[i];
    const Command& b = want[i];
    ok = a.t == b.t && a.kind == b.kind && a.target == b.target && a.on == b.on &&
         near(a.value, b.value) && near(a.point, b.point) && a.name == b.name &&
         a.points.size() == b.points.size();
    for (std::size_t k = 0; ok && k < a.points.size(); ++k) ok = near(a.points[k], b.points[k]);
  }
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got:" << describe(got) << "\nwant:" << describe(want);
}

using K = CommandKind;
using T = CommandTarget;

// ----------------------------------------------------------------------------------------------

TEST(Gestures, ClassifiesTheFingerCombinations) {
  const GestureOptions o;
  struct Row {
    HandState h;
    HandPose left, right;
  };
  const Row rows[] = {
      {absent(), HandPose::kAbsent, HandPose::kAbsent},
      {R("....."), HandPose::kFist, HandPose::kFist},
      {R(".I..."), HandPose::kOther, HandPose::kIndex},
      {R(".IM.."), HandPose::kOther, HandPose::kIndexMiddle},
      {R("TI..."), HandPose::kThumbIndex, HandPose::kThumbIndex},
      {pinch(0.01f), HandPose::kThumbIndex, HandPose::kPinch},
      {pinch(0.03f), HandPose::kThumbIndex, HandPose::kThumbIndex},
      {R("TIM.."), HandPose::kThumbIndexMiddle, HandPose::kThumbIndexMiddle},
      {R(".IMRP"), HandPose::kOther, HandPose::kOther},
      {together(), HandPose::kFourTogether, HandPose::kFourTogether},  // either hand touches
      {R("TIMRP"), HandPose::kAllFive, HandPose::kAllFive},
      {R("T...."), HandPose::kOther, HandPose::kOther},
  };
  for (const Row& r : rows) {
    EXPECT_EQ(classify(r.h, Side::kLeft, o), r.left) << to_string(r.left);
    EXPECT_EQ(classify(r.h, Side::kRight, o), r.right) << to_string(r.right);
  }
}

TEST(Gestures, ControlStrokeBeginsExtendsAndEnds) {
  // §4.1: right index only draws control particles along the index tip.
  Timeline tl;
  tl.add(3, absent(), R("....."))                              // 0-2: fist settles
      .move(12, absent(), R(".I..."), {0.002f, 0.0f})          // 3-14: index up, moving
      .add(3, absent(), shifted(R("....."), {0.024f, 0.0f}));  // 15-17: fist
  const auto tip = [&](int f) { return tl[f].right.tip[finger::kIndex]; };
  // Debounce 3: the pose counts on frame 5; then a point each 6 mm (3 frames ≥ 5 mm).
  const std::vector<Command> want = {
      stroke(5, K::kStrokeBegin, T::kControl, tip(5)),
      stroke(8, K::kStrokeExtend, T::kControl, tip(8)),
      stroke(11, K::kStrokeExtend, T::kControl, tip(11)),
      stroke(14, K::kStrokeExtend, T::kControl, tip(14)),
      stroke(17, K::kStrokeEnd, T::kControl),
  };
  GestureRecognizer g;
  EXPECT_TRUE(same(run(g, tl), want));
  EXPECT_TRUE(g.has_control_particles());
  EXPECT_EQ(g.state(), GestureMode::kIdle);
}

TEST(Gestures, MovingIndexTipGivesEvenlySpacedExtends) {
  for (const float step : {0.0015f, 0.002f, 0.0035f}) {
    Timeline tl;
    tl.move(60, absent(), R(".I..."), {step * 0.6f, step * 0.8f});
    std::vector<Command> got = run(tl);
    ASSERT_GE(got.size(), 4u);
    EXPECT_EQ(got.front().kind, K::kStrokeBegin);
    // The smallest whole number of frames whose travel reaches 5 mm.
    const int every = int(std::ceil(0.005f / step));
    const float spacing = float(every) * step;
    std::vector<Command> want = {got.front()};
    for (int f = 2 + every; f < 60; f += every) {
      want.push_back(stroke(f, K::kStrokeExtend, T::kControl, tl[f].right.tip[1]));
    }
    EXPECT_TRUE(same(got, want)) << "step " << step;
    for (std::size_t i = 2; i < got.size(); ++i) {
      EXPECT_NEAR(length(got[i].point - got[i - 1].point), spacing, 1e-5f) << "step " << step;
    }
  }
}

TEST(Gestures, OneFrameFlickerProducesNothing) {
  const HandState poses[] = {R(".I..."), R(".IM.."),   R("TIM.."),
                             R("TIMRP"), pinch(0.01f), together()};
  for (const HandState& p : poses) {
    Timeline tl;
    tl.add(5, L("..M.."), R(".....")).add(1, L("..M.."), p).add(5, L("..M.."), R("....."));
    EXPECT_TRUE(same(run(tl), {}));
  }
  for (const HandState& l : {L("....."), L("TI..."), L("TIM..")}) {
    Timeline tl;
    tl.add(5, L("..M.."), R(".....")).add(1, l, R(".....")).add(5, L("..M.."), R("....."));
    EXPECT_TRUE(same(run(tl), {}));
  }
}

TEST(Gestures, TwoFrameFlickerWithDebounceThreeProducesNothing) {
  Timeline tl;
  tl.add(5, L("..M.."), R(".....")).add(2, L("....."), R(".I...")).add(5, L("..M.."), R("....."));
  EXPECT_TRUE(same(run(tl), {}));
  // The same recording with debounce 2 does fire: the flicker is what debounce suppresses.
  GestureOptions two;
  two.debounce_frames = 2;
  const std::vector<Command> want = {
      onoff(6, K::kAttract, true),
      stroke(6, K::kStrokeBegin, T::kControl, R(".I...").tip[finger::kIndex]),
      stroke(8, K::kStrokeEnd, T::kControl),
      onoff(8, K::kAttract, false),
  };
  EXPECT_TRUE(same(run(tl, two), want));
}

TEST(Gestures, FlickerInsideAStrokeNeitherEndsNorExtendsIt) {
  Timeline tl;
  HandState far = shifted(R("....."), {0.05f, 0.0f});  // a glitch frame with a wild position
  tl.add(4, absent(), R(".I...")).add(1, absent(), far).add(2, absent(), R(".I..."));
  tl.add(1, absent(), absent()).add(3, absent(), R(".I...")).add(3, absent(), R("....."));
  const std::vector<Command> want = {
      stroke(2, K::kStrokeBegin, T::kControl, R(".I...").tip[finger::kIndex]),
      stroke(13, K::kStrokeEnd, T::kControl),
  };
  EXPECT_TRUE(same(run(tl), want));
}

TEST(Gestures, LeftClenchAttractsAndUnclenchStops) {
  // §4.1: attraction acts while the left hand is clenched.
  Timeline tl;
  tl.add(3, L("....."), absent()).add(10, L("....."), absent()).add(3, L("TIMRP"), absent());
  tl.add(3, L("....."), absent()).add(3, absent(), absent());
  const std::vector<Command> want = {
      onoff(2, K::kAttract, true), onoff(15, K::kAttract, false), onoff(18, K::kAttract, true),
      onoff(21, K::kAttract, false),  // the hand left the tracker
  };
  EXPECT_TRUE(same(run(tl), want));
}

// A completed control stroke, frames 0-6; flow needs control particles (§4.2).
Timeline with_control_stroke() {
  Timeline tl;
  tl.add(4, absent(), R(".I...")).add(3, absent(), R("....."));
  return tl;
}
const std::vector<Command> kControlStroke = {
    stroke(2, K::kStrokeBegin, T::kControl, R(".I...").tip[finger::kIndex]),
    stroke(6, K::kStrokeEnd, T::kControl),
};
std::vector<Command> operator+(std::vector<Command> a, const std::vector<Command>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(Gestures, FlowSpeedFollowsTheHandSpeed) {
  Timeline tl = with_control_stroke();
  // 7-19: index+middle at 4 mm/frame = 0.256 m/s; 20-29 at 8 mm/frame = 0.512 m/s; 30-32 fist.
  const HandState two = R(".IM..");
  tl.move(13, absent(), two, {0.004f, 0.0f});
  const HandState from = shifted(two, {0.052f, 0.0f});
  tl.move(10, absent(), from, {0.008f, 0.0f});
  tl.add(3, absent(), shifted(R("....."), {0.132f, 0.0f}));
  // Pose counts on frame 9; speed = path over the last 4 intervals / their duration.
  const std::vector<Command> want =
      kControlStroke +
      std::vector<Command>{
          valued(10, K::kFlow, 0.256f), valued(20, K::kFlow, 0.320f),  // (3·4 + 8) mm / 4 frames
          valued(21, K::kFlow, 0.384f), valued(22, K::kFlow, 0.448f),
          valued(23, K::kFlow, 0.512f), valued(32, K::kFlow, 0.0f),
      };
  GestureRecognizer g;
  const std::vector<Command> got = run(g, tl);
  EXPECT_TRUE(same(got, want));
  for (std::size_t i = 3; i + 1 < got.size(); ++i) EXPECT_GT(got[i].value, got[i - 1].value);
}

TEST(Gestures, FlowIsReEmittedOnlyWhenTheSpeedChangesByMoreThanFivePercent) {
  Timeline tl = with_control_stroke();
  const HandState two = R(".IM..");
  tl.move(8, absent(), two, {0.008f, 0.0f});                             // 7-14: 0.512 m/s
  tl.move(8, absent(), shifted(two, {0.064f, 0.0f}), {0.00825f, 0.0f});  // 15-22: 0.528
  tl.move(8, absent(), shifted(two, {0.130f, 0.0f}), {0.0085f, 0.0f});   // 23-30: 0.544
  tl.add(3, absent(), R("....."));                                       // 31-33
  // 0.528 is within 5 % of 0.512 (though 0.016 m/s above it); the window average passes
  // 0.512 · 1.05 = 0.5376 on frame 25: (8.25 + 3 · 8.5) mm / 4 frames = 0.540 m/s.
  EXPECT_TRUE(same(run(tl), kControlStroke + std::vector<Command>{
                                                 valued(10, K::kFlow, 0.512f),
                                                 valued(25, K::kFlow, 0.540f),
                                                 valued(33, K::kFlow, 0.0f),
                                             }));
}

TEST(Gestures, FlowScalesWithGainAndNeedsControlParticles) {
  Timeline tl;
  tl.move(8, absent(), R(".IM.."), {0.004f, 0.0f}).add(3, absent(), R("....."));
  EXPECT_TRUE(same(run(tl), {}));  // no control stroke yet: no flow

  Timeline tl2 = with_control_stroke();
  tl2.move(8, absent(), R(".IM.."), {0.0f, -0.002f}).add(3, absent(), R("....."));
  GestureOptions o;
  o.flow_gain = 2.0f;
  EXPECT_TRUE(same(run(tl2, o), kControlStroke + std::vector<Command>{
                                                     valued(10, K::kFlow, 0.256f),
                                                     valued(17, K::kFlow, 0.0f),
                                                 }));
  // A still hand: no flow command at all, so none to stop either.
  Timeline tl3 = with_control_stroke();
  tl3.add(8, absent(), R(".IM..")).add(3, absent(), R("....."));
  EXPECT_TRUE(same(run(tl3), kControlStroke));
}

TEST(Gestures, RangeSpecificationSelectsFluid) {
  // §4.3: left index+thumb up → the right index draws a lasso; the left clench selects.
  Timeline tl;
  tl.add(3, L("TI..."), absent())                        // 0-2: range pose (fluid)
      .move(10, L("TI..."), R(".I..."), {0.003f, 0.0f})  // 3-12: lasso
      .add(3, L("TI..."), R("....."))                    // 13-15: right fist closes it
      .add(3, L("....."), R("....."))                    // 16-18: clench confirms
      .add(3, L("TIMRP"), R("....."))                    // 19-21: release: no attract off
      .add(3, L("....."), R("....."));                   // 22-24: a new clench attracts
  const auto tip = [&](int f) { return tl[f].right.tip[finger::kIndex]; };
  const std::vector<Command> want = {
      stroke(5, K::kStrokeBegin, T::kLasso, tip(5)),
      stroke(7, K::kStrokeExtend, T::kLasso, tip(7)),
      stroke(9, K::kStrokeExtend, T::kLasso, tip(9)),
      stroke(11, K::kStrokeExtend, T::kLasso, tip(11)),
      stroke(15, K::kStrokeEnd, T::kLasso),
      select(18, T::kFluid),
      onoff(24, K::kAttract, true),
  };
  GestureRecognizer g;
  EXPECT_TRUE(same(run(g, tl), want));
  EXPECT_FALSE(g.has_control_particles());  // a lasso is not a control stroke
}

TEST(Gestures, RangeSpecificationSelectsControlAndClenchClosesAnOpenLasso) {
  Timeline tl;
  tl.add(3, L("TIM.."), absent())                               // 0-2: range pose (control)
      .move(4, L("TIM.."), R(".I..."), {0.006f, 0.0f})          // 3-6: lasso
      .add(3, L("....."), shifted(R(".I..."), {0.024f, 0.0f}))  // 7-9: clench, index still up
      .add(3, L("....."), R("....."));                          // 10-12: no second end
  const auto tip = [&](int f) { return tl[f].right.tip[finger::kIndex]; };
  const std::vector<Command> want = {
      stroke(5, K::kStrokeBegin, T::kLasso, tip(5)),
      stroke(6, K::kStrokeExtend, T::kLasso, tip(6)),
      stroke(9, K::kStrokeEnd, T::kLasso),
      select(9, T::kControl),
  };
  EXPECT_TRUE(same(run(tl), want));
}

TEST(Gestures, StrokeTargetIsDecidedWhenTheStrokeBegins) {
  // The left range pose taken during a control stroke does not turn it into a lasso; a
  // control stroke begun after an unconfirmed lasso abandons that lasso.
  Timeline tl;
  tl.add(4, L("..M.."), R(".I..."))     // 0-3: control stroke begins at 2
      .add(4, L("TI..."), R(".I..."))   // 4-7: range pose while drawing
      .add(3, L("TI..."), R("....."))   // 8-10: control stroke ends
      .add(3, L("TI..."), R(".I..."))   // 11-13: now a lasso
      .add(3, L("..M.."), R("....."))   // 14-16: lasso closed (pending)
      .add(3, L("..M.."), R(".I..."))   // 17-19: control stroke: lasso abandoned
      .add(3, L("..M.."), R("....."))   // 20-22
      .add(3, L("....."), R("....."));  // 23-25: clench attracts, selects nothing
  const Vec2 p = R(".I...").tip[finger::kIndex];
  const std::vector<Command> want = {
      stroke(2, K::kStrokeBegin, T::kControl, p),
      stroke(10, K::kStrokeEnd, T::kControl),
      stroke(13, K::kStrokeBegin, T::kLasso, p),
      stroke(16, K::kStrokeEnd, T::kLasso),
      stroke(19, K::kStrokeBegin, T::kControl, p),
      stroke(22, K::kStrokeEnd, T::kControl),
      onoff(25, K::kAttract, true),
  };
  EXPECT_TRUE(same(run(tl), want));
}

TEST(Gestures, ScalingStartsFromTheFlowPoseAndStopsWithAllFive) {
  // §4.4 / Table 1 "4 →": index+middle, then raise the thumb; all five stop it.
  Timeline tl;
  tl.add(3, absent(), R(".IM.."))     // 0-2
      .add(3, absent(), R("TIM.."))   // 3-5: scale on
      .add(3, absent(), R("....."))   // 6-8: scaling goes on
      .add(3, absent(), R("TIMRP"))   // 9-11: scale off
      .add(3, absent(), R("TIM.."))   // 12-14: not from the flow pose: nothing
      .add(3, absent(), R("TIMRP"));  // 15-17: nothing to stop
  const std::vector<Command> want = {
      onoff(5, K::kScale, true),
      onoff(11, K::kScale, false),
  };
  EXPECT_TRUE(same(run(tl), want));
}

TEST(Gestures, ScalingAfterFlowStopsTheFlowFirst) {
  Timeline tl = with_control_stroke();
  tl.move(6, absent(), R(".IM.."), {0.004f, 0.0f})             // 7-12: flow
      .add(3, absent(), shifted(R("TIM.."), {0.024f, 0.0f}));  // 13-15
  const std::vector<Command> want = kControlStroke + std::vector<Command>{
                                                         valued(10, K::kFlow, 0.256f),
                                                         valued(15, K::kFlow, 0.0f),
                                                         onoff(15, K::kScale, true),
                                                     };
  EXPECT_TRUE(same(run(tl), want));
}

TEST(Gestures, ViscosityBeginsWithThePinchAndFollowsTheInterval) {
  // §4.5: tips together latch ν_max; then s = interval / 10 cm, emitted when it moves > 0.01.
  Timeline tl;
  tl.add(3, absent(), pinch(0.010f));  // 0-2: begins at 2 (s = 0.1)
  for (int k = 1; k <= 8; ++k) tl.add(1, absent(), pinch(0.010f + 0.0006f * float(k)));  // 3-10
  tl.add(1, absent(), pinch(0.150f));  // 11: beyond the reference: s = 1
  tl.add(3, absent(), R("....."));     // 12-14: thumb and index down: ends
  tl.add(3, absent(), pinch(0.05f));   // 15-17: apart, not together: nothing
  const std::vector<Command> want = {
      valued(2, K::kViscosityBegin, 0.05f), valued(4, K::kViscosity, 0.112f),
      valued(6, K::kViscosity, 0.124f),     valued(8, K::kViscosity, 0.136f),
      valued(10, K::kViscosity, 0.148f),    valued(11, K::kViscosity, 1.0f),
  };
  GestureRecognizer g;
  EXPECT_TRUE(same(run(g, tl), want));
  EXPECT_EQ(g.state(), GestureMode::kIdle);
}

TEST(Gestures, TouchTogglesAndTheOutlineFollowsTheHand) {
  // §4.6: four fingers together (thumb down) toggles touching; the outline moves with the hand.
  Timeline tl;
  const Vec2 d{0.003f, 0.001f};
  tl.add(3, absent(), together())                       // 0-2: on
      .move(3, absent(), together(), d)                 // 3-5: moves every frame
      .add(3, absent(), shifted(together(), d * 3.0f))  // 6-8: still: nothing
      .add(3, absent(), shifted(R("....."), d * 3.0f))  // 9-11: release (fingers fold)
      .add(3, absent(), shifted(together(), d * 3.0f))  // 12-14: again: off
      .add(3, absent(), shifted(R("....."), d * 3.0f))  // 15-17
      .add(3, absent(), together());                    // 18-20: on again
  const std::vector<Command> want = {
      touch_on(2, tl[2].right),    touch_on(3, tl[3].right),   touch_on(4, tl[4].right),
      touch_on(5, tl[5].right),    touch_on(9, tl[9].right),   touch_on(12, tl[12].right),
      onoff(14, K::kTouch, false), touch_on(20, tl[20].right),
  };
  GestureRecognizer g;
  EXPECT_TRUE(same(run(g, tl), want));
  EXPECT_TRUE(g.touching());
}

TEST(Gestures, TouchOutlineIsConvexAndKeepsTheMargin) {
  const float margin = 0.015f;
  for (const HandState& h : {together(), R("TIMRP"), R("....."), pinch(0.0f)}) {
    const std::vector<Vec2> poly = flowsculpt::input::hand_outline(h, margin);
    ASSERT_GE(poly.size(), 8u);
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()], c = poly[(i + 2) % poly.size()];
      EXPECT_GT(cross(b - a, c - b), 0.0f) << "not strictly convex counter-clockwise at " << i;
    }
    std::vector<Vec2> centres(std::begin(h.tip), std::end(h.tip));
    centres.push_back(h.palm);
    for (Vec2 c : centres) {
      for (int k = 0; k < 32; ++k) {
        const float a = 6.2831853f * float(k) / 32.0f;
        const Vec2 p = c + Vec2{std::cos(a), std::sin(a)} * (margin * 0.999f);
        EXPECT_TRUE(flowsculpt::core::inside(poly, p));
      }
    }
  }
}

TEST(Gestures, ResetOnlyAfterBothHandsHoldAllFiveForTheHoldTime) {
  // Both hands count on frame 2; 1 s = 64 frames later, on frame 66, reset fires once.
  Timeline tl;
  tl.add(100, L("TIMRP"), R("TIMRP"));
  EXPECT_TRUE(same(run(tl), {at(66, K::kReset)}));

  // Released on frames 60-62 (the right pose changes on 62), the hold starts again on 65.
  Timeline broken;
  broken.add(60, L("TIMRP"), R("TIMRP"))
      .add(3, L("TIMRP"), R("....."))
      .add(80, L("TIMRP"), R("TIMRP"));
  EXPECT_TRUE(same(run(broken), {at(129, K::kReset)}));

  // One hand alone never resets.
  Timeline one;
  one.add(200, absent(), R("TIMRP")).add(200, L("TIMRP"), R("....."));
  EXPECT_TRUE(same(run(one), {}));
}

TEST(Gestures, ResetForgetsControlParticlesAndStopsScaling) {
  Timeline tl = with_control_stroke();
  tl.add(3, absent(), R(".IM.."))                      // 7-9: flow pose (still hand)
      .add(3, absent(), R("TIM.."))                    // 10-12: scale on
      .add(3, absent(), together())                    // 13-15: touch on
      .add(70, L("TIMRP"), R("TIMRP"))                 // 16-85: scale off at 18, reset at 82
      .add(3, absent(), R("....."))                    // 86-88
      .move(8, absent(), R(".IM.."), {0.004f, 0.0f});  // 89-96: no flow after the reset
  const std::vector<Command> want =
      kControlStroke + std::vector<Command>{
                           onoff(12, K::kScale, true),  touch_on(15, tl[15].right),
                           touch_on(16, tl[16].right),  // the open hand's outline
                           onoff(18, K::kScale, false), at(82, K::kReset),
                       };
  GestureRecognizer g;
  EXPECT_TRUE(same(run(g, tl), want));
  EXPECT_FALSE(g.has_control_particles());
  EXPECT_FALSE(g.touching());
}

TEST(Gestures, AbsentHandsCloseTheOpenStrokeAndStopAttraction) {
  Timeline tl;
  tl.add(4, L("....."), R(".I..."))  // 0-3: attract on, stroke begins
      .add(2, absent(), absent())    // 4-5: a two-frame dropout changes nothing
      .add(2, L("....."), R(".I..."))
      .add(3, absent(), absent());  // 8-10: gone: stroke end, attract off
  const std::vector<Command> want = {
      onoff(2, K::kAttract, true),
      stroke(2, K::kStrokeBegin, T::kControl, R(".I...").tip[finger::kIndex]),
      stroke(10, K::kStrokeEnd, T::kControl),
      onoff(10, K::kAttract, false),
  };
  EXPECT_TRUE(same(run(tl), want));
}

TEST(Gestures, AbsentHandsStopFlowScalingAndTouch) {
  Timeline tl = with_control_stroke();
  tl.move(6, absent(), R(".IM.."), {0.004f, 0.0f})  // 7-12: flow
      .add(3, absent(), absent());                  // 13-15: flow 0
  EXPECT_TRUE(same(run(tl), kControlStroke + std::vector<Command>{
                                                 valued(10, K::kFlow, 0.256f),
                                                 valued(15, K::kFlow, 0.0f),
                                             }));
  Timeline tl2;
  tl2.add(3, absent(), R(".IM..")).add(3, absent(), R("TIM..")).add(3, absent(), R("....."));
  tl2.add(3, absent(), together()).add(3, absent(), absent());
  EXPECT_TRUE(same(run(tl2), {onoff(5, K::kScale, true), touch_on(11, tl2[11].right),
                              onoff(14, K::kScale, false), onoff(14, K::kTouch, false)}));
}

TEST(Gestures, StateNamesTheCurrentMode) {
  Timeline tl = with_control_stroke();  // 0-6
  tl.add(3, L("TI..."), R("....."))     // 7-9: range
      .add(3, L("TI..."), R(".I..."))   // 10-12: drawing lasso
      .add(3, absent(), R("....."))     // 13-15: lasso pending: range
      .add(3, absent(), R(".I..."))     // 16-18: drawing control
      .add(4, absent(), R(".IM.."))     // 19-22: flow
      .add(3, absent(), pinch(0.01f))   // 23-25: viscosity
      .add(3, absent(), R("....."))     // 26-28: idle
      .add(3, absent(), R(".IM.."))     // 29-31: flow
      .add(3, absent(), R("TIM.."))     // 32-34: scaling
      .add(3, L("TIMRP"), R("TIMRP"));  // 35-37: reset hold
  const std::pair<int, GestureMode> checks[] = {
      {1, GestureMode::kIdle},     {3, GestureMode::kDrawingControl},
      {9, GestureMode::kRange},    {12, GestureMode::kDrawingLasso},
      {15, GestureMode::kRange},   {18, GestureMode::kDrawingControl},
      {21, GestureMode::kFlow},    {25, GestureMode::kViscosity},
      {28, GestureMode::kIdle},    {31, GestureMode::kFlow},
      {34, GestureMode::kScaling}, {37, GestureMode::kResetHold},
  };
  GestureRecognizer g;
  std::vector<GestureMode> got, want;
  std::size_t next = 0;
  for (int f = 0; f < tl.size(); ++f) {
    (void)g.update(tl[f]);
    if (next < std::size(checks) && checks[next].first == f) {
      got.push_back(g.state());
      want.push_back(checks[next++].second);
    }
  }
  EXPECT_EQ(got, want);
}

TEST(Gestures, DeterministicAndResetReplaysTheSameCommands) {
  Timeline tl = with_control_stroke();
  tl.move(20, L("....."), R(".IM.."), {0.003f, 0.002f})
      .move(10, L("TI..."), R(".I..."), {-0.004f, 0.001f})
      .add(3, L("....."), R("....."))
      .move(10, absent(), together(), {0.002f, 0.0f})
      .add(5, absent(), pinch(0.005f))
      .move(10, absent(), pinch(0.005f), {0.0f, 0.0f});
  GestureRecognizer a, b;
  const std::vector<Command> first = run(a, tl);
  EXPECT_GT(first.size(), 10u);
  EXPECT_EQ(run(b, tl), first);  // bit-identical
  a.reset();
  EXPECT_EQ(a.state(), GestureMode::kIdle);
  EXPECT_EQ(run(a, tl), first);
}

TEST(Gestures, CommandTimesNeverGoBackwards) {
  GestureOptions o;
  o.debounce_frames = 1;
  GestureRecognizer g(o);
  HandFrame f;
  f.t = 2.0;
  f.right = R(".I...");
  EXPECT_TRUE(same(g.update(f), {[] {
                     Command c = stroke(0, K::kStrokeBegin, T::kControl, R(".I...").tip[1]);
                     c.t = 2.0;
                     return c;
                   }()}));
  f.t = 1.0;  // an out-of-order frame is taken as simultaneous
  f.right = R(".....");
  std::vector<Command> got = g.update(f);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].t, 2.0);
}

TEST(Gestures, ValidateNamesTheBadOption) {
  using flowsculpt::test::fails_naming;
  EXPECT_TRUE(validate(GestureOptions{}).ok());
  EXPECT_TRUE(fails_naming(validate(GestureOptions{.debounce_frames = 0}), "debounce_frames"));
  EXPECT_TRUE(
      fails_naming(validate(GestureOptions{.touch_margin = std::nanf("")}), "touch_margin"));
}

}  // namespace
