// Leap Motion frames (seed 000 §3): the v6 parser against untrusted input, the recordings in
// ../shared/data/leap against the tracker's own `extended` labels, recording round trips,
// paced playback and the `flowsculpt hands` tool.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "core/atomic_file.hpp"
#include "input/leap/fingers.hpp"
#include "input/leap/frame.hpp"
#include "input/leap/recording.hpp"
#include "input/leap/tracker.hpp"
#include "input/leap_ws/test_ws_server.hpp"

#include "support/leap_agreement.hpp"
#include "support/process.hpp"
#include "support/text.hpp"

namespace fs = std::filesystem;
namespace leap = flowsculpt::input::leap;
namespace finger = flowsculpt::input::finger;
using flowsculpt::test::replaced;

namespace {

const std::string kLeapDir = std::string(FLOWSCULPT_SHARED_DATA_DIR) + "/leap";
const auto& kRecordings = flowsculpt::test::kLeapRecordings;
using flowsculpt::test::agreement;
using flowsculpt::test::Agreement;

#define REQUIRE_LEAP_DATA() FLOWSCULPT_REQUIRE_LEAP_DATA(kLeapDir)

leap::Recording load(const std::string& name) {
  return flowsculpt::test::load_leap(kLeapDir, name);
}

std::string letters(const std::array<bool, 5>& up) {
  std::string s(5, '.');
  for (int f = 0; f < 5; ++f) {
    if (up[std::size_t(f)]) s[std::size_t(f)] = "TIMRP"[f];
  }
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Real recordings.

TEST(LeapRecordings, EveryRecordingLoads) {
  REQUIRE_LEAP_DATA();
  const std::map<std::string, std::size_t> frames = {{"grab", 374},
                                                     {"pinch", 307},
                                                     {"gun", 134},
                                                     {"HandSplay-110fps", 288},
                                                     {"confidence2-49fps", 171},
                                                     {"waiting-short", 118}};
  for (const char* name : kRecordings) {
    const leap::Recording r = load(name);
    EXPECT_EQ(r.frames.size(), frames.at(name)) << name;
    for (const leap::LeapFrame& f : r.frames) EXPECT_GE(f.hands.size(), 1u) << name;
  }
}

TEST(LeapRecordings, PerFingerAgreementWithExtendedIsAtLeast97PercentOnEveryRecording) {
  REQUIRE_LEAP_DATA();
  std::printf("\nper-finger agreement with the tracker's `extended` (all frames, all hands)\n");
  std::printf("%-20s %5s  %-6s %6s %6s %6s %6s %6s %6s\n", "recording", "hands", "method", "thumb",
              "index", "middle", "ring", "pinky", "all");
  for (const char* name : kRecordings) {
    const leap::Recording r = load(name);
    for (const auto method : {leap::FingerMethod::kChord, leap::FingerMethod::kPalmTip}) {
      leap::FingerOptions o;
      o.method = method;
      const Agreement a = agreement(r, o);
      std::printf("%-20s %5d  %-6s", name, int(a.hands),
                  method == leap::FingerMethod::kChord ? "chord" : "palm");
      for (int f = 0; f < 5; ++f) std::printf(" %5.1f%%", 100.0 * a.finger(f));
      std::printf(" %5.1f%%\n", 100.0 * a.all());
      if (method == leap::FingerMethod::kChord) {
        for (int f = 0; f < 5; ++f) {
          EXPECT_GE(a.finger(f), 0.97) << name << " finger " << f;
        }
      }
    }
  }
  // The measure discriminates: a rule off by 0.15 in the cosine fails somewhere.
  leap::FingerOptions off;
  for (int f = 1; f < 5; ++f) off.chord_threshold[std::size_t(f)] += 0.15f;
  double worst = 1.0;
  for (const char* name : kRecordings) worst = std::min(worst, agreement(load(name), off).worst());
  EXPECT_LT(worst, 0.97);
}

TEST(LeapRecordings, GunIsThumbAndIndexUpTheRestDown) {
  REQUIRE_LEAP_DATA();
  const leap::Recording r = load("gun");
  leap::HandTracker tracker;
  int gun = 0;
  for (const leap::LeapFrame& f : r.frames) {
    const leap::TrackedFrame t = tracker.update(f);
    ASSERT_TRUE(t.right.present);
    gun += letters(t.right.up) == "TI...";
  }
  EXPECT_EQ(gun, int(r.frames.size())) << "frames recognized as TI...";
}

TEST(LeapRecordings, GrabClosesIntoAFist) {
  REQUIRE_LEAP_DATA();
  const leap::Recording r = load("grab");
  leap::HandTracker tracker;
  int curled = 0, fist = 0, fist_in_curled = 0, open_first = 0;
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    const leap::TrackedFrame t = tracker.update(r.frames[i]);
    ASSERT_TRUE(t.right.present);
    bool label_curled = true;  // reference: the tracker says no finger is extended
    for (const auto& fg : t.right.source->fingers) label_curled = label_curled && !fg.extended;
    const bool ours = letters(t.right.up) == ".....";
    curled += label_curled;
    fist += ours;
    fist_in_curled += label_curled && ours;
    if (i < 20) open_first += letters(t.right.up) != ".....";
  }
  std::printf("grab: %d frames curled by the labels, %d fists recognized, %d of them agree\n",
              curled, fist, fist_in_curled);
  EXPECT_GE(curled, 150);
  EXPECT_GE(fist_in_curled, int(0.97 * curled));
  EXPECT_LE(fist - fist_in_curled, int(0.03 * curled) + 1);
  EXPECT_EQ(open_first, 20) << "the hand starts open";
}

TEST(LeapRecordings, HandSplayHasAllFingersUp) {
  REQUIRE_LEAP_DATA();
  const leap::Recording r = load("HandSplay-110fps");
  leap::HandTracker tracker;
  int four = 0, five = 0;
  for (const leap::LeapFrame& f : r.frames) {
    const leap::TrackedFrame t = tracker.update(f);
    const std::string s = letters(t.right.up);
    four += s.substr(1) == "IMRP";
    five += s == "TIMRP";
  }
  const int n = int(r.frames.size());
  EXPECT_EQ(four, n) << "index..pinky up in every frame";
  // The thumb folds against the index when the fingers come together flatly (the labels say
  // so too, in ~40 % of the frames); spread, all five are up.
  EXPECT_GE(five, n / 2);
}

TEST(LeapRecordings, PinchDistanceFallsMonotonicallyWithinNoise) {
  REQUIRE_LEAP_DATA();
  const leap::Recording r = load("pinch");
  std::vector<float> d;
  for (const leap::LeapFrame& f : r.frames) d.push_back(leap::measure(f.hands.at(0)).pinch);
  const std::size_t lowest = std::size_t(std::min_element(d.begin(), d.end()) - d.begin());
  ASSERT_GT(lowest, d.size() / 2);
  const float noise = 0.01f;  // hand sizes (~1 mm)
  float running_min = d.front();
  for (std::size_t i = 1; i <= lowest; ++i) {
    EXPECT_LE(d[i], running_min + noise) << "frame " << i << " opens again";
    running_min = std::min(running_min, d[i]);
  }
  EXPECT_GT(d.front(), 0.75f);
  EXPECT_LT(d[lowest], 0.2f);
  const float mm0 = leap::measure(r.frames.front().hands[0]).pinch_mm;
  const float mm1 = leap::measure(r.frames[lowest].hands[0]).pinch_mm;
  std::printf("pinch: %.1f mm (%.3f H) -> %.1f mm (%.3f H) at frame %zu\n", double(mm0),
              double(d.front()), double(mm1), double(d[lowest]), lowest);
}

TEST(LeapRecordings, Confidence2TellsTheTwoHandsApart) {
  REQUIRE_LEAP_DATA();
  const leap::Recording r = load("confidence2-49fps");
  leap::HandTracker tracker;
  int both = 0, left_on_left = 0, extra = 0;
  for (const leap::LeapFrame& f : r.frames) {
    const leap::TrackedFrame t = tracker.update(f);
    extra += t.extra_hands;
    if (f.hands.size() == 2) {
      ++both;
      ASSERT_TRUE(t.left.present && t.right.present);
      EXPECT_NE(t.left.source->id, t.right.source->id);
      left_on_left += t.hands.left.palm.x < t.hands.right.palm.x;
    }
  }
  EXPECT_EQ(both, 132);
  EXPECT_EQ(extra, 0);
  EXPECT_EQ(left_on_left, both) << "the left hand is drawn left of the right hand";
}

TEST(LeapRecordings, CanvasMappingPutsTheBoxOnTheCanvas) {
  REQUIRE_LEAP_DATA();
  const leap::Recording r = load("gun");
  leap::HandTracker tracker({{0, 0}, {1.25f, 0.75f}});
  const leap::TrackedFrame t = tracker.update(r.frames[0]);
  const leap::CanvasMapping& m = tracker.mapping();
  const auto& box = r.frames[0].box;
  EXPECT_NEAR(m.scale, 0.75f / box.size.y, 1e-6f);  // the height limits
  const auto c = m.map(box.center);
  EXPECT_NEAR(c.x, 0.625f, 1e-6f);
  EXPECT_NEAR(c.y, 0.375f, 1e-6f);
  EXPECT_TRUE(t.right_drawing.present);
  const std::vector<flowsculpt::core::Vec2> dots = leap::overlay_points(t.right_drawing, 0.005f);
  EXPECT_GT(dots.size(), 25u);
  for (auto p : dots) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
}

// ---------------------------------------------------------------------------------------------
// Untrusted input.

namespace {

// A small valid frame with one right hand, as text.
std::string valid_frame_text() {
  leap::LeapFrame f;
  f.id = 7;
  f.timestamp_us = 1000;
  leap::LeapHand h;
  h.id = 3;
  h.palm = {0, 200, 0};
  h.direction = {0, 0, -1};
  h.normal = {0, -1, 0};
  for (int k = 0; k < 5; ++k) {
    auto& fg = h.fingers[std::size_t(k)];
    const float x = -30.0f + 15.0f * float(k);
    fg.mcp = {x, 200, -40};
    fg.pip = {x, 200, -80};
    fg.dip = {x, 200, -105};
    fg.tip = {x, 200, -125};
  }
  f.hands.push_back(h);
  return leap::to_json_text(f);
}

leap::DropReason reason_of(const std::string& text) {
  const leap::ParseResult p = leap::parse_frame(text);
  EXPECT_FALSE(p.ok()) << text.substr(0, 200);
  return p.error.reason;
}

}  // namespace

TEST(LeapParse, ValidFrameRoundTripsExactly) {
  const std::string text = valid_frame_text();
  const leap::ParseResult p = leap::parse_frame(text);
  ASSERT_TRUE(p.ok()) << p.error.message;
  ASSERT_EQ(p.frame.hands.size(), 1u);
  EXPECT_EQ(p.frame.hands[0].fingers[4].tip.x, 30.0f);
  const leap::ParseResult again = leap::parse_frame(leap::to_json_text(p.frame));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.frame, p.frame);
}

