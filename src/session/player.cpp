#include "session/player.hpp"

#include <cstdio>
#include <utility>

namespace flowsculpt::session {

Player::Player(sph2d::ShapeEngine& engine, std::vector<core::Command> commands, std::string source)
    : apply_([&engine](const core::Command& c) { return engine.apply(c); }),
      advance_([&engine](double t) { engine.advance_to(t); }),
      time_([&engine] { return engine.time(); }),
      commands_(std::move(commands)),
      source_(std::move(source)) {}

Player::Player(sketch3d::Sketch& sketch, std::vector<core::Command> commands, std::string source)
    : apply_([&sketch](const core::Command& c) { return sketch.apply(c); }),
      advance_([&sketch](double t) { sketch.advance_to(t); }),
      time_([&sketch] { return sketch.time(); }),
      commands_(std::move(commands)),
      source_(std::move(source)) {}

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
