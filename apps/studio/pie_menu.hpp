#pragma once
/// A radial (pie) menu at the pointer, [seed001 §4.1]'s "Extended Pie Menus": the slices sit
/// around the point where it opened, so every choice is one short flick away. A slice either
/// acts at once (Pause, Freeze) or opens a small settings window there (Brush…, Fluid…).
/// Open with M (or the gamepad's X); choose with a click or the gamepad's stick + A; a click in
/// the middle, outside, M or Escape closes it. Around the ring, an optional row of colour
/// swatches (Sketch mode's palette, keys 1–9): a click on one picks it and closes the menu.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/math.hpp"

struct ImDrawList;

namespace flowsculpt::studio {

struct PieItem {
  std::string label;
  std::string tooltip;               ///< one line in plain words, shown while hovered
  std::function<void()> action;      ///< acts at once (may be empty when `panel` is set)
  std::function<void()> panel;       ///< draws ImGui widgets in the item's settings window
};

struct PieSwatch {
  core::Rgba8 color;
  std::string label;            ///< drawn on the swatch ("1".."9")
  std::string tooltip;
  std::function<void()> action;
};

class PieMenu {
 public:
  /// Slice geometry in UI pixels: the ring between these radii is clickable.
  static constexpr float kInner = 34.0f, kOuter = 120.0f;
  /// Swatches sit on a circle of this radius outside the ring, this big [UI px].
  static constexpr float kSwatchRing = kOuter + 22.0f, kSwatchRadius = 13.0f;

  /// Opens at (x, y) [UI px] with `items` (the first slice is at the top, then clockwise) and
  /// `swatches` (the first at the top, then clockwise, between the slices' labels).
  void open(float x, float y, std::vector<PieItem> items, std::vector<PieSwatch> swatches = {});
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

  /// The slice under a point [UI px], or -1 (centre, outside, a swatch, none).
  int slice_at(float x, float y) const;
  /// The swatch under a point [UI px], or -1.
  int swatch_at(float x, float y) const;
  /// The centre of swatch k [UI px].
  std::pair<float, float> swatch_center(int k) const;

 private:
  void choose(int index);
  /// Draws the swatches; returns the one under the pointer (mx, my), or -1.
  int draw_swatches(ImDrawList* dl, float mx, float my) const;

  bool open_ = false;
  float cx_ = 0, cy_ = 0;
  std::vector<PieItem> items_;
  std::vector<PieSwatch> swatches_;
  int aimed_ = -1;     // the gamepad's choice while the pointer has not moved
  int panel_ = -1;     // item whose settings window is open
  float panel_x_ = 0, panel_y_ = 0;
  float opened_mouse_x_ = 0, opened_mouse_y_ = 0;
  int frames_open_ = 0;
};

}  // namespace flowsculpt::studio
