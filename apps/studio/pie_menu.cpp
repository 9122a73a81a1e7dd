#include "pie_menu.hpp"

#include <imgui.h>

#include <cmath>
#include <numbers>

namespace flowsculpt::studio {

namespace {
constexpr float kPi = std::numbers::pi_v<float>;
// The centre angle of slice i of n: the first at the top, then clockwise (y is down on screen).
float slice_angle(int i, int n) { return -0.5f * kPi + 2.0f * kPi * float(i) / float(n); }
}  // namespace

void PieMenu::open(float x, float y, std::vector<PieItem> items, std::vector<PieSwatch> swatches) {
  items_ = std::move(items);
  swatches_ = std::move(swatches);
  open_ = !items_.empty();
  cx_ = x, cy_ = y;
  aimed_ = -1;
  frames_open_ = 0;
  const ImVec2 m = ImGui::GetCurrentContext() ? ImGui::GetIO().MousePos : ImVec2(x, y);
  opened_mouse_x_ = m.x, opened_mouse_y_ = m.y;
}

std::pair<float, float> PieMenu::swatch_center(int k) const {
  const float a = slice_angle(k, int(swatches_.size()));
  return {cx_ + kSwatchRing * std::cos(a), cy_ + kSwatchRing * std::sin(a)};
}

int PieMenu::swatch_at(float x, float y) const {
  for (int k = 0; k < int(swatches_.size()); ++k) {
    const auto [sx, sy] = swatch_center(k);
    if ((x - sx) * (x - sx) + (y - sy) * (y - sy) <= kSwatchRadius * kSwatchRadius) return k;
  }
  return -1;
}

int PieMenu::slice_at(float x, float y) const {
  const int n = int(items_.size());
  if (n == 0 || swatch_at(x, y) >= 0) return -1;
  const float dx = x - cx_, dy = y - cy_;
  const float r = std::sqrt(dx * dx + dy * dy);
  if (r < kInner || r > kOuter * 1.6f) return -1;  // a little beyond the ring still counts
  float a = std::atan2(dy, dx) - slice_angle(0, n) + kPi / float(n);  // slice 0 spans ±π/n
  a = std::fmod(a + 4.0f * kPi, 2.0f * kPi);
  return int(a / (2.0f * kPi / float(n))) % n;
}

void PieMenu::aim(float dx, float dy) {
  if (!open_) return;
  if (dx * dx + dy * dy < 0.25f) {
    aimed_ = -1;
    return;
  }
  // Stick y is up; screen y is down.
  aimed_ = slice_at(cx_ + dx * kOuter * 0.8f, cy_ - dy * kOuter * 0.8f);
}

void PieMenu::pick() {
  if (open_ && aimed_ >= 0) choose(aimed_);
  else close();
}

void PieMenu::choose(int index) {
  PieItem& item = items_[std::size_t(index)];
  if (item.panel) {
    panel_ = index;
    panel_x_ = cx_, panel_y_ = cy_;
  } else {
    panel_ = -1;
  }
  if (item.action) item.action();
  open_ = false;
}

int PieMenu::draw_swatches(ImDrawList* dl, float mx, float my) const {
  const int under = swatch_at(mx, my);
  for (int k = 0; k < int(swatches_.size()); ++k) {
    const PieSwatch& sw = swatches_[std::size_t(k)];
    const auto [sx, sy] = swatch_center(k);
    const ImVec2 c(sx, sy);
    dl->AddCircleFilled(c, kSwatchRadius, IM_COL32(sw.color.r, sw.color.g, sw.color.b, 255), 20);
    dl->AddCircle(c, kSwatchRadius, k == under ? IM_COL32(236, 120, 30, 255) : IM_COL32(20, 22, 26, 230), 20,
                  k == under ? 3.0f : 1.5f);
    // The key's digit, dark on light colours and light on dark ones.
    const int luma = (299 * sw.color.r + 587 * sw.color.g + 114 * sw.color.b) / 1000;
    const ImVec2 size = ImGui::CalcTextSize(sw.label.c_str());
    dl->AddText(ImVec2(sx - 0.5f * size.x, sy - 0.5f * size.y),
                luma > 140 ? IM_COL32(20, 20, 20, 255) : IM_COL32(250, 250, 250, 255), sw.label.c_str());
  }
  return under;
}

void PieMenu::draw() {
  if (panel_ >= 0 && panel_ < int(items_.size())) {
    bool keep = true;
    ImGui::SetNextWindowPos(ImVec2(panel_x_, panel_y_), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin((items_[std::size_t(panel_)].label + "##pie").c_str(), &keep,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse))
      items_[std::size_t(panel_)].panel();
    ImGui::End();
    if (!keep) panel_ = -1;
  }
  if (!open_) return;
  ++frames_open_;
  const ImVec2 m = ImGui::GetIO().MousePos;
  const bool moved = std::abs(m.x - opened_mouse_x_) + std::abs(m.y - opened_mouse_y_) > 2.0f;
  const int hovered = moved || aimed_ < 0 ? slice_at(m.x, m.y) : aimed_;
  if (moved) aimed_ = -1;
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  const int n = int(items_.size());
  const float half = kPi / float(n);
  for (int i = 0; i < n; ++i) {
    const float a0 = slice_angle(i, n) - half + 0.02f, a1 = slice_angle(i, n) + half - 0.02f;
    dl->PathClear();
    dl->PathArcTo(ImVec2(cx_, cy_), kOuter, a0, a1, 16);
    dl->PathArcTo(ImVec2(cx_, cy_), kInner, a1, a0, 8);
    dl->PathFillConvex(i == hovered ? IM_COL32(236, 120, 30, 235) : IM_COL32(48, 52, 60, 225));
    const float a = slice_angle(i, n), rl = 0.5f * (kInner + kOuter);
    const ImVec2 size = ImGui::CalcTextSize(items_[std::size_t(i)].label.c_str());
    dl->AddText(ImVec2(cx_ + rl * std::cos(a) - 0.5f * size.x, cy_ + rl * std::sin(a) - 0.5f * size.y),
                IM_COL32(250, 250, 250, 255), items_[std::size_t(i)].label.c_str());
  }
  dl->AddCircle(ImVec2(cx_, cy_), kInner - 4.0f, IM_COL32(48, 52, 60, 200), 24, 2.0f);
  const int swatch = draw_swatches(dl, m.x, m.y);
  const std::string& tip = swatch >= 0     ? swatches_[std::size_t(swatch)].tooltip
                           : hovered >= 0 ? items_[std::size_t(hovered)].tooltip
                                          : std::string();
  if (!tip.empty()) ImGui::SetTooltip("%s", tip.c_str());
  // The click that opened nothing else: choose the slice or swatch under it, or close.
  if (frames_open_ > 1 && (ImGui::IsMouseClicked(ImGuiMouseButton_Left) || ImGui::IsMouseClicked(ImGuiMouseButton_Right))) {
    const bool left = ImGui::IsMouseClicked(ImGuiMouseButton_Left);
    if (swatch >= 0 && left) {
      if (swatches_[std::size_t(swatch)].action) swatches_[std::size_t(swatch)].action();
      close();
    } else if (hovered >= 0 && left) {
      choose(hovered);
    } else {
      close();
    }
  }
}

}  // namespace flowsculpt::studio
