// The thumb rule of issue 18: the thumb's own joints against the index MCP, in thumb lengths,
// with a hysteresis that follows the hand's confidence. Agreement with the tracker's `extended`
// labels on every shared recording, before and after; the states do not change when every hand
// is rotated rigidly by steep angles about its palm or scaled by 0.8–1.2 (real frames when
// ../shared/data is there, a synthetic hand always); the confidence band and hold.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "input/leap/fingers.hpp"
#include "input/leap/frame.hpp"
#include "input/leap/tracker.hpp"
#include "support/leap_agreement.hpp"
#include "support/leap_poses.hpp"
#include "support/process.hpp"

namespace {

// leap, finger, Vec3 (support/leap_poses.hpp); Agreement, agreement, HandEdit, kLeapRecordings.
using namespace flowsculpt::test;

const std::string kLeapDir = std::string(FLOWSCULPT_SHARED_DATA_DIR) + "/leap";

// v rotated by `deg` about the unit axis `k` (Rodrigues).
Vec3 rotate(Vec3 v, Vec3 k, float deg) {
  const float a = deg * 3.14159265f / 180.0f, c = std::cos(a), s = std::sin(a);
  return v * c + cross(k, v) * s + k * (dot(k, v) * (1.0f - c));
}

// A rigid rotation of the whole hand about its palm by `deg` about `axis`, then a scaling of
// its positions about the palm by `scale`.
HandEdit rotated_and_scaled(Vec3 axis, float deg, float scale) {
  const Vec3 k = axis * (1.0f / length(axis));
  return [=](leap::LeapHand& h) {
    const Vec3 p = h.palm;
    auto point = [&](Vec3 x) { return p + rotate(x - p, k, deg) * scale; };
    h.direction = rotate(h.direction, k, deg);
    h.normal = rotate(h.normal, k, deg);
    for (leap::LeapFinger& f : h.fingers) {
      f.mcp = point(f.mcp);
      f.pip = point(f.pip);
      f.dip = point(f.dip);
      f.tip = point(f.tip);
    }
  };
}

struct Transform {
  Vec3 axis;
  float deg, scale;
};
// Steep rotations about each device axis and a skew one, with and without a scaling.
const Transform kTransforms[] = {
    {{1, 0, 0}, 90, 1.0f},  {{1, 0, 0}, -60, 1.0f}, {{0, 1, 0}, 135, 1.0f},  {{0, 0, 1}, 90, 1.0f},
    {{0, 0, 1}, 180, 1.0f}, {{1, 1, 0}, 75, 1.0f},  {{1, -2, 3}, 120, 1.0f}, {{0, 0, 1}, 0, 0.8f},
    {{0, 0, 1}, 0, 1.2f},   {{1, 1, 1}, 100, 0.8f}, {{-1, 2, 0}, 160, 1.2f},
};

// Every finger state of every hand of `frames`, in order, tracked with the defaults after
// `edit`.
std::vector<std::array<bool, 5>> states(const std::vector<leap::LeapFrame>& frames,
                                        const HandEdit& edit = {}) {
  std::vector<std::array<bool, 5>> out;
  leap::HandTracker tracker;
  for (leap::LeapFrame f : frames) {
    if (edit) {
      for (leap::LeapHand& h : f.hands) edit(h);
    }
    const leap::TrackedFrame t = tracker.update(f);
    for (const leap::TrackedHand* h : {&t.left, &t.right}) {
      if (h->present) out.push_back(h->up);
    }
  }
  return out;
}

// How many of the flags differ between two runs of the same frames.
int differing(const std::vector<std::array<bool, 5>>& a,
              const std::vector<std::array<bool, 5>>& b) {
  EXPECT_EQ(a.size(), b.size());
  int n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    for (std::size_t f = 0; f < 5; ++f) n += a[i][f] != b[i][f];
  }
  return n;
}

