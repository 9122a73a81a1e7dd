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
  const float* vx = nullptr;            ///< velocities [m/s] (the water look's foam and
  const float* vy = nullptr;            ///< spray); nullptr: at rest
};

/// 3D particles as structure of arrays (the seed 001 sketch engine; sketch3d::Particles lends
/// its arrays). Only particles whose flags have a bit of `active_mask` set are drawn.
struct ParticleView3D {
  std::uint32_t count = 0;
  const float* x = nullptr;             ///< positions [m], world +y up
  const float* y = nullptr;
  const float* z = nullptr;
  const std::uint32_t* rgba = nullptr;  ///< packed Rgba8 per particle, straight alpha
  const std::uint8_t* flags = nullptr;  ///< per-particle flag bits; nullptr: all are active
  std::uint8_t active_mask = 1;         ///< bits meaning "active" (sketch3d::kActive = 1)
};

/// Static solids drawn under the fluid.
struct SolidsView2D {
  Box2 container;                              ///< the container's inner box [m]
  std::span<const std::vector<Vec2>> polygons;  ///< obstacle outlines [m]
};

}  // namespace flowsculpt::core
