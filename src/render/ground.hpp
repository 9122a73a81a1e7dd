#pragma once
/// The floor under a 3D sketch (docs/rendering.md, "3D styles"): a plane at the bottom of the
/// sketch volume with anti-aliased grid lines that fade with distance, and a soft contact
/// shadow of the particles. BillboardRenderer draws it in its composite pass, under the
/// particles; this file holds the shadow map and the floor's GLSL.
#include "core/noncopyable.hpp"
#include <cstddef>

#include "core/error.hpp"
#include "core/math.hpp"
#include "core/view.hpp"
#include "render/orbit_camera.hpp"

namespace flowsculpt::render {

/// Texels along each side of the contact shadow map.
inline constexpr int kShadowMapTexels = 160;
/// Standard deviation of the shadow's Gaussian blur [texels].
inline constexpr float kShadowBlurTexels = 2.5f;
/// The shadow fades with the height h of a particle above the floor as exp(−h/h₀), h₀ this
/// fraction of the floor area's larger side: a stroke resting on the floor casts its full
/// shadow, one floating half a volume above it a faint one.
inline constexpr float kShadowFalloff = 0.25f;

/// Where the floor is and what it shows, in world units.
struct FloorParams {
  float y = 0.0f;                                 ///< floor height [m]
  core::Box2 area{{-1.0f, -1.0f}, {1.0f, 1.0f}};  ///< footprint, x → world x, y → world z [m]
  core::Ground3D look{};                          ///< grid, spacing, shadow strength
  float particle_diameter = 0.01f;                ///< [m], > 0: each particle's shadow area
};

/// The region the shadow map covers: the floor area and a margin for the blur [m].
core::Box2 shadow_area(const core::Box2& floor_area);

/// The contact shadow: every active particle adds its optical depth
/// τ = π(d/2)²·alpha·exp(−h/h₀) / (texel area) to the texel under it (a top-down orthographic
/// splat, one texel per particle, additive in R16F), then a separable Gaussian blur of
/// kShadowBlurTexels. The floor shows 1 − exp(−τ) of shadow: the fraction of light from above
/// that discs of the particles' size would block. Order independent.
///
/// Needs the GL 3.3 core context that init() ran in for every call and for destruction.
class ContactShadow : core::NonCopyable {
 public:
  ContactShadow() = default;
  ~ContactShadow();

  /// Compiles the splat and blur programs and creates the map. Errors name the program.
  core::Status init();
  /// Splats `count` particles of the bound vertex array (BillboardRenderer's layout:
  /// locations 0..4 = x, y, z, rgba, flags) into the map and blurs it. Leaves the map's
  /// framebuffer bound and its viewport set: the caller binds its own again. `chunk` > 0:
  /// draw in chunks of that many points with a flush between them (software rasterizers).
  void update(std::size_t count, unsigned active_mask, const FloorParams& floor, std::size_t chunk);
  /// The blurred optical depth τ (R16F, linear filtering), over shadow_area(floor.area).
  unsigned texture() const { return tex_[0]; }

 private:
  void release();

  unsigned splat_program_ = 0, blur_program_ = 0, empty_vao_ = 0;
  unsigned fbo_[2] = {0, 0}, tex_[2] = {0, 0};
  int s_u_area_ = -1, s_u_floor_ = -1, s_u_tau_ = -1, s_u_mask_ = -1;
  int b_u_src_ = -1, b_u_dir_ = -1;
};

/// GLSL (330 core) that the composite shader includes: `vec4 ground_layer(vec2 frag)`, the
/// floor at window position `frag` [px] as premultiplied linear colour and alpha (0 off the
/// floor), with its own uniforms (set by GroundUniforms) and the fog of `fog_amount(depth)`,
/// which the including shader defines.
extern const char* const kGroundGlsl;

/// The floor's uniforms in a program that includes kGroundGlsl.
class GroundUniforms {
 public:
  /// Looks the uniforms up in `program` (linked, current or not).
  void locate(unsigned program);
  /// Sets them for this frame (the program must be in use); `shadow_unit` is the texture
  /// unit the shadow map is bound to. `on` false: ground_layer() returns 0 everywhere.
  void set(bool on, const FloorParams& floor, const OrbitCamera& camera, int fb_width,
           int fb_height, core::Rgba8 background, int shadow_unit) const;

 private:
  int on_ = -1, eye_ = -1, fwd_ = -1, right_ = -1, up_ = -1, viewport_ = -1, floor_y_ = -1;
  int area_ = -1, fade_ = -1, spacing_ = -1, grid_rgba_ = -1, tint_ = -1, shadow_ = -1,
      shadow_tex_ = -1, shadow_area_ = -1;
};

/// True when the eye is above the floor, so the floor can be seen (from below it is not drawn).
bool floor_visible(const OrbitCamera& camera, float floor_y);

}  // namespace flowsculpt::render
