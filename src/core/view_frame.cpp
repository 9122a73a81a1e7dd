#include "core/view_frame.hpp"

#include <algorithm>

namespace flowsculpt::core {

void FramedView2D::frame(Box2 box) {
  box_ = box;
  zoom_ = 1.0;
  centre_ = {0.5f * (box.lo.x + box.hi.x), 0.5f * (box.lo.y + box.hi.y)};
}

double FramedView2D::scale() const {
  const double bw = std::max(1e-6, double(box_.width())), bh = std::max(1e-6, double(box_.height()));
  return kFill * std::min(area_.w / bw, area_.h / bh) * zoom_;
}

Vec2 FramedView2D::to_world(double px, double py) const {
  const double s = scale();
  return {float(centre_.x + (px - (area_.x + 0.5 * area_.w)) / s),
          float(centre_.y - (py - (area_.y + 0.5 * area_.h)) / s)};
}

void FramedView2D::to_pixels(Vec2 w, double& px, double& py) const {
  const double s = scale();
  px = area_.x + 0.5 * area_.w + (w.x - centre_.x) * s;
  py = area_.y + 0.5 * area_.h - (w.y - centre_.y) * s;
}

void FramedView2D::zoom_about(double px, double py, double factor) {
  const Vec2 held = to_world(px, py);
  zoom_ = std::clamp(zoom_ * factor, kMinZoom, kMaxZoom);
  // Move the centre so that `held` is under (px, py) again.
  const Vec2 now = to_world(px, py);
  centre_ = {centre_.x + (held.x - now.x), centre_.y + (held.y - now.y)};
}

void FramedView2D::pan(double dx, double dy) {
  const double s = scale();
  centre_ = {float(centre_.x - dx / s), float(centre_.y + dy / s)};
}

View2D FramedView2D::apply(View2D v, int fb_w, int fb_h) const {
  v.center = to_world(0.5 * fb_w, 0.5 * fb_h);
  v.width = float(fb_w / scale());
  return v;
}

}  // namespace flowsculpt::core
