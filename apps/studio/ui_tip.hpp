#pragma once
/// The tooltip of the last ImGui item, shown while it is hovered.
#include <imgui.h>

#include <functional>
#include <string>

namespace flowsculpt::studio {

inline void item_tip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

/// The same with its text wrapped at 32 font sizes and, when given, `picture` drawn into the
/// open tooltip above the text (a live preview, tip_preview.hpp).
inline void item_tip(const std::string& text, const std::function<void()>& picture) {
  if (!ImGui::IsItemHovered()) return;
  ImGui::BeginTooltip();
  if (picture) picture();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 32.0f);
  ImGui::TextUnformatted(text.c_str());
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

}  // namespace flowsculpt::studio