// Frames of one right hand whose thumb sweeps from folded across the palm (k = 0) to standing
// out (k = n), then back; the other fingers up. The same hand, with the joints in between.
std::vector<leap::LeapFrame> thumb_sweep(int n) {
  const Vec3 palm{20, 180, -10};
  const leap::LeapHand folded = build_hand(leap::HandType::kRight, palm, Pose{".IMRP"}, 1);
  const leap::LeapHand out = build_hand(leap::HandType::kRight, palm, Pose{"TIMRP"}, 1);
  std::vector<leap::LeapFrame> frames;
  for (int i = 0; i <= 2 * n; ++i) {
    const float t = float(i <= n ? i : 2 * n - i) / float(n);
    leap::LeapFrame f;
    f.id = i;
    f.timestamp_us = 1000 + 9000 * std::int64_t(i);
    leap::LeapHand h = out;
    const leap::LeapFinger &a = folded.fingers[finger::kThumb], &b = out.fingers[finger::kThumb];
    leap::LeapFinger& th = h.fingers[finger::kThumb];
    th.pip = a.pip + (b.pip - a.pip) * t;
    th.dip = a.dip + (b.dip - a.dip) * t;
    th.tip = a.tip + (b.tip - a.tip) * t;
    f.hands.push_back(h);
    frames.push_back(f);
  }
  return frames;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The shared recordings.

TEST(LeapThumb, AgreesWithExtendedOnEveryRecordingAndTheOtherFingersAreNotWorse) {
  FLOWSCULPT_REQUIRE_LEAP_DATA(kLeapDir);
  // Today's (before issue 18) disagreements of index..pinky per recording, as measured with the
  // chord rule: the floors.
  const int kBeforeMisses[6][4] = {{0, 3, 1, 5}, {1, 4, 0, 0}, {0, 0, 0, 0},
                                   {0, 0, 0, 0}, {0, 1, 0, 0}, {1, 0, 0, 1}};
  std::printf("\nper-finger agreement with `extended`, before (palm -> tip thumb) and after\n");
  std::printf("%-18s %5s %-7s %6s %6s %6s %6s %6s %6s\n", "recording", "hands", "rule", "thumb",
              "index", "middle", "ring", "pinky", "all");
  int r = 0;
  for (const char* name : kLeapRecordings) {
    const leap::Recording rec = load_leap(kLeapDir, name);
    const Agreement before = agreement(rec, leap::FingerOptions::palm_thumb());
    const Agreement after = agreement(rec, leap::FingerOptions{});
    for (const auto* a : {&before, &after}) {
      std::printf("%-18s %5d %-7s", name, int(a->hands), a == &before ? "before" : "after");
      for (int f = 0; f < 5; ++f) std::printf(" %5.1f%%", 100.0 * a->finger(f));
      std::printf(" %5.1f%%\n", 100.0 * a->all());
    }
    EXPECT_GE(after.finger(finger::kThumb), 0.99) << name;
    for (int f = 1; f < 5; ++f) {
      EXPECT_GE(after.agree[std::size_t(f)], before.agree[std::size_t(f)]) << name << " " << f;
      EXPECT_LE(after.hands - after.agree[std::size_t(f)], kBeforeMisses[r][f - 1])
          << name << " finger " << f;
    }
    ++r;
  }
  // The measure discriminates: the thumb's threshold off by 0.1 thumb lengths fails somewhere.
  leap::FingerOptions off;
  off.thumb_joints[2] += 0.1f;
  double worst = 1.0;
  for (const char* name : kLeapRecordings) {
    worst = std::min(worst, agreement(load_leap(kLeapDir, name), off).finger(0));
  }
  EXPECT_LT(worst, 0.95);
}

TEST(LeapThumb, RealHandsRotatedSteeplyOrScaledKeepEveryFingerState) {
  FLOWSCULPT_REQUIRE_LEAP_DATA(kLeapDir);
  for (const char* name : kLeapRecordings) {
    const leap::Recording rec = load_leap(kLeapDir, name);
    const auto base = states(rec.frames);
    ASSERT_FALSE(base.empty()) << name;
    for (const Transform& x : kTransforms) {
      EXPECT_EQ(differing(base, states(rec.frames, rotated_and_scaled(x.axis, x.deg, x.scale))), 0)
          << name << ": " << x.deg << " deg about (" << x.axis.x << "," << x.axis.y << ","
          << x.axis.z << "), scale " << x.scale;
    }
  }
}

// The palm centre is a fitted point that tracking versions place differently: moved 10 mm
// along d or s, the thumb from the index MCP reads the same, the palm → tip rule does not. A
// direction yawed by 8° about the palm normal moves both (printed: docs/hand-tracking.md).
TEST(LeapThumb, APalmCentrePlacedElsewhereLeavesTheThumbAsItWas) {
  FLOWSCULPT_REQUIRE_LEAP_DATA(kLeapDir);
  struct Edit {
    const char* what;
    HandEdit edit;
    bool asserted;
  };
  auto moved = [](float along_d, float along_s) {
    return [=](leap::LeapHand& h) {
      const leap::HandGeometry g = leap::measure(h);
      h.palm = h.palm + g.dir * along_d + g.side * along_s;
    };
  };
  auto yawed = [](float deg) {
    return [=](leap::LeapHand& h) {
      h.direction = rotate(h.direction, h.normal * (1.0f / length(h.normal)), deg);
    };
  };
  const Edit edits[] = {
      {"palm +10 mm along d", moved(10, 0), true}, {"palm -10 mm along d", moved(-10, 0), true},
      {"palm +10 mm along s", moved(0, 10), true}, {"palm -10 mm along s", moved(0, -10), true},
      {"direction yawed +8 deg", yawed(8), false}, {"direction yawed -8 deg", yawed(-8), false}};
  std::vector<leap::Recording> recs;
  for (const char* name : kLeapRecordings) recs.push_back(load_leap(kLeapDir, name));
  std::printf(
      "\nthumb agreement [%%] per recording (grab pinch gun HandSplay confidence2 waiting)\n");
  for (const Edit& e : edits) {
    std::printf("%-24s", e.what);
    for (const auto& opts : {leap::FingerOptions::palm_thumb(), leap::FingerOptions{}}) {
      std::printf(opts.thumb_method == leap::ThumbMethod::kJoints ? " | after " : " before");
      for (std::size_t r = 0; r < recs.size(); ++r) {
        const char* name = kLeapRecordings[r];
        const leap::Recording& rec = recs[r];
        const Agreement a = agreement(rec, opts, e.edit);
        std::printf(" %5.1f", 100.0 * a.finger(finger::kThumb));
        if (e.asserted && opts.thumb_method == leap::ThumbMethod::kJoints) {
          EXPECT_EQ(a.agree[0], agreement(rec, opts).agree[0]) << name << ": " << e.what;
        }
      }
    }
    std::printf("\n");
  }
}

// `flowsculpt hands --agreement` prints the same measure, for either thumb rule.
TEST(LeapThumb, HandsAgreementPrintsTheTableLineForEitherThumbRule) {
  FLOWSCULPT_REQUIRE_LEAP_DATA(kLeapDir);
  const Ran after = run_cli("hands " + kLeapDir + "/pinch.json --agreement");
  ASSERT_EQ(after.code, 0) << after.output.substr(0, 2000);
  EXPECT_NE(after.output.find("# agreement with `extended`, 307 hands: thumb 99.7 %, index 99.7 %, "
                              "middle 98.7 %, ring 100.0 %, pinky 100.0 %, all 99.6 %\n"),
            std::string::npos)
      << after.output.substr(after.output.size() - std::min<std::size_t>(after.output.size(), 400));
  const Ran before = run_cli("hands " + kLeapDir + "/pinch.json --thumb palm --agreement");
  ASSERT_EQ(before.code, 0);
  EXPECT_NE(before.output.find("307 hands: thumb 98.4 %, "), std::string::npos);
  // Without the flag, the output is as it was.
  EXPECT_EQ(run_cli("hands " + kLeapDir + "/pinch.json").output.find("# agreement"),
            std::string::npos);
  const Ran bad = run_cli("hands " + kLeapDir + "/pinch.json --thumb elbow");
  EXPECT_EQ(bad.code, 105) << "CLI11 refuses a rule it does not know";
  EXPECT_NE(bad.output.find("--thumb: elbow not in {joints,palm}"), std::string::npos)
      << bad.output;
}

// ---------------------------------------------------------------------------------------------
// Without the shared data.

TEST(LeapThumb, ASyntheticThumbSweepGoesUpOnceAndDownOnceInAnyPoseOfTheHand) {
  const std::vector<leap::LeapFrame> sweep = thumb_sweep(40);
  const auto base = states(sweep);
  ASSERT_EQ(base.size(), sweep.size());
  int ups = 0, downs = 0;
  for (std::size_t i = 1; i < base.size(); ++i) {
    ups += !base[i - 1][0] && base[i][0];
    downs += base[i - 1][0] && !base[i][0];
    for (int f = 1; f < 5; ++f) EXPECT_TRUE(base[i][std::size_t(f)]) << "frame " << i;
  }
  EXPECT_FALSE(base.front()[0]) << "folded across the palm";
  EXPECT_TRUE(base[40][0]) << "standing out";
  EXPECT_EQ(ups, 1);
  EXPECT_EQ(downs, 1);
  for (const Transform& x : kTransforms) {
    EXPECT_EQ(differing(base, states(sweep, rotated_and_scaled(x.axis, x.deg, x.scale))), 0)
        << x.deg << " deg about (" << x.axis.x << "," << x.axis.y << "," << x.axis.z << "), scale "
        << x.scale;
  }
  // The palm centre is not part of the thumb rule: a tracker that places it 15 mm off (another
  // tracking version) reads the same thumb.
  const auto shifted = states(sweep, [](leap::LeapHand& h) { h.palm = h.palm + Vec3{9, -6, 10}; });
  for (std::size_t i = 0; i < base.size(); ++i) EXPECT_EQ(shifted[i][0], base[i][0]) << i;
}

TEST(LeapThumb, ConfidenceWidensTheBandAndALostHandHoldsItsThumb) {
  leap::FingerTracker t;
  leap::HandGeometry g;
  auto thumb = [&](float score, float confidence) {
    g.score = {score, 0.5f, 0.5f, 0.5f, 0.5f};
    g.confidence = confidence;
    return t.update(g)[0];
  };
  EXPECT_FALSE(thumb(-0.2f, 1.0f));
  EXPECT_FALSE(thumb(0.004f, 1.0f));  // inside ±0.005 at full confidence
  EXPECT_TRUE(thumb(0.006f, 1.0f));
  EXPECT_TRUE(thumb(-0.02f, 0.5f));  // ±0.03 at confidence 0.5
  EXPECT_FALSE(thumb(-0.031f, 0.5f));
  EXPECT_FALSE(thumb(0.5f, 0.1f));  // barely seen: the thumb holds
  EXPECT_FALSE(thumb(0.5f, 0.19f));
  EXPECT_TRUE(thumb(0.5f, 0.2f));
  EXPECT_TRUE(thumb(-0.5f, 0.0f));
  EXPECT_FALSE(thumb(-0.5f, 0.9f));
  t.lose();
  EXPECT_TRUE(thumb(0.001f, 0.05f)) << "a new hand decides at 0 whatever its confidence";
  // The band is the thumb's only: the other fingers keep their ±0.01.
  g.score = {0.5f, -0.011f, 0.5f, 0.5f, 0.5f};
  g.confidence = 0.5f;
  EXPECT_FALSE(t.update(g)[1]);
}

TEST(LeapThumb, TheFrameKeepsTheHandConfidence) {
  leap::LeapFrame f;
  f.timestamp_us = 5;
  leap::LeapHand h = build_hand(leap::HandType::kLeft, {0, 200, 0}, {"TIMRP"}, 4);
  h.confidence = 0.375f;
  f.hands.push_back(h);
  const std::string text = leap::to_json_text(f);
  const leap::ParseResult p = leap::parse_frame(text);
  ASSERT_TRUE(p.ok()) << p.error.message;
  EXPECT_EQ(p.frame.hands[0].confidence, 0.375f);
  EXPECT_EQ(p.frame, f);
  // Absent: full confidence (frames of services that do not send it); not a number: refused.
  const auto at = text.find("\"confidence\":0.375,");
  ASSERT_NE(at, std::string::npos) << text;
  std::string without = text;
  without.erase(at, std::string("\"confidence\":0.375,").size());
  const leap::ParseResult q = leap::parse_frame(without);
  ASSERT_TRUE(q.ok()) << q.error.message;
  EXPECT_EQ(q.frame.hands[0].confidence, 1.0f);
  std::string bad = text;
  bad.replace(at, std::string("\"confidence\":0.375").size(), "\"confidence\":\"high\"");
  const leap::ParseResult r = leap::parse_frame(bad);
  EXPECT_EQ(r.error.reason, leap::DropReason::kWrongType);
  EXPECT_EQ(r.error.message, "hands[0].confidence: not a number");
}
