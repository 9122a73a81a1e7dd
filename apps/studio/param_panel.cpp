// The settings panel drawn from a parameter table (param_panel.hpp).
#include "param_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <vector>

#include "ui_tip.hpp"

namespace flowsculpt::studio {

namespace {
/// Below this slider width the labels go above the sliders [UI px at the 13 px font].
constexpr float kMinSliderWidth = 120.0f;
}  // namespace

int param_panel(std::span<PanelRow> rows, const RowPicture& picture) {
  // The groups in the order they first appear, and the widest label.
  std::vector<std::string_view> groups;
  float label_w = 0.0f;
  for (const PanelRow& r : rows) {
    if (std::find(groups.begin(), groups.end(), r.info->group) == groups.end())
      groups.push_back(r.info->group);
    label_w = std::max(label_w, ImGui::CalcTextSize(r.info->label.data(),
                                                    r.info->label.data() + r.info->label.size()).x);
  }
  const ImGuiStyle& style = ImGui::GetStyle();
  label_w += style.ItemInnerSpacing.x;
  int changed = -1;
  for (std::string_view group : groups) {
    const std::string header = std::string(group) + "##group";
    if (!ImGui::CollapsingHeader(header.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) continue;
    const bool above =
        ImGui::GetContentRegionAvail().x - label_w < kMinSliderWidth * ImGui::GetFontSize() / 13.0f;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      PanelRow& r = rows[i];
      const core::ParamInfo& p = *r.info;
      if (p.group != group) continue;
      const std::string tip = tooltip_text(p);
      const std::function<void()> row_picture = picture ? std::function<void()>([&] { picture(i); }) : nullptr;
      const std::string id = "##" + std::string(p.name);
      ImGui::PushID(int(i));
      ImGui::AlignTextToFramePadding();
      ImGui::TextUnformatted(p.label.data(), p.label.data() + p.label.size());
      item_tip(tip, row_picture);
      if (!above) ImGui::SameLine(label_w + style.WindowPadding.x);
      ImGui::SetNextItemWidth(-1.0f);
      bool edited = false;
      if (p.kind == core::ParamKind::kToggle) {
        bool on = r.value != 0.0f;
        edited = ImGui::Checkbox(id.c_str(), &on);
        r.value = on ? 1.0f : 0.0f;
      } else {
        const SliderSpec s = slider_spec(p);
        // AlwaysClamp: a value typed with Ctrl+click stays in the table's range.
        edited = ImGui::SliderFloat(id.c_str(), &r.value, s.lo, s.hi, s.format.c_str(),
                                    ImGuiSliderFlags_AlwaysClamp |
                                        (s.log ? ImGuiSliderFlags_Logarithmic : 0));
      }
      item_tip(tip, row_picture);
      if (edited) changed = int(i);
      ImGui::PopID();
    }
  }
  return changed;
}

}  // namespace flowsculpt::studio
