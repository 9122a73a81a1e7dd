#pragma once
/// Every control of the studio — keys, mouse, gamepad — in one table: the F1 help overlay
/// draws it, `flowsculpt-studio --list-controls` prints it, and a test checks it against the
/// key handling (each GLFW key and button the studio's sources test, each field of
/// input::GamepadActions, is named in some row's `codes`).
#include <span>
#include <string>
#include <string_view>

namespace flowsculpt::studio {

struct Control {
  std::string_view section;  ///< "keys", "mouse" or "gamepad"
  std::string_view input;    ///< what the person presses: "Ctrl+Z", "wheel", "right trigger"
  std::string_view shape;    ///< what it does in Shape mode ("" nothing)
  std::string_view sketch;   ///< what it does in Sketch mode ("" nothing)
  std::string_view codes;    ///< the identifiers the handling tests, space separated
};

/// The table, in the order the overlay lists it.
std::span<const Control> controls();

/// One line per control: "section<TAB>input<TAB>shape<TAB>sketch<TAB>codes".
std::string controls_text();

/// The F1 overlay over a ui_w × ui_h window [UI px]: the table in three columns; its close
/// button clears `open`.
void help_overlay(bool& open, float ui_w, float ui_h);

}  // namespace flowsculpt::studio
