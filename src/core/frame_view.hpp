#pragma once
/// Read-only views of engine state for renderers and exporters (like ImDrawData: one
/// backend-agnostic view, several consumers). Views borrow the engine's arrays; they are valid
/// until the engine's next step.
#include <cstdint>
#include <span>
#include <vector>

#include "core/math.hpp"

namespace flowsculpt::core {

/// 2D particles as structure of arrays.
struct ParticleView2D {
  std::uint32_t count = 0;
  const float* x = nullptr;             ///< positions [m]
  const float* y = nullptr;
  const std::uint32_t* rgba = nullptr;  ///< packed Rgba8 per particle
  float spacing = 0.01f;                ///< particle spacing [m]: sets the splat size
};

/// Static solids drawn under the fluid.
struct SolidsView2D {
  Box2 container;                              ///< the container's inner box [m]
  std::span<const std::vector<Vec2>> polygons;  ///< obstacle outlines [m]
};

}  // namespace flowsculpt::core
