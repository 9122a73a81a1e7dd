#include "support/canvas.hpp"

namespace flowsculpt::test {

sph2d::SceneDesc weightless_box(const std::vector<core::Box2>& blocks, float dx) {
  sph2d::SceneDesc s;
  s.container = {{0, 0}, {1, 1}};
  s.spacing = dx;
  s.physics.gravity = {0, 0};
  for (const core::Box2& b : blocks) s.blocks.push_back({b});
  return s;
}

sph2d::SceneDesc weightless_canvas(const std::vector<core::Box2>& blocks, float dx) {
  sph2d::SceneDesc s = weightless_box(blocks, dx);
  s.physics.viscosity = 1e-4f;
  s.physics.solver = sph2d::PressureSolver::kDfsph;
  return s;
}

}  // namespace flowsculpt::test
