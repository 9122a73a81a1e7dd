#pragma once
/// How a scene is looked at and written out: shared by scene files (io) and the renderers.
#include <string_view>

#include "core/math.hpp"

namespace flowsculpt::core {

/// How the 2D liquid is drawn (docs/rendering.md). The scene file's `view.look`, `flowsculpt
/// render --look` and the studio's Shape panel name them.
enum class Look2D {
  kStripes,  ///< the particles as round splats in their own colours ([seed000 §5]'s stripes)
  kDye,      ///< the particle colours carried and smoothly blended, a smooth surface, no dots
  kWater,    ///< a screen-space water surface ([seed000 §6]'s missing realistic appearance):
             ///< refraction, highlights, absorption, foam
};

/// The names of the looks, in enum order: "stripes", "dye", "water".
inline constexpr std::string_view kLook2DNames[] = {"stripes", "dye", "water"};
/// The list for messages: "stripes, dye or water".
inline constexpr const char* kLook2DList = "stripes, dye or water";
/// The name of a look.
constexpr std::string_view look_name(Look2D look) { return kLook2DNames[int(look)]; }
/// The look named `name` into `out`; false (and `out` unchanged) for an unknown name.
constexpr bool look_from_name(std::string_view name, Look2D& out) {
  for (int k = 0; k < 3; ++k) {
    if (kLook2DNames[k] == name) {
      out = Look2D(k);
      return true;
    }
  }
  return false;
}

/// A 2D camera and output format.
struct View2D {
  Vec2 center{0.5f, 0.5f};  ///< world point at the image centre [m]
  float width = 1.0f;       ///< world width shown across the image [m], > 0
  int pixels_w = 1280;      ///< output width [px], 16..8192
  int pixels_h = 720;       ///< output height [px], 16..8192
  Rgba8 background{246, 244, 240, 255};  ///< clean paper-like background
  float fps = 60.0f;        ///< output frames per simulated second, 1..240
  float splat_scale = 1.6f; ///< splat diameter as a multiple of the particle spacing, 0.5..6
  Look2D look = Look2D::kStripes;  ///< how the liquid is drawn (docs/rendering.md)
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
};

}  // namespace flowsculpt::core
