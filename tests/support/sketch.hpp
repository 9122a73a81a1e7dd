#pragma once
/// 3D sketches and brush strokes for the sketch-engine tests.
#include <vector>

#include "core/math.hpp"
#include "sketch3d/brush.hpp"
#include "sketch3d/sketch.hpp"

namespace flowsculpt::test {

/// Engine parameters with the small volume {-1, 0, -1}..{1, 2, 1} [m], the rest at defaults.
sketch3d::EngineParams small_volume();

/// A sketch with `params` and `preset`; one that cannot be made fails the test.
sketch3d::Sketch make_sketch(const sketch3d::EngineParams& params = small_volume(),
                             const sketch3d::Preset& preset = {});

/// What `brush` emits for a straight stroke of two tip samples: a default sample (the origin at
/// t = 0), then one at `end` [m] at `t_end` [s].
std::vector<sketch3d::ParticleInit> straight_stroke(sketch3d::Brush& brush, double t_end,
                                                    core::Vec3 end);

}  // namespace flowsculpt::test
