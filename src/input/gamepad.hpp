#pragma once
/// A game controller in the roles of seed 001's ART Flystick2 ([seed001 §4.1]): the trigger draws, one
/// button opens the menu, the others toggle freeze, the eraser and pause, and the analog stick
/// is the joystick X/Y modulation source ([seed001 §4.4]). GamepadMapper turns raw controller states
/// (GLFW's standard gamepad layout, which SDL's controller database maps every common pad onto)
/// into edge-detected actions; the studio turns those into Commands. No window, no device:
/// tests drive it with synthetic states.
#include <array>
#include <cstdint>

#include "core/math.hpp"

namespace flowsculpt::input {

/// One controller sample in GLFW's standard layout (GLFWgamepadstate): buttons and axes are
/// indexed by the GLFW_GAMEPAD_BUTTON_* / GLFW_GAMEPAD_AXIS_* numbers, copied below so this
/// layer does not include GLFW.
struct GamepadState {
  std::array<bool, 15> buttons{};
  /// Sticks in [−1, 1] (+y down, as GLFW reports), triggers in [−1, 1] (−1 released).
  std::array<float, 6> axes{0, 0, 0, 0, -1, -1};
};

namespace pad {
inline constexpr int kA = 0, kB = 1, kX = 2, kY = 3, kLeftBumper = 4, kRightBumper = 5, kBack = 6,
                     kStart = 7, kGuide = 8, kLeftThumb = 9, kRightThumb = 10, kDpadUp = 11,
                     kDpadRight = 12, kDpadDown = 13, kDpadLeft = 14;
inline constexpr int kLeftX = 0, kLeftY = 1, kRightX = 2, kRightY = 3, kLeftTrigger = 4,
                     kRightTrigger = 5;
}  // namespace pad

struct GamepadOptions {
  /// Stick deflections below this radius read as 0 (worn sticks rest off centre), in [0, 1).
  float dead_zone = 0.15f;
  /// A trigger counts as pressed above `trigger_on` and released below `trigger_off` (the
  /// hysteresis keeps a half-pressed, trembling trigger from breaking a stroke); in (−1, 1),
  /// trigger_off < trigger_on.
  float trigger_on = 0.2f;
  float trigger_off = -0.2f;
};

/// What the controller asks for in one sample. Toggles are edges: true only in the sample the
/// button went down.
struct GamepadActions {
  bool draw_begin = false;  ///< right trigger pressed: begin a brush stroke (the Flystick trigger)
  bool draw_end = false;    ///< right trigger released: end it
  bool drawing = false;     ///< the right trigger is held
  /// Right trigger depth in [0, 1] while drawing: the pen-pressure modulation source.
  float pressure = 0.0f;
  bool hand_begin = false, hand_end = false;  ///< left trigger: the hand sphere at the brush tip
  bool hand = false;
  bool menu = false;    ///< X: open/close the pie menu (Flystick outer left)
  bool freeze = false;  ///< Y: toggle freeze (inner left)
  bool eraser = false;  ///< B: toggle the eraser (inner right)
  bool pause = false;   ///< A: toggle pause (outer right)
  bool undo = false;    ///< Back/Select
  /// Left stick, dead zone removed and rescaled so the edge of the dead zone is 0 and full
  /// deflection 1; +y up. The joystick X/Y modulation source of [seed001 §4.4].
  core::Vec2 joystick{};
  /// Right stick, same scaling: orbits the camera.
  core::Vec2 look{};
  /// D-pad up/down: move the brush depth plane one notch away/toward the viewer (edges; −1, 0, 1).
  int depth_step = 0;
};

/// Edge detection and filtering from one sample to the next (per controller).
class GamepadMapper {
 public:
  explicit GamepadMapper(GamepadOptions options = {});
  /// The actions of this sample relative to the previous one.
  GamepadActions update(const GamepadState& state);
  /// Forget the previous sample (the controller was unplugged): held triggers end.
  GamepadActions release();

 private:
  GamepadOptions opts_;
  GamepadState prev_{};
  bool drawing_ = false, hand_ = false;
};

/// Radial dead zone: |v| < dead → 0; else rescaled so that |out| runs 0..1 (clamped) along v.
core::Vec2 apply_dead_zone(core::Vec2 v, float dead);

}  // namespace flowsculpt::input
