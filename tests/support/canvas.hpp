#pragma once
/// 2D scenes for the shape-engine tests: a 1 m square without gravity holding blocks of fluid.
#include <vector>

#include "core/math.hpp"
#include "sph2d/scene.hpp"

namespace flowsculpt::test {

/// A 1 m x 1 m container without gravity with fluid `blocks` at spacing `dx` [m]; the rest of
/// the physics at its defaults.
sph2d::SceneDesc weightless_box(const std::vector<core::Box2>& blocks, float dx);

/// The drawing canvas seen from above: weightless_box with viscosity 1e-4 and DFSPH.
sph2d::SceneDesc weightless_canvas(const std::vector<core::Box2>& blocks, float dx);

}  // namespace flowsculpt::test
