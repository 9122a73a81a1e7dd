#pragma once
/// Window input as a list of events per UI frame (GLFW callbacks fill it), so a press and a
/// release that arrive between two frames — as injected events do — are both seen.
#include <vector>

namespace flowsculpt::studio {

struct InputEvent {
  enum class Type { kMove, kButton, kKey, kScroll } type = Type::kMove;
  int code = 0;          ///< GLFW_MOUSE_BUTTON_* or GLFW_KEY_*
  bool press = false;    ///< button/key went down (true) or up (false); key repeats are dropped
  int mods = 0;          ///< GLFW_MOD_* at the event
  double x = 0, y = 0;   ///< pointer in framebuffer pixels (y down) at the event
  double scroll = 0;     ///< wheel notches (positive: away from the user)
  bool over_ui = false;  ///< the pointer was over an ImGui window (the scene ignores presses)
  bool synthetic = false;  ///< made from the gamepad (its left trigger is Space, which never pans)
};

/// What a mode gets each UI frame.
struct FrameInput {
  std::vector<InputEvent> events;
  double x = 0, y = 0;  ///< pointer now [framebuffer px]
  int fb_w = 1, fb_h = 1;
  bool keyboard_taken = false;  ///< an ImGui text field has the keyboard
};

}  // namespace flowsculpt::studio
