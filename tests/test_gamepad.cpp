// The gamepad in the Flystick's roles (seed 001 §4.1): edges, trigger hysteresis, dead zone.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "input/gamepad.hpp"
#include "input/pen.hpp"

using namespace flowsculpt::input;

namespace {
GamepadState with_trigger(float right, float left = -1.0f) {
  GamepadState s;
  s.axes[pad::kRightTrigger] = right;
  s.axes[pad::kLeftTrigger] = left;
  return s;
}
}  // namespace

TEST(Gamepad, TriggerBeginsAndEndsOneStrokeThroughATremble) {
  GamepadMapper m;
  EXPECT_FALSE(m.update(with_trigger(-1.0f)).drawing);
  GamepadActions a = m.update(with_trigger(0.5f));
  EXPECT_TRUE(a.draw_begin);
  EXPECT_TRUE(a.drawing);
  EXPECT_NEAR(a.pressure, 0.75f, 1e-6f);
  // A half-pressed trigger trembling around 0 neither ends nor restarts the stroke.
  for (float v : {0.1f, -0.1f, 0.15f, -0.15f, 0.0f}) {
    a = m.update(with_trigger(v));
    EXPECT_FALSE(a.draw_begin);
    EXPECT_FALSE(a.draw_end);
    EXPECT_TRUE(a.drawing);
  }
  a = m.update(with_trigger(-0.9f));
  EXPECT_TRUE(a.draw_end);
  EXPECT_FALSE(a.drawing);
  EXPECT_EQ(a.pressure, 0.0f);
  EXPECT_FALSE(m.update(with_trigger(-0.9f)).draw_end);  // once
}

TEST(Gamepad, ButtonsToggleOnTheirPressOnly) {
  GamepadMapper m;
  GamepadState s;
  s.buttons[pad::kY] = true;
  s.buttons[pad::kX] = true;
  GamepadActions a = m.update(s);
  EXPECT_TRUE(a.freeze);
  EXPECT_TRUE(a.menu);
  EXPECT_FALSE(a.eraser);
  EXPECT_FALSE(a.pause);
  a = m.update(s);  // still held: no second toggle
  EXPECT_FALSE(a.freeze);
  EXPECT_FALSE(a.menu);
  s = {};
  s.buttons[pad::kB] = s.buttons[pad::kA] = s.buttons[pad::kBack] = true;
  a = m.update(s);
  EXPECT_TRUE(a.eraser);
  EXPECT_TRUE(a.pause);
  EXPECT_TRUE(a.undo);
  s = {};
  s.buttons[pad::kDpadUp] = true;
  EXPECT_EQ(m.update(s).depth_step, 1);
  s = {};
  s.buttons[pad::kDpadDown] = true;
  EXPECT_EQ(m.update(s).depth_step, -1);
}

TEST(Gamepad, StickDeadZoneAndUpIsPositive) {
  GamepadMapper m({.dead_zone = 0.2f});
  GamepadState s;
  s.axes[pad::kLeftX] = 0.1f, s.axes[pad::kLeftY] = -0.1f;  // resting off centre
  GamepadActions a = m.update(s);
  EXPECT_EQ(a.joystick.x, 0.0f);
  EXPECT_EQ(a.joystick.y, 0.0f);
  s.axes[pad::kLeftX] = 0.0f, s.axes[pad::kLeftY] = -1.0f;  // pushed away: GLFW says −y
  a = m.update(s);
  EXPECT_NEAR(a.joystick.y, 1.0f, 1e-6f);
  s.axes[pad::kLeftX] = 0.6f, s.axes[pad::kLeftY] = 0.0f;  // halfway past the dead zone
  a = m.update(s);
  EXPECT_NEAR(a.joystick.x, 0.5f, 1e-6f);
  s.axes[pad::kLeftX] = std::numeric_limits<float>::quiet_NaN();  // a broken driver value
  a = m.update(s);
  EXPECT_EQ(a.joystick.x, 0.0f);
  EXPECT_EQ(a.joystick.y, 0.0f);
}

TEST(Gamepad, UnplugEndsHeldTriggers) {
  GamepadMapper m;
  m.update(with_trigger(1.0f, 1.0f));
  GamepadActions a = m.release();
  EXPECT_TRUE(a.draw_end);
  EXPECT_TRUE(a.hand_end);
  a = m.release();
  EXPECT_FALSE(a.draw_end);
  EXPECT_TRUE(m.update(with_trigger(1.0f)).draw_begin);  // a new stroke after replugging
}

TEST(Pen, PressureIsTheValuatorsShareOfItsRange) {
  EXPECT_FLOAT_EQ(normalize_pressure(0, 0, 65535), 0.0f);
  EXPECT_FLOAT_EQ(normalize_pressure(65535, 0, 65535), 1.0f);
  EXPECT_NEAR(normalize_pressure(16384, 0, 65536), 0.25f, 1e-6f);
  EXPECT_NEAR(normalize_pressure(512, 0, 1024), 0.5f, 1e-6f);  // a 1024-level Wacom
  EXPECT_FLOAT_EQ(normalize_pressure(-5, 0, 1024), 0.0f);       // clamped
  EXPECT_FLOAT_EQ(normalize_pressure(2000, 0, 1024), 1.0f);
  EXPECT_FLOAT_EQ(normalize_pressure(10, 5, 5), 0.0f);           // an empty range
  EXPECT_FLOAT_EQ(normalize_pressure(std::nan(""), 0, 1), 0.0f);
}
