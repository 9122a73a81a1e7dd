#include "sph2d/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/polygon.hpp"

namespace flowsculpt::sph2d {

namespace {
std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}
}  // namespace

float front_x(const Solver& s, float link) {
  const std::uint32_t n = s.count();
  if (n == 0) return 0.0f;
  const auto x = s.x(), y = s.y();
  const float r = link * s.spacing(), r2 = r * r;
  core::UniformGrid g;
  const Box2 c = s.scene().container;
  g.configure(c, r);
  std::vector<std::uint32_t> keys;
  g.sort(x.data(), y.data(), n, keys);
  const auto order = g.order();
  std::vector<float> sx(n), sy(n);
  for (std::uint32_t k = 0; k < n; ++k) sx[k] = x[order[k]], sy[k] = y[order[k]];
  const int reach = 1;
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::uint32_t i = 0; i < n; ++i) {
    const int cx = g.cell_x(sx[i]), cy = g.cell_y(sy[i]);
    for (int dy = -reach; dy <= reach; ++dy) {
      const int row = std::clamp(cy + dy, 0, g.rows() - 1) * g.cols();
      const int c0 = std::max(0, cx - reach), c1 = std::min(g.cols() - 1, cx + reach);
      for (std::uint32_t j = g.cell_begin(row + c0); j < g.cell_begin(row + c1 + 1); ++j) {
        if (j <= i) continue;
        const float ddx = sx[i] - sx[j], ddy = sy[i] - sy[j];
        if (ddx * ddx + ddy * ddy < r2) {
          const std::uint32_t a = find(parent, i), b = find(parent, j);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    }
  }
  std::vector<std::uint32_t> size(n, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++size[find(parent, i)];
  const std::uint32_t biggest =
      std::uint32_t(std::max_element(size.begin(), size.end()) - size.begin());
  float front = -INFINITY;
  for (std::uint32_t i = 0; i < n; ++i)
    if (find(parent, i) == biggest) front = std::max(front, sx[i]);
  return front;
}

SceneDesc martin_moyce_scene(float a, int per_a) {
  SceneDesc s;
  s.name = "dambreak";
  s.container = {{0, 0}, {5 * a, 3 * a}};
  s.spacing = a / float(per_a);
  s.blocks.push_back({{{0, 0}, {a, 2 * a}}});
  return s;
}

FrontError martin_moyce_error(std::span<const float> t_sim, std::span<const float> z_sim,
                              float max_shift) {
  auto z_at = [&](float t) {
    if (t <= t_sim.front()) return z_sim.front();
    if (t >= t_sim.back()) return z_sim.back();
    const auto it = std::upper_bound(t_sim.begin(), t_sim.end(), t);
    const std::size_t k = std::size_t(it - t_sim.begin());
    const float a = (t - t_sim[k - 1]) / (t_sim[k] - t_sim[k - 1]);
    return z_sim[k - 1] + a * (z_sim[k] - z_sim[k - 1]);
  };
  FrontError best{INFINITY, 0};
  for (int step = 0; step <= 100; ++step) {
    const float shift = max_shift * float(step) / 100.0f;
    double sum = 0;
    for (int k = 0; k < 13; ++k) {
      // Shifting the simulation later by `shift`: Z_sim'(T) = Z_sim(T − shift).
      const float e = (z_at(MartinMoyce::T[k] - shift) - MartinMoyce::Z[k]) / MartinMoyce::Z[k];
      sum += double(e) * e;
    }
    const float rms = float(std::sqrt(sum / 13.0));
    if (rms < best.rms_relative) best = {rms, shift};
  }
  return best;
}

float mean_pressure_at(const Solver& s, float y, float x_lo, float x_hi) {
  const auto px = s.x(), py = s.y();
  double sum = 0;
  int count = 0;
  for (std::uint32_t i = 0; i < s.count(); ++i)
    if (std::abs(py[i] - y) <= 0.5f * s.spacing() && px[i] >= x_lo && px[i] <= x_hi) {
      sum += s.pressure(i);
      ++count;
    }
  return count ? float(sum / count) : 0.0f;
}

double kinetic_energy(const Solver& s) {
  const auto vx = s.vx(), vy = s.vy();
  double e = 0;
  for (std::uint32_t i = 0; i < s.count(); ++i) e += double(vx[i]) * vx[i] + double(vy[i]) * vy[i];
  return 0.5 * s.particle_mass() * e;
}

std::uint32_t count_escaped_or_invalid(const Solver& s) {
  const Box2 b = s.scene().container;
  const auto x = s.x(), y = s.y(), vx = s.vx(), vy = s.vy();
  std::uint32_t bad = 0;
  for (std::uint32_t i = 0; i < s.count(); ++i) {
    const bool finite =
        std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(vx[i]) && std::isfinite(vy[i]);
    if (!finite || !b.contains({x[i], y[i]})) ++bad;
  }
  return bad;
}

float fraction_inside(const Solver& s, std::span<const Vec2> outline, float dilation) {
  if (s.count() == 0) return 0.0f;
  std::uint32_t in = 0;
  for (std::uint32_t i = 0; i < s.count(); ++i) {
    const Vec2 p{s.x()[i], s.y()[i]};
    if (core::inside(outline, p) || core::length(core::closest_on_boundary(outline, p) - p) <= dilation)
      ++in;
  }
  return float(in) / float(s.count());
}

float raster_iou(const Solver& s, std::span<const Vec2> outline, float pixel) {
  const Box2 box = s.scene().container;
  const int w = std::max(1, int(std::ceil(box.width() / pixel)));
  const int h = std::max(1, int(std::ceil(box.height() / pixel)));
  std::vector<std::uint8_t> fluid(std::size_t(w) * h, 0);
  const float r = 0.75f * s.spacing(), r2 = r * r;
  const int reach = int(std::ceil(r / pixel));
  for (std::uint32_t i = 0; i < s.count(); ++i) {
    const float px = s.x()[i], py = s.y()[i];
    const int cx = int((px - box.lo.x) / pixel), cy = int((py - box.lo.y) / pixel);
    for (int y = std::max(0, cy - reach); y <= std::min(h - 1, cy + reach); ++y)
      for (int x = std::max(0, cx - reach); x <= std::min(w - 1, cx + reach); ++x) {
        const float dx = box.lo.x + (x + 0.5f) * pixel - px, dy = box.lo.y + (y + 0.5f) * pixel - py;
        if (dx * dx + dy * dy <= r2) fluid[std::size_t(y) * w + x] = 1;
      }
  }
  std::size_t inter = 0, uni = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool f = fluid[std::size_t(y) * w + x] != 0;
      const bool shape = core::inside(outline, {box.lo.x + (x + 0.5f) * pixel, box.lo.y + (y + 0.5f) * pixel});
      inter += f && shape;
      uni += f || shape;
    }
  return uni ? float(double(inter) / double(uni)) : 0.0f;
}

float largest_void_area(const Solver& s) {
  const Box2 box = s.scene().container;
  const float pixel = s.spacing();
  const int w = std::max(1, int(std::ceil(box.width() / pixel)));
  const int h = std::max(1, int(std::ceil(box.height() / pixel)));
  // 0 empty, 1 fluid, 2 empty and reached from the border.
  std::vector<std::uint8_t> px(std::size_t(w) * h, 0);
  const float r2 = pixel * pixel;
  for (std::uint32_t i = 0; i < s.count(); ++i) {
    const float x0 = s.x()[i], y0 = s.y()[i];
    const int cx = int((x0 - box.lo.x) / pixel), cy = int((y0 - box.lo.y) / pixel);
    for (int y = std::max(0, cy - 1); y <= std::min(h - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(w - 1, cx + 1); ++x) {
        const float dx = box.lo.x + (x + 0.5f) * pixel - x0, dy = box.lo.y + (y + 0.5f) * pixel - y0;
        if (dx * dx + dy * dy <= r2) px[std::size_t(y) * w + x] = 1;
      }
  }
  std::vector<std::size_t> stack;
  auto flood = [&](std::size_t start, std::uint8_t mark) {
    std::size_t area = 0;
    px[start] = mark;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      ++area;
      const int x = int(k % std::size_t(w)), y = int(k / std::size_t(w));
      const std::size_t nb[4] = {x > 0 ? k - 1 : k, x + 1 < w ? k + 1 : k,
                                 y > 0 ? k - std::size_t(w) : k, y + 1 < h ? k + std::size_t(w) : k};
      for (std::size_t q : nb)
        if (px[q] == 0) px[q] = mark, stack.push_back(q);
    }
    return area;
  };
  for (int x = 0; x < w; ++x) {
    if (px[std::size_t(x)] == 0) flood(std::size_t(x), 2);
    if (px[std::size_t(h - 1) * w + x] == 0) flood(std::size_t(h - 1) * w + x, 2);
  }
  for (int y = 0; y < h; ++y) {
    if (px[std::size_t(y) * w] == 0) flood(std::size_t(y) * w, 2);
    if (px[std::size_t(y) * w + w - 1] == 0) flood(std::size_t(y) * w + w - 1, 2);
  }
  std::size_t largest = 0;
  for (std::size_t k = 0; k < px.size(); ++k)
    if (px[k] == 0) largest = std::max(largest, flood(k, 3));
  return float(largest) * pixel * pixel;
}

Compression compression(const Solver& s) {
  const float rho0 = s.physics().rest_density;
  double largest = 0.0, sum = 0.0;
  for (float rho : s.density()) {
    const double c = std::max(0.0, double(rho - rho0) / rho0);
    largest = std::max(largest, c);
    sum += c;
  }
  return {float(largest), s.count() ? float(sum / s.count()) : 0.0f};
}

std::vector<bool> interior_particles(const Solver& s) {
  const std::uint32_t n = s.count(), nb = std::uint32_t(s.boundary_x().size());
  std::vector<bool> interior(n, false);
  if (n == 0) return interior;
  // All points (fluid first, then boundary) on a grid of the kernel support.
  std::vector<float> px(n + nb), py(n + nb);
  for (std::uint32_t i = 0; i < n; ++i) px[i] = s.x()[i], py[i] = s.y()[i];
  for (std::uint32_t b = 0; b < nb; ++b) px[n + b] = s.boundary_x()[b], py[n + b] = s.boundary_y()[b];
  const float r = s.kernel().support(), r2 = r * r;
  const Box2 c = s.scene().container;
  core::UniformGrid g;
  g.configure({{c.lo.x - 2 * r, c.lo.y - 2 * r}, {c.hi.x + 2 * r, c.hi.y + 2 * r}}, r);
  std::vector<std::uint32_t> keys;
  g.sort(px.data(), py.data(), n + nb, keys);
  const auto order = g.order();
  auto visit = [&](std::uint32_t i, auto&& f) {  // f(point k in original numbering)
    const int cx = g.cell_x(px[i]), cy = g.cell_y(py[i]);
    for (int dy = -1; dy <= 1; ++dy) {
      const int row = (cy + dy) * g.cols();
      for (std::uint32_t k = g.cell_begin(row + cx - 1); k < g.cell_begin(row + cx + 2); ++k) {
        const std::uint32_t j = order[k];
        const float ddx = px[i] - px[j], ddy = py[i] - py[j];
        if (ddx * ddx + ddy * ddy < r2) f(j);
      }
    }
  };
  std::vector<std::uint32_t> count(n, 0);
  for (std::uint32_t i = 0; i < n; ++i) visit(i, [&](std::uint32_t) { ++count[i]; });
  std::vector<std::uint32_t> sorted = count;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const float full = 0.8f * float(sorted[n / 2]);
  std::vector<bool> surface(n);
  for (std::uint32_t i = 0; i < n; ++i) surface[i] = float(count[i]) < full;
  for (std::uint32_t i = 0; i < n; ++i) {
    bool near_surface = surface[i];
    visit(i, [&](std::uint32_t j) { near_surface = near_surface || (j < n && surface[j]); });
    interior[i] = !near_surface;
  }
  return interior;
}

InteriorDensity interior_density(const Solver& s) {
  const std::vector<bool> interior = interior_particles(s);
  const float rho0 = s.physics().rest_density;
  double sum = 0.0;
  std::uint32_t count = 0;
  for (std::uint32_t i = 0; i < s.count(); ++i)
    if (interior[i]) sum += double(s.density()[i] - rho0) / rho0, ++count;
  return {count ? float(sum / count) : 0.0f, count};
}

}  // namespace flowsculpt::sph2d
