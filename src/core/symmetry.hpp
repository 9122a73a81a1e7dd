#pragma once
/// Symmetric drawing: mirror planes and radial N-fold rotation, for the 3D brush
/// (sketch3d::Sketch) and the 2D control strokes (sph2d::ShapeEngine) alike. A "symmetry"
/// Command (core/command.hpp, docs/command-stream.md) sets it; an engine then adds, beside
/// what is drawn, one copy per map of symmetry_maps() other than the identity.
///
/// The maps are the products R^k · M_S, k = 0 … N − 1, S ⊆ the chosen mirror planes: M_S
/// reflects across each plane in S (the planes x = c.x, y = c.y, z = c.z through the centre
/// c), R rotates by 2π/N about the axis through c (Rodrigues' formula). Copies that coincide
/// (N = 2 about y with both mirrors x and z gives each map twice) are listed once. Not from a
/// seed: symmetric drawing as drawing programs offer it.
#include <cstdint>
#include <vector>

#include "core/math.hpp"

namespace flowsculpt::core {

struct Command;

/// Mirror planes as bits of Symmetry::mirror (and Command::mirror).
inline constexpr std::uint8_t kMirrorX = 1;  ///< the plane x = centre.x (x ↦ 2c.x − x)
inline constexpr std::uint8_t kMirrorY = 2;  ///< the plane y = centre.y
inline constexpr std::uint8_t kMirrorZ = 4;  ///< the plane z = centre.z (3D only)
inline constexpr std::uint8_t kMirrorAll = kMirrorX | kMirrorY | kMirrorZ;
/// The highest radial order accepted (24-fold: 15° apart).
inline constexpr int kMaxRadialOrder = 24;

/// What a "symmetry" Command sets. The default (no planes, order 1) draws once.
struct Symmetry {
  std::uint8_t mirror = 0;  ///< kMirror* bits
  int radial = 1;           ///< N of the N-fold rotation, 1 … kMaxRadialOrder (1: none)
  Vec3 centre{};            ///< the point every plane and the axis pass through [m]
  Vec3 axis{0, 1, 0};       ///< the rotation axis (any length > 0; 2D: always z)
  bool active() const { return mirror != 0 || radial > 1; }
  bool operator==(const Symmetry&) const = default;
};

/// The Symmetry a kSymmetry Command gives (value = N, pos = centre, dir = axis, mirror).
Symmetry symmetry_of(const Command& c);

/// One copy: p ↦ c + M (p − c), M orthogonal (row-major 3 × 3).
struct SymmetryMap {
  float m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 centre{};
  Vec3 point(Vec3 p) const;   ///< a position [m]
  Vec3 vector(Vec3 v) const;  ///< a direction or velocity
  Vec2 point(Vec2 p) const;   ///< a position in the z = 0 plane (2D)
};

/// Every copy, the identity first, each listed once; in 3D (radial about `axis`).
std::vector<SymmetryMap> symmetry_maps(const Symmetry& s);
/// The same in the plane: radial about the z axis through (c.x, c.y), mirrors x and y only
/// (kMirrorZ must not be set).
std::vector<SymmetryMap> symmetry_maps_2d(const Symmetry& s);

}  // namespace flowsculpt::core
