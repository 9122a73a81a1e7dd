#include "support/leap_agreement.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "input/leap/tracker.hpp"

namespace flowsculpt::test {

leap::Recording load_leap(const std::string& dir, const std::string& name) {
  auto r = leap::load_recording(dir + "/" + name + ".json");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r.value()) : leap::Recording{};
}

double Agreement::all() const {
  int a = 0;
  for (int x : agree) a += x;
  return hands ? double(a) / (5.0 * hands) : 0.0;
}

double Agreement::worst() const {
  double w = 1.0;
  for (int f = 0; f < 5; ++f) w = std::min(w, finger(f));
  return w;
}

Agreement agreement(const leap::Recording& rec, const leap::FingerOptions& opts,
                    const HandEdit& edit) {
  Agreement a;
  leap::HandTracker tracker({{0, 0}, {1, 1}}, opts);
  for (leap::LeapFrame f : rec.frames) {
    if (edit) {
      for (leap::LeapHand& h : f.hands) edit(h);
    }
    const leap::TrackedFrame t = tracker.update(f);
    for (const leap::TrackedHand* h : {&t.left, &t.right}) {
      if (!h->present) continue;
      ++a.hands;
      for (std::size_t k = 0; k < 5; ++k) a.agree[k] += h->up[k] == h->source->fingers[k].extended;
    }
  }
  return a;
}

}  // namespace flowsculpt::test