TEST(LeapParse, BadMessagesAreRefusedWithTheirReasonAndField) {
  using R = leap::DropReason;
  const std::string ok = valid_frame_text();
  EXPECT_EQ(reason_of("{\"hands\": [}"), R::kMalformedJson);
  EXPECT_EQ(reason_of(""), R::kMalformedJson);
  EXPECT_EQ(reason_of("NaN"), R::kMalformedJson);
  EXPECT_EQ(reason_of("[1,2,3]"), R::kNotAFrame);
  EXPECT_EQ(reason_of("{\"event\":{\"type\":\"deviceConnect\"}}"), R::kNotAFrame);
  EXPECT_EQ(reason_of("\"version\""), R::kNotAFrame);
  EXPECT_EQ(reason_of(replaced(ok, "\"timestamp\":1000", "\"timestamp\":\"1000\"")), R::kWrongType);
  EXPECT_EQ(reason_of(replaced(ok, "\"timestamp\":1000", "\"timestamp\":-5")), R::kOutOfRange);
  EXPECT_EQ(reason_of(replaced(ok, ",\"timestamp\":1000", "")), R::kMissingField);
  EXPECT_EQ(reason_of(replaced(ok, "\"palmPosition\":[0.0,200.0,0.0]", "\"palmPosition\":[0,200]")),
            R::kWrongType);
  // A number beyond the float range is as infinite as the float the frame would store.
  EXPECT_EQ(
      reason_of(replaced(ok, "\"palmPosition\":[0.0,200.0,0.0]", "\"palmPosition\":[0,2e400,0]")),
      R::kNotFinite);
  EXPECT_EQ(reason_of(replaced(ok, "\"pinchStrength\":0.0", "\"pinchStrength\":1e39")),
            R::kNotFinite);
  const leap::ParseResult tiny = leap::parse_frame(
      replaced(ok, "\"palmPosition\":[0.0,200.0,0.0]", "\"palmPosition\":[0,200,1e-400]"));
  ASSERT_TRUE(tiny.ok()) << tiny.error.message;  // below the double range: 0
  EXPECT_EQ(tiny.frame.hands[0].palm.z, 0.0f);
  EXPECT_EQ(
      reason_of(replaced(ok, "\"palmPosition\":[0.0,200.0,0.0]", "\"palmPosition\":[0,2e30,0]")),
      R::kOutOfRange);
  EXPECT_EQ(reason_of(replaced(ok, "\"direction\":[0.0,0.0,-1.0]", "\"direction\":[0,0,0]")),
            R::kOutOfRange);
  EXPECT_EQ(reason_of(replaced(ok, "\"type\":\"right\"", "\"type\":\"middle\"")), R::kWrongType);
  EXPECT_EQ(reason_of(replaced(ok, "\"type\":4", "\"type\":3")), R::kIncompleteHand);
  EXPECT_EQ(reason_of(replaced(ok, "\"type\":4", "\"type\":9")), R::kOutOfRange);
  EXPECT_EQ(reason_of(replaced(ok, "\"hands\":[", "\"hands\":[null,")), R::kWrongType);
  const leap::ParseResult p =
      leap::parse_frame(replaced(ok, "\"tipPosition\":[30.0,200.0,-125.0]", "\"tipPosition\":7"));
  EXPECT_EQ(p.error.message, "pointables[4].tipPosition: not an array of 3 numbers");
  // Syntax errors say where; a key given twice counts once, the last time.
  EXPECT_EQ(leap::parse_frame("{\"hands\": [}").error.message,
            "not valid JSON at 1:12: unexpected '}' (expected a value)");
  const leap::ParseResult twice = leap::parse_frame(replaced(ok, "{", "{\"timestamp\":5,"));
  ASSERT_TRUE(twice.ok()) << twice.error.message;
  EXPECT_EQ(twice.frame.timestamp_us, 1000);
}

