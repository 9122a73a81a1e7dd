// The controls table (controls.hpp) and the F1 help overlay drawn from it.
#include "controls.hpp"

#include <imgui.h>

#include <algorithm>
#include <string_view>
#include <vector>

namespace flowsculpt::studio {

namespace {

// One control a line: section | input | Shape | Sketch | codes ("" for nothing).
constexpr std::string_view kTable = R"(keys | F1 | this help (again or Escape: close) | same | GLFW_KEY_F1
keys | Tab | switch to Sketch | switch to Shape | GLFW_KEY_TAB
keys | N | show or hide the settings panel | same | GLFW_KEY_N
keys | P | pause (the clock stands) | pause (dark gray background) | GLFW_KEY_P
keys | V | preview: the picture only (again or Escape: back) | same, no tools or cursor | GLFW_KEY_V
keys | M | pie menu at the pointer | same | GLFW_KEY_M
keys | Ctrl+Z | undo the last action | same | GLFW_KEY_Z GLFW_MOD_CONTROL
keys | Ctrl+Shift+Z, Ctrl+Y | redo | same | GLFW_KEY_Y GLFW_MOD_SHIFT
keys | Ctrl+S | save the session to Documents/flowsculpt | same | GLFW_KEY_S
keys | F12 / Shift+F12 | screenshot / MP4 of the last seconds | same | GLFW_KEY_F12
keys | B held | blow from the pointer (without a microphone) | blow along the view | GLFW_KEY_B
keys | Space held | the left hand's clench: attract |  | GLFW_KEY_SPACE
keys | Home | frame the container again |  | GLFW_KEY_HOME
keys | F |  | freeze on/off | GLFW_KEY_F
keys | E held |  | eraser sphere at the cursor | GLFW_KEY_E
keys | H held |  | hand sphere follows the cursor | GLFW_KEY_H
keys | Shift+H held |  | both hand spheres (the second mirrored across the view's centre) |
keys | C held |  | recolour brush: repaints what it touches with the brush colour | GLFW_KEY_C
keys | 1 … 9 / Shift+1 … 9 |  | pick a palette colour / pin the brush colour there | GLFW_KEY_1 GLFW_KEY_9
mouse | click a swatch around the pie menu |  | pick that palette colour |
keys | G |  | the modulation matrix (source → target) | GLFW_KEY_G
keys | X | symmetry: mirror on/off | same (the x plane) | GLFW_KEY_X
keys | K | symmetry: radial copies 1, 2, 3, 4, 6, 8, 12 | same | GLFW_KEY_K
keys | Escape | close help or pie; leave preview; else quit | same | GLFW_KEY_ESCAPE
mouse | left-drag | draw a control trajectory (Touch: move the hand outline) | brush stroke on the depth plane | GLFW_MOUSE_BUTTON_LEFT
mouse | Shift + left-drag | draw a lasso (the range; in Touch: both hands' outlines) |  | GLFW_MOD_SHIFT
mouse | right button | held: the clench (attract) | drag: orbit | GLFW_MOUSE_BUTTON_RIGHT
mouse | middle-drag | pan | pan | GLFW_MOUSE_BUTTON_MIDDLE
mouse | Space + left-drag | pan (the clench ends) |  |
mouse | wheel | zoom about the pointer | zoom |
mouse | Ctrl + wheel | viscosity (thumb-index distance; starts at visc max) | brush depth plane +/- 5 cm a notch | GLFW_KEY_LEFT_CONTROL GLFW_KEY_RIGHT_CONTROL
gamepad | right trigger | draw a trajectory | draw (its depth is the pen pressure) | draw_begin draw_end drawing pressure
gamepad | left trigger | the clench | hand sphere at the brush tip | hand_begin hand_end hand
gamepad | right stick | moves the pointer | moves the pointer | look
gamepad | left stick | aims in the pie menu | joystick X/Y modulation; aims in the pie | joystick
gamepad | X | pie menu | pie menu | menu
gamepad | Y |  | freeze on/off | freeze
gamepad | B |  | eraser on/off | eraser
gamepad | A | pause (picks in the pie) | same | pause
gamepad | D-pad up/down |  | brush depth plane +/- 5 cm | depth_step
gamepad | Back | undo | undo | undo)";

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

std::vector<Control> parse_table() {
  std::vector<Control> rows;
  for (std::size_t at = 0; at < kTable.size();) {
    std::size_t end = kTable.find('\n', at);
    if (end == std::string_view::npos) end = kTable.size();
    std::string_view line = kTable.substr(at, end - at), cells[5];
    for (std::string_view& cell : cells) {
      const std::size_t bar = line.find('|');
      cell = trimmed(line.substr(0, bar));
      line = bar == std::string_view::npos ? std::string_view() : line.substr(bar + 1);
    }
    rows.push_back({cells[0], cells[1], cells[2], cells[3], cells[4]});
    at = end + 1;
  }
  return rows;
}

}  // namespace

std::span<const Control> controls() {
  static const std::vector<Control> rows = parse_table();
  return rows;
}

std::string controls_text() {
  std::string out;
  for (const Control& c : controls()) {
    const std::string_view cells[] = {c.section, c.input, c.shape, c.sketch, c.codes};
    for (std::size_t k = 0; k < 5; ++k) out.append(cells[k]).append(k < 4 ? "\t" : "\n");
  }
  return out;
}

void help_overlay(bool& open, float ui_w, float ui_h) {
  ImGui::SetNextWindowPos(ImVec2(ui_w * 0.5f, ui_h * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(std::min(ui_w - 20.0f, 900.0f), std::min(ui_h - 20.0f, 640.0f)));
  ImGui::SetNextWindowBgAlpha(0.96f);
  if (ImGui::Begin("Controls (F1)", &open, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings)) {
    std::string section;
    for (const Control& c : controls()) {
      if (section != c.section) {
        if (!section.empty()) ImGui::EndTable();
        section = c.section;
        ImGui::Spacing();
        ImGui::TextUnformatted(section.c_str());
        ImGui::BeginTable(section.c_str(), 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV);
        ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 150.0f);
        ImGui::TableSetupColumn("Shape");
        ImGui::TableSetupColumn("Sketch");
        ImGui::TableHeadersRow();
      }
      ImGui::TableNextRow();
      for (std::string_view cell : {c.input, c.shape, c.sketch}) {
        ImGui::TableNextColumn();
        if (cell.empty()) cell = "-";
        ImGui::TextWrapped("%.*s", int(cell.size()), cell.data());
      }
    }
    if (!section.empty()) ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace flowsculpt::studio
