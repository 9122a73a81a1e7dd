#pragma once
/// A radial (pie) menu at the pointer, [seed001 §4.1]'s "Extended Pie Menus": the slices sit
/// around the point where it opened, so every choice is one short flick away. A slice either
/// acts at once (Pause, Freeze) or opens a small settings window there (Brush…, Fluid…).
/// Open with M (or the gamepad's X); choose with a click or the gamepad's stick + A; a click in
/// the middle, outside, M or Escape closes it.
#include <functional>
#include <string>
#include <vector>

namespace flowsculpt::studio {

struct PieItem {
  std::string label;
  std::string tooltip;               ///< one line in plain words, shown while hovered
  std::function<void()> action;      ///< acts at once (may be empty when `panel` is set)
  std::function<void()> panel;       ///< draws ImGui widgets in the item's settings window
};

class PieMenu {
 public:
  /// Slice geometry in UI pixels: the ring between these radii is clickable.
  static constexpr float kInner = 34.0f, kOuter = 120.0f;

  /// Opens at (x, y) [UI px] with `items` (the first slice is at the top, then clockwise).
  void open(float x, float y, std::vector<PieItem> items);
  void close() { open_ = false; }
  bool is_open() const { return open_; }
  /// Any settings window of a slice is showing.
  bool panel_open() const { return panel_ >= 0; }
  /// Gamepad: aim with a stick direction (x right, y up; |d| < 0.5 aims at nothing) and pick.
  void aim(float dx, float dy);
  void pick();

  /// Draws the menu and the open settings window; call between ImGui::NewFrame and Render.
  /// Clicks are read from ImGui (the menu is over everything while open).
  void draw();

  /// The slice under a point [UI px], or -1 (centre, outside, none).
  int slice_at(float x, float y) const;

 private:
  void choose(int index);

  bool open_ = false;
  float cx_ = 0, cy_ = 0;
  std::vector<PieItem> items_;
  int aimed_ = -1;     // the gamepad's choice while the pointer has not moved
  int panel_ = -1;     // item whose settings window is open
  float panel_x_ = 0, panel_y_ = 0;
  float opened_mouse_x_ = 0, opened_mouse_y_ = 0;
  int frames_open_ = 0;
};

}  // namespace flowsculpt::studio
