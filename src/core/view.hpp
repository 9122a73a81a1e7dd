#pragma once
/// How a scene is looked at and written out: shared by scene files (io) and the renderers.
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

  bool operator==(const View2D&) const = default;
};

/// A 3D orbit camera and output format (the sketch scenes of seed 001; render::OrbitCamera
/// and render::BillboardStyle are built from it).
struct View3D {
  Vec3 target{0.0f, 1.0f, 0.0f};  ///< point the camera orbits and looks at [m]
  float yaw_deg = 0.0f;           ///< orbit angle about +y; 0: the eye on +z looking down −z
  float pitch_deg = 15.0f;        ///< elevation of the eye, −89..89
  float distance = 2.5f;          ///< eye to target [m], > 0
  float fov_deg = 50.0f;          ///< vertical field of view, 5..150
  float orbit_deg_per_s = 0.0f;   ///< turntable: yaw change per simulated second, −360..360
  int pixels_w = 960;             ///< output width [px], 16..8192
  int pixels_h = 960;             ///< output height [px], 16..8192
  float fps = 30.0f;              ///< output frames per simulated second, 1..240
  Rgba8 background{192, 192, 192, 255};  ///< [seed001 §4.6]: light gray (dark gray when paused)
  float diameter = 0.01f;         ///< billboard diameter [m], > 0
  float exposure = 0.5f;          ///< tone-mapping exposure of the additive sum, > 0
  bool paint = false;             ///< composite as paint (pigment mean) instead of additive light

  bool operator==(const View3D&) const = default;
};

}  // namespace flowsculpt::core
