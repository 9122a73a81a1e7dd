#include "sph2d/scene.hpp"

#include "sph2d/params.hpp"

#include <cmath>
#include <string>

namespace flowsculpt::sph2d {

const char* solver_name(PressureSolver s) {
  switch (s) {
    case PressureSolver::kWcsph: return "wcsph";
    case PressureSolver::kDfsph: return "dfsph";
    case PressureSolver::kIisph: return "iisph";
  }
  return "?";
}

bool solver_from_name(std::string_view name, PressureSolver& out) {
  for (PressureSolver s : {PressureSolver::kWcsph, PressureSolver::kDfsph, PressureSolver::kIisph})
    if (name == solver_name(s)) {
      out = s;
      return true;
    }
  return false;
}

namespace {
bool finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }
bool inside_box(const Box2& outer, Vec2 p) {
  const float eps = 1e-6f * (outer.width() + outer.height());
  return p.x >= outer.lo.x - eps && p.x <= outer.hi.x + eps && p.y >= outer.lo.y - eps &&
         p.y <= outer.hi.y + eps;
}
core::Error err(const std::string& field, const std::string& what) {
  return core::Error{field + ": " + what};
}
}  // namespace

core::Status validate(const SceneDesc& s) {
  const Box2& c = s.container;
  if (!finite(c.lo) || !finite(c.hi) || !(c.hi.x > c.lo.x) || !(c.hi.y > c.lo.y))
    return err("container", "max must be greater than min on both axes");
  if (!std::isfinite(s.spacing) || s.spacing <= 0.0f)
    return err("spacing", "must be a positive length in metres");
  if (c.width() / s.spacing > 20000.0f || c.height() / s.spacing > 20000.0f)
    return err("spacing", "too small for the container (more than 20000 particles per axis)");
  if (c.width() < 4.0f * s.spacing || c.height() < 4.0f * s.spacing)
    return err("spacing", "too large: the container must be at least 4 spacings wide and high");
  const Physics& p = s.physics;
  if (!(p.rest_density > 0.0f) || !std::isfinite(p.rest_density))
    return err("physics.rest_density", "must be positive");
  // Viscosity and gravity are live parameters: their ranges are rows of shape_params().
  if (auto st = validate_live_physics(p); !st) return st;
  if (!(p.expected_speed >= 0.0f) || !std::isfinite(p.expected_speed))
    return err("physics.expected_speed", "must be >= 0");
  if (!(p.artificial_viscosity >= 0.0f) || !std::isfinite(p.artificial_viscosity))
    return err("physics.artificial_viscosity", "must be >= 0");
  if (s.blocks.empty() && s.polygons.empty()) return err("fluid", "the scene has no fluid");
  for (std::size_t i = 0; i < s.blocks.size(); ++i) {
    const Box2& b = s.blocks[i].box;
    const std::string f = "fluid[" + std::to_string(i) + "].box";
    if (!finite(b.lo) || !finite(b.hi) || !(b.hi.x > b.lo.x) || !(b.hi.y > b.lo.y))
      return err(f, "max must be greater than min on both axes");
    if (!inside_box(c, b.lo) || !inside_box(c, b.hi)) return err(f, "outside the container");
  }
  for (std::size_t i = 0; i < s.polygons.size(); ++i) {
    const std::string f = "fluid[" + std::to_string(i) + "].polygon";
    if (s.polygons[i].points.size() < 3) return err(f, "needs at least 3 points");
    for (Vec2 q : s.polygons[i].points)
      if (!finite(q) || !inside_box(c, q)) return err(f, "a point lies outside the container");
  }
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const std::string f = "obstacles[" + std::to_string(i) + "].polygon";
    if (s.obstacles[i].points.size() < 3) return err(f, "needs at least 3 points");
    for (Vec2 q : s.obstacles[i].points)
      if (!finite(q)) return err(f, "points must be finite");
  }
  if (s.max_particles > kMaxParticlesLimit)
    return err("max_particles", "must be at most " + std::to_string(kMaxParticlesLimit));
  if (s.stripes.enabled) {
    if (!(s.stripes.width > 0.0f) || !std::isfinite(s.stripes.width))
      return err("stripes.width", "must be positive");
    if (s.stripes.colors.empty()) return err("stripes.colors", "needs at least one colour");
  }
  return {};
}

}  // namespace flowsculpt::sph2d
