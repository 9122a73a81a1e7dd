#include "sph2d/shape_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/polygon.hpp"

namespace flowsculpt::sph2d {

std::size_t Raster::count() const {
  return std::size_t(std::count(on.begin(), on.end(), std::uint8_t(1)));
}

Raster liquid_raster(const Solver& s, float pixel, float splat) {
  const Box2 box = s.scene().container;
  Raster r;
  r.pixel = pixel, r.origin = box.lo;
  r.w = std::max(1, int(std::ceil(box.width() / pixel)));
  r.h = std::max(1, int(std::ceil(box.height() / pixel)));
  r.on.assign(std::size_t(r.w) * r.h, 0);
  const float r2 = splat * splat;
  const int reach = int(std::ceil(splat / pixel));
  for (std::uint32_t i = 0; i < s.count(); ++i) {
    const float px = s.x()[i], py = s.y()[i];
    const int cx = int((px - box.lo.x) / pixel), cy = int((py - box.lo.y) / pixel);
    for (int y = std::max(0, cy - reach); y <= std::min(r.h - 1, cy + reach); ++y)
      for (int x = std::max(0, cx - reach); x <= std::min(r.w - 1, cx + reach); ++x) {
        const Vec2 c = r.centre(x, y);
        if ((c.x - px) * (c.x - px) + (c.y - py) * (c.y - py) <= r2) r.on[std::size_t(y) * r.w + x] = 1;
      }
  }
  return r;
}

Raster outline_raster(std::span<const Vec2> outline, const Raster& like) {
  Raster r = like;
  for (int y = 0; y < r.h; ++y)
    for (int x = 0; x < r.w; ++x) r.on[std::size_t(y) * r.w + x] = core::inside(outline, r.centre(x, y));
  return r;
}

Raster outline_raster(std::span<const std::vector<Vec2>> outlines, const Raster& like) {
  Raster r = like;
  for (int y = 0; y < r.h; ++y)
    for (int x = 0; x < r.w; ++x) {
      bool on = false;
      for (const auto& o : outlines) on ^= core::inside(o, r.centre(x, y));
      r.on[std::size_t(y) * r.w + x] = on;
    }
  return r;
}

namespace {

/// The off pixels of `r` that no 4-connected path of off pixels links to the raster's edge.
std::vector<std::uint8_t> enclosed(const Raster& r) {
  std::vector<std::uint8_t> reach(r.on.size(), 0);
  std::vector<std::pair<int, int>> stack;
  auto push = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= r.w || y >= r.h) return;
    const std::size_t k = std::size_t(y) * r.w + x;
    if (r.on[k] || reach[k]) return;
    reach[k] = 1;
    stack.emplace_back(x, y);
  };
  for (int x = 0; x < r.w; ++x) push(x, 0), push(x, r.h - 1);
  for (int y = 0; y < r.h; ++y) push(0, y), push(r.w - 1, y);
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    push(x - 1, y), push(x + 1, y), push(x, y - 1), push(x, y + 1);
  }
  for (std::size_t k = 0; k < reach.size(); ++k) reach[k] = !r.on[k] && !reach[k];
  return reach;
}

/// Centres of the pixels that are on with a 4-neighbour off (or at the raster's edge).
std::vector<Vec2> boundary(const Raster& r) {
  std::vector<Vec2> b;
  for (int y = 0; y < r.h; ++y)
    for (int x = 0; x < r.w; ++x)
      if (r.at(x, y) && (!r.at(x - 1, y) || !r.at(x + 1, y) || !r.at(x, y - 1) || !r.at(x, y + 1)))
        b.push_back(r.centre(x, y));
  return b;
}

/// For each point of `from`, the distance to the nearest point of `to` (a uniform bucket grid).
void nearest(const std::vector<Vec2>& from, const std::vector<Vec2>& to, float cell,
             std::vector<float>& out) {
  if (to.empty()) return;
  Box2 box{to[0], to[0]};
  for (const Vec2 p : to)
    box.lo = {std::min(box.lo.x, p.x), std::min(box.lo.y, p.y)}, box.hi = {std::max(box.hi.x, p.x), std::max(box.hi.y, p.y)};
  const int cols = int((box.hi.x - box.lo.x) / cell) + 1, rows = int((box.hi.y - box.lo.y) / cell) + 1;
  std::vector<std::vector<std::uint32_t>> bucket(std::size_t(cols) * rows);
  auto cx = [&](float x) { return std::clamp(int((x - box.lo.x) / cell), 0, cols - 1); };
  auto cy = [&](float y) { return std::clamp(int((y - box.lo.y) / cell), 0, rows - 1); };
  for (std::uint32_t k = 0; k < to.size(); ++k) bucket[std::size_t(cy(to[k].y)) * cols + cx(to[k].x)].push_back(k);
  for (const Vec2 p : from) {
    // Grow the searched ring until a candidate is found and the ring is beyond the best.
    float best2 = INFINITY;
    const int x0 = cx(p.x), y0 = cy(p.y);
    for (int ring = 0; ring < std::max(cols, rows); ++ring) {
      for (int y = y0 - ring; y <= y0 + ring; ++y)
        for (int x = x0 - ring; x <= x0 + ring; ++x) {
          if (std::max(std::abs(x - x0), std::abs(y - y0)) != ring) continue;
          if (x < 0 || y < 0 || x >= cols || y >= rows) continue;
          for (const std::uint32_t k : bucket[std::size_t(y) * cols + x]) {
            const float dx = to[k].x - p.x, dy = to[k].y - p.y;
            best2 = std::min(best2, dx * dx + dy * dy);
          }
        }
      if (best2 < INFINITY && std::sqrt(best2) <= ring * cell) break;
    }
    out.push_back(std::sqrt(best2));
  }
}

