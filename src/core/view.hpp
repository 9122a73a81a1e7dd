#pragma once
/// How a 2D scene is looked at and written out: shared by scene files (io) and the renderer.
#include "core/math.hpp"

namespace flowsculpt::core {

/// A 2D camera and output format.
struct View2D {
  Vec2 center{0.5f, 0.5f};  ///< world point at the image centre [m]
  float width = 1.0f;       ///< world width shown across the image [m], > 0
  int pixels_w = 1280;      ///< output width [px], 16..8192
  int pixels_h = 720;       ///< output height [px], 16..8192
  Rgba8 background{246, 244, 240, 255};  ///< clean paper-like background
  float fps = 60.0f;        ///< output frames per simulated second, 1..240
  float splat_scale = 1.6f; ///< splat diameter as a multiple of the particle spacing, 0.5..6
};

}  // namespace flowsculpt::core
