#pragma once
/// Planar polygon geometry: winding-number containment, closest boundary point, and the first
/// crossing of a moving point's path, used for solid obstacles and (later) lassos.
#include <optional>
#include <span>
#include <vector>

#include "core/math.hpp"

namespace flowsculpt::core {

/// Winding number of the closed polygon `poly` around p (Sunday's crossing rule). Non-zero means
/// p is inside, for any orientation and for self-intersecting outlines.
int winding_number(std::span<const Vec2> poly, Vec2 p);
inline bool inside(std::span<const Vec2> poly, Vec2 p) { return winding_number(poly, p) != 0; }

/// Closest point on the boundary of the closed polygon to p.
Vec2 closest_on_boundary(std::span<const Vec2> poly, Vec2 p);

/// First crossing of the segment a->b with the polygon boundary, as the parameter t in [0,1]
/// along the segment and the unit normal of the crossed edge pointing back towards a.
struct Crossing {
  float t;
  Vec2 normal;
};
std::optional<Crossing> first_crossing(std::span<const Vec2> poly, Vec2 a, Vec2 b);

/// Bounding box of a polygon (must have at least one vertex).
Box2 bounds(std::span<const Vec2> poly);

/// Signed area (positive for counter-clockwise).
float signed_area(std::span<const Vec2> poly);

/// Centroid of the polygon's area (shoelace); the vertex mean for a degenerate polygon.
Vec2 area_centroid(std::span<const Vec2> poly);

}  // namespace flowsculpt::core
