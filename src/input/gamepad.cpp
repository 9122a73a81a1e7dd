#include "input/gamepad.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace flowsculpt::input {

core::Vec2 apply_dead_zone(core::Vec2 v, float dead) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y)) return {};
  const float r = std::sqrt(v.x * v.x + v.y * v.y);
  if (r <= dead || r == 0.0f) return {};
  const float scaled = std::min(1.0f, (r - dead) / (1.0f - dead));
  return {v.x / r * scaled, v.y / r * scaled};
}

GamepadMapper::GamepadMapper(GamepadOptions options) : opts_(options) {
  FS_ASSERT(opts_.dead_zone >= 0.0f && opts_.dead_zone < 1.0f, "dead_zone in [0, 1)");
  FS_ASSERT(opts_.trigger_off < opts_.trigger_on && opts_.trigger_off > -1.0f && opts_.trigger_on < 1.0f,
            "trigger thresholds: -1 < off < on < 1");
}

GamepadActions GamepadMapper::update(const GamepadState& s) {
  GamepadActions a;
  auto edge = [&](int b) { return s.buttons[b] && !prev_.buttons[b]; };
  auto trigger = [&](int axis, bool& held, bool& begin, bool& end) {
    const float v = std::isfinite(s.axes[axis]) ? s.axes[axis] : -1.0f;
    if (!held && v > opts_.trigger_on) held = begin = true;
    else if (held && v < opts_.trigger_off) held = false, end = true;
    return std::clamp((v + 1.0f) * 0.5f, 0.0f, 1.0f);
  };
  const float depth = trigger(pad::kRightTrigger, drawing_, a.draw_begin, a.draw_end);
  a.drawing = drawing_;
  a.pressure = drawing_ ? depth : 0.0f;
  trigger(pad::kLeftTrigger, hand_, a.hand_begin, a.hand_end);
  a.hand = hand_;
  a.menu = edge(pad::kX);
  a.freeze = edge(pad::kY);
  a.eraser = edge(pad::kB);
  a.pause = edge(pad::kA);
  a.undo = edge(pad::kBack);
  // GLFW's sticks point +y down; the modulation source's Y is up.
  const core::Vec2 l = apply_dead_zone({s.axes[pad::kLeftX], s.axes[pad::kLeftY]}, opts_.dead_zone);
  const core::Vec2 r = apply_dead_zone({s.axes[pad::kRightX], s.axes[pad::kRightY]}, opts_.dead_zone);
  a.joystick = {l.x, -l.y};
  a.look = {r.x, -r.y};
  a.depth_step = (edge(pad::kDpadUp) ? 1 : 0) - (edge(pad::kDpadDown) ? 1 : 0);
  prev_ = s;
  return a;
}

GamepadActions GamepadMapper::release() {
  GamepadActions a;
  a.draw_end = drawing_;
  a.hand_end = hand_;
  drawing_ = hand_ = false;
  prev_ = GamepadState{};
  return a;
}

}  // namespace flowsculpt::input
