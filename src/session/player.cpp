#include "session/player.hpp"

#include <cstdio>
#include <utility>

namespace flowsculpt::session {

void Player::advance_to(double t_end) {
  while (next_ < commands_.size() && commands_[next_].t <= t_end) {
    const core::Command& c = commands_[next_];
    if (c.t > time_()) advance_(c.t);
    if (auto st = apply_(c); !st) {
      char head[96];
      std::snprintf(head, sizeof head, ": command %zu (t = %.9g s): ", next_ + 1, c.t);
      warnings_.push_back(source_ + head + st.error().message);
    }
    ++next_;
  }
  if (t_end > time_()) advance_(t_end);
}

}  // namespace flowsculpt::session