TEST(LeapParse, SizeDepthAndCountLimitsHold) {
  using R = leap::DropReason;
  EXPECT_EQ(reason_of(std::string(2u << 20, ' ')), R::kTooLarge);
  EXPECT_EQ(reason_of(std::string(100000, '[') + std::string(100000, ']')), R::kTooDeep);
  // Deep nesting inside strings is not nesting.
  const std::string ok = valid_frame_text();
  EXPECT_TRUE(leap::parse_frame(replaced(ok, "{", "{\"note\":\"[[[[[[[[[[[[[[[[[[[[[[\",")).ok());
  std::string hands = "\"hands\":[";
  for (int i = 0; i < 50; ++i) hands += std::string(i ? "," : "") + "{}";
  EXPECT_EQ(reason_of(replaced(ok, "\"hands\":[", hands + ",")), R::kTooManyHands);
  std::string many = "\"pointables\":[";
  for (int i = 0; i < 5000; ++i) many += "{},";
  EXPECT_EQ(reason_of(replaced(ok, "\"pointables\":[", many)), R::kTooManyPointables);
}

TEST(LeapParse, AFloodOfGarbageIsCountedNeverCrashes) {
  // 10^5 messages: truncations, byte flips and random bytes of a valid frame, plus a few big
  // ones. Every one is either a valid frame or a counted drop; the counter's memory is fixed.
  const std::string ok = valid_frame_text();
  std::uint64_t state = 12345;
  auto rnd = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return std::uint32_t(state >> 33);
  };
  class Garbage final : public leap::MessageSource {
   public:
    explicit Garbage(std::vector<std::string> m) : m_(std::move(m)) {}
    std::optional<std::string> next() override {
      if (i_ >= m_.size()) return std::nullopt;
      return std::move(m_[i_++]);
    }

   private:
    std::vector<std::string> m_;
    std::size_t i_ = 0;
  };
  const int n = 100000;
  std::vector<std::string> msgs;
  msgs.reserve(n);
  for (int i = 0; i < n; ++i) {
    std::string m = ok;
    switch (i % 5) {
      case 0:
        m.resize(rnd() % m.size());
        break;
      case 1:
        m[rnd() % m.size()] = char(rnd());
        break;
      case 2:
        for (int k = 0; k < 8; ++k) m[rnd() % m.size()] = "[]{}\",:0e-"[rnd() % 10];
        break;
      case 3:
        m = std::string(rnd() % 64, char(rnd()));
        break;
      case 4:
        m = i % 1000 == 4 ? std::string((1u << 20) + 1, '1') : ok;
        break;
    }
    msgs.push_back(std::move(m));
  }
  Garbage g(std::move(msgs));
  leap::MessageFrameSource src(g);
  std::uint64_t frames = 0;
  while (auto f = src.next()) {
    ++frames;
    EXPECT_LE(f->hands.size(), 4u);
  }
  EXPECT_EQ(frames + src.drops().total(), std::uint64_t(n));
  EXPECT_GE(frames, std::uint64_t(n / 5 - 100));  // the intact ones
  EXPECT_GE(src.drops().total(), std::uint64_t(n / 2));
  EXPECT_EQ(src.drops().count(leap::DropReason::kTooLarge), 100u);
  const std::string summary = src.drops().summary();
  std::printf("%s\n", summary.c_str());
  EXPECT_LT(summary.size(), 4000u) << "one line per reason, not per message";
  EXPECT_NE(summary.find("malformed_json"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Recording files, recorder, playback.

TEST(LeapRecordingFile, MalformedFilesGiveOneErrorNamingTheFileAndFrame) {
  auto err = [](const std::string& text) {
    auto r = leap::parse_recording(text, "x.json");
    EXPECT_FALSE(r.ok());
    return r.ok() ? std::string() : r.error().message;
  };
  // One line "NAME:LINE:COL: FIELD: what", at the offending value (or the object that lacks
  // the key), the frame named by its entry in "frames".
  EXPECT_EQ(err("{\"metadata\":{},\"frames\":[1,{\"hands\":3,\"pointables\":[]}]}"),
            "x.json:1:37: frames[1].hands: not an array");
  EXPECT_EQ(err("{\"metadata\":{}}"),
            "x.json:1:1: frames: missing required key (expected an array of frames)");
  EXPECT_EQ(err("[]"),
            "x.json:1:1: top level: wrong type: got an array (expected a LeapJS playback "
            "recording {\"metadata\": {...}, \"frames\": [...]})");
  EXPECT_EQ(err("{\"frames\":[\"meta\"]}"), "x.json:1:11: frames: no frame objects");
  EXPECT_EQ(err("{\"frames\":["),
            "x.json:1:12: syntax error: unexpected end of file (expected a value)");
  EXPECT_EQ(err("{\"frames\":[{\"hands\":[],\"pointables\":[],\n  \"timestamp\":2e400}]}"),
            "x.json:2:15: frames[0].timestamp: not finite");
  EXPECT_EQ(err(std::string(100, '[') + std::string(100, ']')),
            "x.json:1:19: syntax error: nesting deeper than 18 levels");
  EXPECT_EQ(err("{\"metadata\":{\"protocolVersion\":5},\"frames\":[]}"),
            "x.json:1:32: metadata.protocolVersion: not 6 (only v6 frames are read)");
  EXPECT_EQ(err("{\"frames\":[{\"hands\":[],\"pointables\":[]}]}\n,"),
            "x.json:2:1: syntax error: unexpected ',' after the end of the JSON document (expected "
            "end of file)");
  // Deep in a frame on the second line: the column of the bad coordinate.
  const std::string frame = replaced(valid_frame_text(), "\"palmPosition\":[0.0,200.0,0.0]",
                                     "\"palmPosition\":[0.0,\"x\",0.0]");
  EXPECT_EQ(err("{\"frames\": [\"meta\",\n" + frame + "]}"),
            "x.json:2:" + std::to_string(frame.find("\"x\"") + 1) +
                ": frames[1].hands[0].palmPosition: not an array of 3 numbers");
  flowsculpt::test::expect_missing_file_and_folder_refused(
      [](const std::string& path) { return leap::load_recording(path); }, "leap_missing");
  // Non-object entries (playback metadata) are skipped, not errors.
  auto r = leap::parse_recording("{\"frames\":[\"x\", " + valid_frame_text() + ", 3]}", "y");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().frames.size(), 1u);
  EXPECT_EQ(r.value().skipped, 2u);
}

TEST(LeapRecordingFile, RecorderRoundTripsThroughAnAtomicFile) {
  REQUIRE_LEAP_DATA();
  const leap::Recording gun = load("gun");
  leap::Recorder rec;
  for (const leap::LeapFrame& f : gun.frames) ASSERT_TRUE(rec.add(leap::to_json_text(f)));
  EXPECT_FALSE(rec.add("{not json"));
  EXPECT_EQ(rec.drops().count(leap::DropReason::kMalformedJson), 1u);
  const fs::path path = fs::temp_directory_path() / "flowsculpt_test_leap_roundtrip.json";
  const std::string text = rec.to_json();
  ASSERT_TRUE(flowsculpt::core::write_file_atomic(path.string(), text).ok());
  auto back = leap::load_recording(path.string());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().declared_frames, std::int64_t(gun.frames.size()));
  ASSERT_EQ(back.value().frames.size(), gun.frames.size());
  for (std::size_t i = 0; i < gun.frames.size(); ++i) {
    ASSERT_EQ(back.value().frames[i], gun.frames[i]) << "frame " << i;
  }
  fs::remove(path);
  // The recorder's byte bound.
  leap::Recorder small(3 * text.size() / gun.frames.size());
  int kept = 0;
  for (const leap::LeapFrame& f : gun.frames) kept += small.add(leap::to_json_text(f));
  EXPECT_LE(kept, 4);
  EXPECT_EQ(small.drops().count(leap::DropReason::kTooLarge), gun.frames.size() - kept);
}

