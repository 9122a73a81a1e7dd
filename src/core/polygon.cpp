#include "core/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flowsculpt::core {

int winding_number(std::span<const Vec2> poly, Vec2 p) {
  int wn = 0;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    const float side = cross(b - a, p - a);
    if (a.y <= p.y) {
      if (b.y > p.y && side > 0) ++wn;
    } else if (b.y <= p.y && side < 0) {
      --wn;
    }
  }
  return wn;
}

Vec2 closest_on_boundary(std::span<const Vec2> poly, Vec2 p) {
  Vec2 best = poly.empty() ? p : poly[0];
  float best_d2 = std::numeric_limits<float>::infinity();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    const Vec2 e = b - a;
    const float len2 = dot(e, e);
    const float t = len2 > 0 ? std::clamp(dot(p - a, e) / len2, 0.0f, 1.0f) : 0.0f;
    const Vec2 q = a + e * t;
    const float d2 = dot(p - q, p - q);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = q;
    }
  }
  return best;
}

std::optional<Crossing> first_crossing(std::span<const Vec2> poly, Vec2 a, Vec2 b) {
  std::optional<Crossing> hit;
  const Vec2 d = b - a;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % n];
    const Vec2 e = q - p;
    const float denom = cross(d, e);
    if (denom == 0.0f) continue;  // parallel: a grazing path cannot pass through
    const float t = cross(p - a, e) / denom;
    const float u = cross(p - a, d) / denom;
    if (t < 0.0f || t > 1.0f || u < 0.0f || u > 1.0f) continue;
    if (!hit || t < hit->t) {
      Vec2 nrm{-e.y, e.x};
      const float len = length(nrm);
      nrm = nrm * (1.0f / len);
      if (dot(nrm, a - p) < 0) nrm = nrm * -1.0f;
      hit = Crossing{t, nrm};
    }
  }
  return hit;
}

Box2 bounds(std::span<const Vec2> poly) {
  Box2 b{poly[0], poly[0]};
  for (Vec2 p : poly) {
    b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y)};
    b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y)};
  }
  return b;
}

float signed_area(std::span<const Vec2> poly) {
  float a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) a += cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5f * a;
}

Vec2 area_centroid(std::span<const Vec2> poly) {
  double a = 0, cx = 0, cy = 0, mx = 0, my = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    const double c = double(p.x) * q.y - double(q.x) * p.y;
    a += c, cx += (double(p.x) + q.x) * c, cy += (double(p.y) + q.y) * c;
    mx += p.x, my += p.y;
  }
  if (std::abs(a) < 1e-12 * (1.0 + mx * mx + my * my)) {
    const double n = poly.empty() ? 1.0 : double(poly.size());
    return {float(mx / n), float(my / n)};
  }
  return {float(cx / (3.0 * a)), float(cy / (3.0 * a))};
}

}  // namespace flowsculpt::core
