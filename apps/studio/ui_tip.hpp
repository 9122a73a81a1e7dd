#pragma once
/// The tooltip of the last ImGui item, shown while it is hovered.
#include <imgui.h>

namespace flowsculpt::studio {

inline void item_tip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace flowsculpt::studio