namespace {
class FakeClock final : public leap::Clock {
 public:
  std::int64_t now_us() override { return now; }
  void sleep_until_us(std::int64_t t) override {
    sleeps.push_back(t);
    now = std::max(now, t);
  }
  std::int64_t now = 5'000'000;
  std::vector<std::int64_t> sleeps;
};
}  // namespace

TEST(LeapPlayback, OwnTimingFollowsTheTimestampsOnAnInjectedClock) {
  leap::Recording rec;
  for (std::int64_t ts : {1000, 10000, 19000, 15000, 17000, 9'000'000}) {
    leap::LeapFrame f;
    f.timestamp_us = ts;
    rec.frames.push_back(f);
  }
  // Plays every frame of `rec` with `pacing`; the sleeps it asked the clock for.
  const auto sleeps = [&](leap::Pacing pacing) {
    leap::RecordingSource src(rec);
    FakeClock clock;
    leap::Playback p(src, pacing, clock);
    int n = 0;
    while (p.next()) ++n;
    EXPECT_EQ(n, 6);
    return clock.sleeps;
  };
  // 10000 and 19000 wait 9 and 18 ms after the start; 15000 goes back: restart, 17000 waits
  // 2 ms from it; 9 s ahead is a gap: released at once.
  EXPECT_EQ(sleeps(leap::Pacing::kOwnTiming),
            (std::vector<std::int64_t>{5'009'000, 5'018'000, 5'020'000}));
  EXPECT_TRUE(sleeps(leap::Pacing::kAsFastAsPossible).empty());
}

