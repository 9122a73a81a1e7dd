#include "core/symmetry.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "core/command.hpp"

namespace flowsculpt::core {
namespace {

using Mat = std::array<double, 9>;

Mat mul(const Mat& a, const Mat& b) {
  Mat r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return r;
}

/// cos and sin of 2πk/N with the quarter turns exact (cos 90° is 0, not 6e-17), so a 2- or
/// 4-fold copy of a point on the grid lands on the grid.
void turn(int k, int n, double& c, double& s) {
  if ((4 * k) % n == 0) {
    constexpr double kC[4] = {1, 0, -1, 0}, kS[4] = {0, 1, 0, -1};
    c = kC[(4 * k / n) % 4], s = kS[(4 * k / n) % 4];
    return;
  }
  const double a = 2.0 * std::numbers::pi * double(k) / double(n);
  c = std::cos(a), s = std::sin(a);
}

/// Rotation by 2πk/N about the unit axis u (Rodrigues: R = cI + s[u]× + (1 − c)uuᵀ).
Mat rotation(Vec3 axis, int k, int n) {
  const double len =
      std::sqrt(double(axis.x) * axis.x + double(axis.y) * axis.y + double(axis.z) * axis.z);
  const double x = axis.x / len, y = axis.y / len, z = axis.z / len;
  double c = 1, s = 0;
  turn(k, n, c, s);
  const double t = 1 - c;
  // clang-format off
  return {c + t * x * x,     t * x * y - s * z, t * x * z + s * y,
          t * x * y + s * z, c + t * y * y,     t * y * z - s * x,
          t * x * z - s * y, t * y * z + s * x, c + t * z * z};
  // clang-format on
}

std::vector<SymmetryMap> maps(const Symmetry& s, Vec3 axis) {
  std::vector<SymmetryMap> out;
  const int n = s.radial < 1 ? 1 : s.radial;
  for (int k = 0; k < n; ++k) {
    const Mat r = rotation(axis, k, n);
    for (std::uint8_t planes = 0; planes <= kMirrorAll; ++planes) {
      if ((planes & s.mirror) != planes) continue;
      const Mat m = {planes & kMirrorX ? -1.0 : 1.0, 0, 0, 0,
                     planes & kMirrorY ? -1.0 : 1.0, 0, 0, 0,
                     planes & kMirrorZ ? -1.0 : 1.0};
      const Mat rm = mul(r, m);
      SymmetryMap map;
      map.centre = s.centre;
      for (int i = 0; i < 9; ++i) map.m[i] = float(rm[i]);
      bool seen = false;
      for (const SymmetryMap& o : out) {
        bool same = true;
        for (int i = 0; i < 9; ++i) same = same && std::fabs(o.m[i] - map.m[i]) < 1e-5f;
        seen = seen || same;
      }
      if (!seen) out.push_back(map);
    }
  }
  return out;
}

}  // namespace

Symmetry symmetry_of(const Command& c) {
  Symmetry s;
  s.mirror = c.mirror;
  s.radial = int(c.value);
  s.centre = c.position;
  s.axis = c.direction;
  return s;
}

Vec3 SymmetryMap::vector(Vec3 v) const {
  return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
          m[6] * v.x + m[7] * v.y + m[8] * v.z};
}

Vec3 SymmetryMap::point(Vec3 p) const { return centre + vector(p - centre); }

Vec2 SymmetryMap::point(Vec2 p) const {
  const Vec3 q = point(Vec3{p.x, p.y, centre.z});
  return {q.x, q.y};
}

std::vector<SymmetryMap> symmetry_maps(const Symmetry& s) { return maps(s, s.axis); }

std::vector<SymmetryMap> symmetry_maps_2d(const Symmetry& s) {
  Symmetry flat = s;
  flat.mirror = std::uint8_t(s.mirror & (kMirrorX | kMirrorY));
  return maps(flat, Vec3{0, 0, 1});
}

}  // namespace flowsculpt::core
