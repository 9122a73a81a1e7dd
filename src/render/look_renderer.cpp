#include "render/look_renderer.hpp"

namespace flowsculpt::render {

core::Status LookRenderer2D::init() {
  if (auto st = splats_.init(); !st) return st;
  return water_.init();
}

core::Status LookRenderer2D::draw(const core::ParticleView2D& particles,
                                  const core::SolidsView2D& solids, const core::View2D& view,
                                  int fb_width, int fb_height) {
  if (view.look == core::Look2D::kStripes) {
    splats_.draw(particles, solids, view, fb_width, fb_height);
    return {};
  }
  splats_.draw(core::ParticleView2D{}, solids, view, fb_width, fb_height);  // background, solids
  const core::Status st = water_.draw(particles, splats_.solid_triangles(solids, view), view,
                                      view.look, fb_width, fb_height);
  if (!st) {
    splats_.draw(particles, solids, view, fb_width, fb_height);
    return st;
  }
  splats_.draw_solids(solids, view, fb_width, fb_height);  // over the liquid's edge along them
  return {};
}

}  // namespace flowsculpt::render