// ---------------------------------------------------------------------------------------------
// The CLI.

namespace {
using flowsculpt::test::Ran;
using flowsculpt::test::run_cli;
int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}
}  // namespace

TEST(LeapCli, HandsPrintsPerFrameStates) {
  REQUIRE_LEAP_DATA();
  const Ran r = run_cli("hands " + kLeapDir + "/gun.json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(count(r.output, "  -----  TI...  "), 134) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("# 134 frames"), std::string::npos);
  EXPECT_NE(r.output.find("absent,thumb_index"), std::string::npos);
}

TEST(LeapCli, HandsRecordsAndReadsBack) {
  REQUIRE_LEAP_DATA();
  const fs::path out = fs::temp_directory_path() / "flowsculpt_test_leap_cli_rec.json";
  const Ran r = run_cli("hands " + kLeapDir + "/grab.json --record " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Ran again = run_cli("hands " + out.string());
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("# 374 frames"), std::string::npos);
  // Same states and commands, line for line.
  EXPECT_EQ(again.output, r.output.substr(0, r.output.find("# recorded")));
  fs::remove(out);
}

TEST(LeapCli, BadFileGivesOneClearErrorAndNonZeroExit) {
  const fs::path bad = fs::temp_directory_path() / "flowsculpt_test_leap_bad.json";
  {
    std::ofstream o(bad);
    o << "{\"metadata\":{\"protocolVersion\":6},\"frames\":[{\"hands\":[{\"id\":1}],"
         "\"pointables\":[],\"timestamp\":5}]}";
  }
  const Ran r = run_cli("hands " + bad.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.output,
            "flowsculpt hands: " + bad.string() + ":1:55: frames[0].hands[0].type: missing\n");
  fs::remove(bad);
  // A host name is refused before anything connects (no DNS wait): one line naming the URL.
  const Ran ws = run_cli("hands ws://leap.example.com:6437/v6.json");
  EXPECT_EQ(ws.code, 2);
  EXPECT_NE(ws.output.find("ws://leap.example.com:6437/v6.json"), std::string::npos) << ws.output;
  EXPECT_EQ(count(ws.output, "\n"), 1) << ws.output;
}

// The live path end to end: a WebSocket server on 127.0.0.1 speaks protocol v6 and serves
// gun.json's frames; `flowsculpt hands ws://…` prints their states and records them, and quits
// on SIGINT.
TEST(LeapCli, HandsReadsTheLiveServiceAndRecordsIt) {
  REQUIRE_LEAP_DATA();
  auto frames = flowsculpt::input::load_playback_messages(kLeapDir + "/gun.json");
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  flowsculpt::input::TestWsServerOptions options;
  options.script = frames.value();
  options.wait_for_client_message = true;
  options.interval_s = 1.0 / 120.0;  // a device's pace (the client keeps only the newest 64 of a flood)
  auto server = flowsculpt::input::TestWsServer::start(options);
  ASSERT_TRUE(server.ok()) << server.error().message;
  const fs::path out = fs::temp_directory_path() / ("flowsculpt_test_leap_live_" + std::to_string(getpid()));
  const std::string url = "ws://127.0.0.1:" + std::to_string(server.value()->port()) + "/v6.json";
  const std::string cmd = std::string(FLOWSCULPT_CLI) + " hands " + url + " --record " + out.string() +
                          ".json > " + out.string() + ".txt 2>&1 & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  int pid = 0;
  ASSERT_EQ(std::fscanf(p, "%d", &pid), 1);
  pclose(p);
  auto printed = [&] {
    std::ifstream in(out.string() + ".txt");
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  for (int k = 0; k < 200 && count(printed(), "  -----  TI...  ") < 134; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGINT);
  for (int k = 0; k < 100 && kill(pid, 0) == 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::string text = printed();
  EXPECT_EQ(count(text, "  -----  TI...  "), 134) << text.substr(0, 2000);
  EXPECT_NE(text.find("hand tracker: connected"), std::string::npos) << text.substr(0, 2000);
  auto rec = flowsculpt::input::leap::load_recording(out.string() + ".json");
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  EXPECT_EQ(rec.value().frames.size(), 134u);
  fs::remove(out.string() + ".json");
  fs::remove(out.string() + ".txt");
}