/// top[x]: the highest on-pixel's row of column x, −1 for an empty column.
std::vector<int> tops(const Raster& r) {
  std::vector<int> t(std::size_t(r.w), -1);
  for (int x = 0; x < r.w; ++x)
    for (int y = r.h - 1; y >= 0; --y)
      if (r.at(x, y)) {
        t[std::size_t(x)] = y;
        break;
      }
  return t;
}

/// The dip of the upper edge at column x: min(highest top left of x, highest top right) − top(x).
int dip(const std::vector<int>& top, int x) {
  int left = -1, right = -1;
  for (int k = 0; k < x; ++k) left = std::max(left, top[std::size_t(k)]);
  for (int k = x + 1; k < int(top.size()); ++k) right = std::max(right, top[std::size_t(k)]);
  if (left < 0 || right < 0) return 0;
  const int own = top[std::size_t(x)] < 0 ? 0 : top[std::size_t(x)];
  return std::max(0, std::min(left, right) - own);
}

int lowest(const Raster& r) {
  for (int y = 0; y < r.h; ++y)
    for (int x = 0; x < r.w; ++x)
      if (r.at(x, y)) return y;
  return -1;
}

}  // namespace

ShapeMetrics shape_metrics(const Raster& liquid, const Raster& target) {
  ShapeMetrics m;
  std::size_t both = 0, either = 0, n_liquid = 0;
  double sx = 0, sy = 0;
  int x_lo = target.w, x_hi = -1, y_lo = target.h, y_hi = -1;
  for (int y = 0; y < liquid.h; ++y)
    for (int x = 0; x < liquid.w; ++x) {
      const bool l = liquid.at(x, y), t = target.at(x, y);
      both += l && t, either += l || t, n_liquid += l;
      if (l) sx += x, sy += y;
      if (t) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x), y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
  const float px = liquid.pixel;
  m.area = float(n_liquid) * px * px;
  if (n_liquid == 0 || x_hi < 0) return m;
  m.inside = float(double(both) / double(n_liquid));
  m.iou = float(double(both) / double(either));
  const float width = float(x_hi - x_lo + 1) * px, height = float(y_hi - y_lo + 1) * px;

  // Outline to outline, both ways.
  const std::vector<Vec2> lb = boundary(liquid), tb = boundary(target);
  std::vector<float> d;
  nearest(lb, tb, 8 * px, d);
  nearest(tb, lb, 8 * px, d);
  if (!d.empty()) {
    std::sort(d.begin(), d.end());
    double sum = 0;
    for (const float v : d) sum += v;
    m.outline_mean = float(sum / d.size()) / width;
    m.outline_p95 = d[std::min(d.size() - 1, d.size() * 95 / 100)] / width;
    m.outline_max = d.back() / width;
  }

  // Notch: the target's deepest dip of the upper edge, and the liquid's at the same column.
  const std::vector<int> tt = tops(target), lt = tops(liquid);
  int best = 0, at = -1;
  for (int x = x_lo; x <= x_hi; ++x)
    if (const int dd = dip(tt, x); dd > best) best = dd, at = x;
  // A dip of a pixel or two is the raster's, not the shape's.
  if (at >= 0 && float(best) * px > 0.02f * height) m.notch = float(dip(lt, at)) / float(best);

  m.tip_error = float(std::abs(lowest(liquid) - lowest(target))) * px / height;

  // Best-fit disc: the liquid's area about its centroid.
  const float cx = float(sx / n_liquid), cy = float(sy / n_liquid);
  const float r = std::sqrt(float(n_liquid) / 3.14159265f), r2 = r * r;
  std::size_t d_both = 0, d_either = 0;
  for (int y = 0; y < liquid.h; ++y)
    for (int x = 0; x < liquid.w; ++x) {
      const bool l = liquid.at(x, y);
      const bool disc = (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r2;
      d_both += l && disc, d_either += l || disc;
    }
  m.disc_iou = d_either ? float(double(d_both) / double(d_either)) : 0.0f;

  const std::vector<std::uint8_t> hole = enclosed(target);
  std::size_t holes = 0, empty = 0;
  for (std::size_t k = 0; k < hole.size(); ++k) holes += hole[k], empty += hole[k] && !liquid.on[k];
  if (holes > 0) m.hole_empty = float(double(empty) / double(holes));
  return m;
}

ShapeMetrics shape_metrics(const Solver& s, std::span<const Vec2> target, float pixel, float splat) {
  const Raster liquid = liquid_raster(s, pixel, splat);
  return shape_metrics(liquid, outline_raster(target, liquid));
}

ShapeMetrics shape_metrics(const Solver& s, std::span<const std::vector<Vec2>> target, float pixel,
                           float splat) {
  const Raster liquid = liquid_raster(s, pixel, splat);
  return shape_metrics(liquid, outline_raster(target, liquid));
}

}  // namespace flowsculpt::sph2d
