#pragma once
/// GLSL 330 core sources of BillboardRenderer (internal to src/render): the particle passes of
/// the three 3D styles, the composite pass and the tool overlays. Kept apart from the C++ so
/// each pass reads as one piece; docs/rendering.md ("3D styles") describes what they draw.
#include <string>

namespace flowsculpt::render::shaders {

/// kGlow and kPaint: one additive pass of (linear colour × weight, weight).
std::string glow_paint_vs();
extern const char* const kGlowPaintFs;
/// kLit, pass 1: the depth of each pixel's nearest particle, pushed back by the blend layer.
std::string lit_depth_vs();
extern const char* const kLitDepthFs;
/// kLit, pass 2: shaded sphere impostors within the layer, additive (colour × w, w).
std::string lit_vs();
extern const char* const kLitFs;
/// Full screen: background, floor (kGroundGlsl), then the particles' layer; sRGB out.
std::string composite_fs();
/// Tool overlays: spheres and the blow cone's lines, premultiplied alpha.
extern const char* const kOverlayVs;
extern const char* const kOverlayFs;

}  // namespace flowsculpt::render::shaders
