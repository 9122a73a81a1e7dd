#pragma once
/// The 2D liquid as a smooth surface instead of particles: the "dye" and "water" looks
/// (docs/rendering.md). Screen-space fluid rendering after van der Laan, Green & Sainz 2009,
/// in 2D: the particles are splatted into a density field at (a fraction of) the framebuffer's
/// resolution, the field is smoothed, thresholded into an antialiased free surface, and shaded
/// with a normal from its gradient. Everything runs on the GPU (GLSL 330 core).
#include "core/noncopyable.hpp"
#include <cstdint>
#include <span>

#include "core/error.hpp"
#include "core/frame_view.hpp"
#include "core/view.hpp"
#include "render/splat_renderer.hpp"

namespace flowsculpt::render {

/// The water and dye looks' parameters. Lengths in particle spacings scale with the liquid's
/// resolution, so a scene looks the same at any particle count and image size.
struct WaterStyle {
  float kernel_radius = 2.0f;       ///< radius R of each particle's field kernel [spacings], 1..4
  float blur_sigma = 1.0f;          ///< Gaussian σ of the smoothing [spacings], 0..3
  float iso = 0.36f;                ///< surface threshold; the field of liquid at rest is 1
  float texels_per_spacing = 2.2f;  ///< field resolution: this many texels per spacing,
                                    ///< between 1/4 and max_resolution of the framebuffer's
  float max_resolution = 0.5f;  ///< the field's largest resolution, × the framebuffer's (≤ 1)
  float bevel = 2.5f;           ///< the rounded rim's width [spacings]
  float refraction = 2.0f;      ///< refraction offset at a steep rim [spacings]
  float coarse = 12.0f;         ///< footprint of the depth average [spacings]
  float deep_from = 0.45f;      ///< depth average where the water starts to deepen (0..1)
  float deep_to = 0.95f;        ///< ... and where it is deep
  float tint_blend = 3.0f;      ///< water: footprint over which the colours blend [spacings]
  float dome = 0.5f;            ///< water: broad rounding of bodies (slope per unit of the
                                ///< coarse field's change over its footprint), 0: flat
  float absorption = 1.3f;      ///< Beer–Lambert: a deep body passes colour^absorption
  float scatter = 0.4f;         ///< light the liquid scatters back in its own colour, 0..1
  float specular = 0.9f;        ///< highlight strength
  float shininess = 40.0f;      ///< Blinn–Phong exponent of the highlight
  float foam_spread = 0.3f;     ///< foam starts where the velocities under a kernel spread by
                                ///< this much [m/s] and is full at 2×
  float foam_speed = 1.5f;      ///< spray droplets whiten from this speed [m/s], white at 2×
  float rim_shade = 0.72f;      ///< dye: colour at the rim as a multiple of the body's
  float droplet = 0.6f;         ///< spray droplet radius [spacings] (at least 1 px)
};

/// Draws the liquid of a frame as a smooth surface over whatever the bound framebuffer holds
/// (the background and solids, drawn first): it copies that framebuffer as the picture seen
/// through the water, then
///   1. splats each particle's kernel into a float field (Σ w·rgb, Σ w + solids) and
///      (Σ w·v, Σ w·|v|², Σ w), the solids drawn in as density 1,
///   2. smooths it with a separable Gaussian (2 passes) and builds its mipmaps,
///   3. composites: silhouette = field above `iso`, antialiased over one pixel by the field's
///      gradient; a rounded bevel inside it gives the normal; water refracts the copy, absorbs
///      by thickness (Beer–Lambert), reflects a sky gradient by Schlick's Fresnel term, adds a
///      Blinn–Phong highlight and whitens liquid breaking apart (velocity spread) as foam;
///      dye shows the blended colours,
///   4. draws the isolated particles (outside the surface) as droplets.
/// Output is premultiplied alpha and composites over a transparent background. Needs a
/// current GL 3.3 core context; not thread safe. Textures are reallocated only when the size
/// changes, so steady-state drawing allocates nothing.
class WaterRenderer2D : core::NonCopyable {
 public:
  WaterRenderer2D() = default;
  /// Deletes the GL objects; the context that init() ran in must be current.
  ~WaterRenderer2D();

  /// Compiles the shaders and creates the buffers; errors are one line naming the stage.
  core::Status init();

  /// Draws `particles` with `look` (kDye or kWater; kStripes draws nothing) over the bound
  /// framebuffer of fb_width x fb_height [px], same camera as SplatRenderer2D. `solids` are
  /// the walls' and obstacles' triangles (SplatRenderer2D::solid_triangles): the field counts
  /// them as dense, so liquid meets them without a free surface; draw the solids again over
  /// the result to hide the liquid's overlap with them. Leaves that framebuffer bound. An
  /// error (a texture that cannot be allocated) draws nothing.
  core::Status draw(const core::ParticleView2D& particles,
                    std::span<const SplatRenderer2D::FillVertex> solids, const core::View2D& view,
                    core::Look2D look, int fb_width, int fb_height);

  /// The parameters; change them between frames.
  WaterStyle& style() { return style_; }

 private:
  void release();
  core::Status ensure_targets(int fb_w, int fb_h, int field_w, int field_h);
  void upload(const core::ParticleView2D& particles);
  void splat_field(const core::View2D& view, std::uint32_t count,
                   std::span<const SplatRenderer2D::FillVertex> solids, float spacing_field_px);
  void smooth_field(float spacing_field_px);
  void composite(core::Look2D look, float spacing_px, float spacing_field_px);
  void draw_spray(const core::View2D& view, core::Look2D look, std::uint32_t count,
                  float spacing_px);

  WaterStyle style_;
  bool ready_ = false;
  unsigned field_program_ = 0, solid_program_ = 0, blur_program_ = 0, composite_program_ = 0,
           spray_program_ = 0;
  unsigned particle_vao_ = 0, solid_vao_ = 0, empty_vao_ = 0;
  unsigned corner_vbo_ = 0, x_vbo_ = 0, y_vbo_ = 0, rgba_vbo_ = 0, vx_vbo_ = 0, vy_vbo_ = 0,
           solid_vbo_ = 0;
  // Targets: the copy of the framebuffer, the field (colour, liquid + solid density; velocity
  // moments, liquid density) and the blur's scratch.
  unsigned scene_tex_ = 0, field_tex_ = 0, extra_tex_ = 0;
  unsigned tmp_field_tex_ = 0, tmp_extra_tex_ = 0;
  unsigned scene_fbo_ = 0, field_fbo_ = 0, tmp_fbo_ = 0;
  int fb_w_ = 0, fb_h_ = 0, field_w_ = 0, field_h_ = 0;
  int target_fbo_ = 0;  // the caller's framebuffer, restored after each pass
  bool has_velocity_ = false;
  float scale_x_ = 0, scale_y_ = 0;  // world → clip
};

}  // namespace flowsculpt::render
