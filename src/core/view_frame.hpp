#pragma once
/// A 2D view that frames a world box inside part of a framebuffer and that a person zooms and
/// pans (the studio's Shape view): the geometry only, so the picture and the pointer use one
/// mapping. Pixels are framebuffer pixels, y down; the world is metres, y up.
#include "core/math.hpp"
#include "core/view.hpp"

namespace flowsculpt::core {

/// A rectangle of framebuffer pixels: left, top, width, height (y down).
struct PixelRect {
  double x = 0, y = 0, w = 1, h = 1;
  bool operator==(const PixelRect&) const = default;
};

class FramedView2D {
 public:
  static constexpr double kMinZoom = 0.1, kMaxZoom = 64.0;
  /// The fraction of the area the framed box fills along its tighter side (the rest is a
  /// margin, so the walls show).
  static constexpr double kFill = 0.94;

  /// Frames `box` (its whole extent, aspect kept) and takes the zoom and pan back (Home).
  void frame(Box2 box);
  /// The part of the framebuffer the view may use (what menus do not cover); the zoom and the
  /// world point at the area's centre stay, so a framed box stays framed.
  void set_area(PixelRect area) { area_ = area; }
  const PixelRect& area() const { return area_; }

  /// Pixels per metre now: the framed scale times the zoom.
  double scale() const;
  double zoom() const { return zoom_; }
  /// The world point at the area's centre.
  Vec2 centre() const { return centre_; }
  /// The world point under framebuffer pixel (px, py), and back.
  Vec2 to_world(double px, double py) const;
  void to_pixels(Vec2 w, double& px, double& py) const;

  /// Zooms by `factor` (clamped to [kMinZoom, kMaxZoom] overall) keeping the world point
  /// under (px, py) under it.
  void zoom_about(double px, double py, double factor);
  /// Moves the picture by (dx, dy) pixels: the world follows the pointer.
  void pan(double dx, double dy);

  /// `v` with the centre and width that draw this view over a whole fb_w-wide framebuffer
  /// (the renderer's View2D maps its width across the whole framebuffer, its centre to the
  /// framebuffer's centre).
  View2D apply(View2D v, int fb_w, int fb_h) const;

 private:
  Box2 box_{{0, 0}, {1, 1}};
  PixelRect area_{};
  double zoom_ = 1.0;
  Vec2 centre_{0.5f, 0.5f};
};

}  // namespace flowsculpt::core
