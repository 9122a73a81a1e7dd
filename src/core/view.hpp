#pragma once
/// How a scene is looked at and written out: shared by scene files (io) and the renderers.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/math.hpp"

namespace flowsculpt::core {

/// What a frame shows behind everything besides a plain colour: behind a 2D scene's solids and
/// liquid (View2D) and behind a 3D sketch's floor and particles (View3D) (docs/scene-format.md,
/// "background"; docs/rendering.md, "Alpha and backgrounds"). The colour itself stays the
/// view's `background`: the gradient's top colour, and the colour under an image's transparent
/// parts (and what a program that cannot show the image falls back to).
struct Backdrop {
  enum class Kind : std::uint8_t {
    kColor,     ///< the view's `background` alone
    kGradient,  ///< vertical: the view's `background` at the top row, `bottom` at the bottom row
    kImage,     ///< the image file `image`, scaled to cover the frame (centred, cropped)
  };
  Kind kind = Kind::kColor;
  Rgba8 bottom{0, 0, 0, 255};  ///< kGradient: the bottom row's colour (sRGB, straight alpha)
  /// kImage: the PNG or JPEG file as written in the scene (relative to the scene file's folder,
  /// or absolute); the renderer is handed its pixels, never the name.
  std::string image;
  bool operator==(const Backdrop&) const = default;
};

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
  /// Clean paper-like background (sRGB, straight alpha; alpha 0 is a transparent frame, as
  /// `render --alpha` asks).
  Rgba8 background{246, 244, 240, 255};
  Backdrop backdrop;        ///< a gradient or an image instead of the plain colour
  float fps = 60.0f;        ///< output frames per simulated second, 1..240
  float splat_scale = 1.6f; ///< splat diameter as a multiple of the particle spacing, 0.5..6
  Look2D look = Look2D::kStripes;  ///< how the liquid is drawn (docs/rendering.md)

  bool operator==(const View2D&) const = default;
};

/// How a 3D sketch's particles are drawn (docs/rendering.md, "3D styles").
enum class SketchStyle : std::uint8_t {
  kGlow,   ///< [seed001 §4.7]: additive light, order independent, no occlusion
  kPaint,  ///< weighted mean pigment covering the background, no occlusion
  kLit,    ///< shaded sphere impostors with a depth buffer: near strokes hide far ones
};

/// "glow", "paint" or "lit": a style's name in scene files, on the command line and in the
/// studio.
constexpr const char* style_name(SketchStyle s) {
  return s == SketchStyle::kPaint ? "paint" : s == SketchStyle::kLit ? "lit" : "glow";
}

/// The style called `name` (one of style_name()'s); false, and `out` unchanged, for any other.
constexpr bool style_from_name(std::string_view name, SketchStyle& out) {
  for (const SketchStyle s : {SketchStyle::kGlow, SketchStyle::kPaint, SketchStyle::kLit}) {
    if (name == style_name(s)) {
      out = s;
      return true;
    }
  }
  return false;
}

/// Depth fog of a 3D view: a particle or floor point at view depth d [m] is
/// a = 1 − exp(−density·max(0, d − (distance + start))) of the way into the fog (glow: its
/// light is dimmed by 1 − a; paint and lit: its colour is mixed toward the fog colour).
struct Fog3D {
  float density = 0.0f;       ///< [1/m], 0..100; 0: no fog
  float start = -1.0f;        ///< where it begins, relative to the target's depth [m], −1e4..1e4
  bool has_color = false;     ///< false: the fog is the background colour (as drawn)
  Rgba8 color{0, 0, 0, 255};  ///< sRGB fog colour when has_color (alpha ignored)

  bool operator==(const Fog3D&) const = default;
};

/// A floor under a 3D sketch, at the bottom of its volume: anti-aliased grid lines fading with
/// distance and a soft contact shadow of the particles.
struct Ground3D {
  bool on = false;        ///< draw the floor at all
  bool grid = true;       ///< grid lines (else only the shadow)
  float spacing = 0.25f;  ///< grid cell [m], (0, 1e3]
  float shadow = 0.6f;    ///< darkness of the contact shadow, 0..1 (0: none)

  bool operator==(const Ground3D&) const = default;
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
  Backdrop backdrop;                     ///< a gradient or an image instead of the plain colour
  float diameter = 0.01f;                ///< billboard diameter [m], > 0
  /// > 0: glow: k of the tone curve 1 − exp(−k·L); paint: how fast pigment covers the
  /// background; lit: brightness of the light (0.5 as designed, scaled by exposure/0.5).
  float exposure = 0.5f;
  SketchStyle style = SketchStyle::kGlow;  ///< how particles are drawn
  Fog3D fog{};                             ///< depth fog (off by default)
  Ground3D ground{};                       ///< floor grid and contact shadow (off by default)

  bool operator==(const View3D&) const = default;
};

}  // namespace flowsculpt::core
