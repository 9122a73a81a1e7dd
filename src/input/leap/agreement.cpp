#include "input/leap/agreement.hpp"

#include <algorithm>
#include <cstdio>

namespace flowsculpt::input::leap {

void LabelAgreement::add(const TrackedFrame& t) {
  for (const TrackedHand* h : {&t.left, &t.right}) {
    if (!h->present || !h->source) continue;
    ++hands;
    for (std::size_t k = 0; k < agree.size(); ++k) {
      agree[k] += h->up[k] == h->source->fingers[k].extended;
    }
  }
}

double LabelAgreement::all() const {
  std::int64_t a = 0;
  for (std::int64_t x : agree) a += x;
  return hands ? double(a) / (double(finger::kCount) * double(hands)) : 0.0;
}

double LabelAgreement::worst() const {
  double w = 1.0;
  for (int f = 0; f < finger::kCount; ++f) w = std::min(w, finger(f));
  return w;
}

std::string LabelAgreement::summary() const {
  static constexpr const char* kNames[finger::kCount] = {"thumb", "index", "middle", "ring",
                                                         "pinky"};
  std::string s = std::to_string(hands) + " hands:";
  char buf[48];
  for (int f = 0; f < finger::kCount; ++f) {
    std::snprintf(buf, sizeof buf, " %s %.1f %%,", kNames[f], 100.0 * finger(f));
    s += buf;
  }
  std::snprintf(buf, sizeof buf, " all %.1f %%", 100.0 * all());
  return s + buf;
}

}  // namespace flowsculpt::input::leap
