#pragma once
/// The shared Leap recordings (../shared/data/leap) against the tracker's own `extended` labels:
/// per-finger agreement of the finger rules, for test_leap and test_leap_thumb.
#include <filesystem>
#include <functional>
#include <string>

#include "input/leap/agreement.hpp"
#include "input/leap/fingers.hpp"
#include "input/leap/recording.hpp"

namespace flowsculpt::test {

namespace leap = flowsculpt::input::leap;

/// The six shared recordings, by file name without ".json".
inline constexpr const char* kLeapRecordings[] = {
    "grab", "pinch", "gun", "HandSplay-110fps", "confidence2-49fps", "waiting-short"};

/// Skips the test when the folder `dir` lacks the recordings (a fresh clone has no ../shared).
#define FLOWSCULPT_REQUIRE_LEAP_DATA(dir)                                            \
  do {                                                                               \
    if (!std::filesystem::exists(std::string(dir) + "/gun.json")) {                  \
      GTEST_SKIP() << "../shared/data/leap not found: " << (dir)                     \
                   << " (the shared Leap recordings; see ../shared/data/README.md)"; \
    }                                                                                \
  } while (0)

/// dir/NAME.json, loaded; a failure is a test failure (and an empty recording).
leap::Recording load_leap(const std::string& dir, const std::string& name);

/// Per-finger agreement with the `extended` labels over all hands of all frames.
using Agreement = leap::LabelAgreement;

/// Changes a hand before it is tracked (a rotation, a scaling), or nothing.
using HandEdit = std::function<void(leap::LeapHand&)>;

/// The agreement of HandTracker with `opts` over `rec`, each hand edited by `edit` first.
Agreement agreement(const leap::Recording& rec, const leap::FingerOptions& opts,
                    const HandEdit& edit = {});

}  // namespace flowsculpt::test
