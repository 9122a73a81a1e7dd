#include "session/player.hpp"

#include <cstdio>
#include <utility>

namespace flowsculpt::session {

Player::Player(sph2d::ShapeEngine& engine, std::vector<core::Command> commands, std::string source)
    : engine_(engine), commands_(std::move(commands)), source_(std::move(source)) {}

void Player::advance_to(double t_end) {
  while (next_ < commands_.size() && commands_[next_].t <= t_end) {
    const core::Command& c = commands_[next_];
    if (c.t > engine_.time()) engine_.advance_to(c.t);
    if (auto st = engine_.apply(c); !st) {
      char head[96];
      std::snprintf(head, sizeof head, ": command %zu (t = %.9g s): ", next_ + 1, c.t);
      warnings_.push_back(source_ + head + st.error().message);
    }
    ++next_;
  }
  if (t_end > engine_.time()) engine_.advance_to(t_end);
}

}  // namespace flowsculpt::session
