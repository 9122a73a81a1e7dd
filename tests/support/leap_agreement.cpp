#include "support/leap_agreement.hpp"

#include <gtest/gtest.h>

#include "input/leap/tracker.hpp"

namespace flowsculpt::test {

leap::Recording load_leap(const std::string& dir, const std::string& name) {
  auto r = leap::load_recording(dir + "/" + name + ".json");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r.value()) : leap::Recording{};
}

Agreement agreement(const leap::Recording& rec, const leap::FingerOptions& opts,
                    const HandEdit& edit) {
  Agreement a;
  leap::HandTracker tracker({{0, 0}, {1, 1}}, opts);
  for (leap::LeapFrame f : rec.frames) {
    if (edit) {
      for (leap::LeapHand& h : f.hands) edit(h);
    }
    a.add(tracker.update(f));
  }
  return a;
}

}  // namespace flowsculpt::test
