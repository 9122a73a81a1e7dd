#pragma once
/// The 3D renderer of the sketch engine ([seed001 §4.7]: "billboard rendering with additive
/// blending"): every active particle is a camera-facing soft disc of a fixed world-space size,
/// its light summed order-independently into a floating-point buffer and tone-mapped onto the
/// background, plus optional tool feedback (hand and eraser spheres, the blow cone). Like
/// SplatRenderer2D it draws into whatever framebuffer is bound in the current GL 3.3 core
/// context (an OffscreenContext or a window) and knows nothing of EGL, windows or the engine.
#include "core/noncopyable.hpp"
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/error.hpp"
#include "core/frame_view.hpp"
#include "core/math.hpp"
#include "core/view.hpp"
#include "render/background.hpp"
#include "render/ground.hpp"
#include "render/orbit_camera.hpp"

namespace flowsculpt::render {

/// Range of BillboardStyle::pixel_filter_px [px].
inline constexpr float kMinPixelFilterPx = 0.5f;
inline constexpr float kMaxPixelFilterPx = 4.0f;

/// Look of a frame: background, billboard size, style, exposure and the depth cues.
struct BillboardStyle {
  /// [seed001 §4.6]: the background is light gray normally and dark gray in pause mode.
  static constexpr core::Rgba8 kBackgroundNormal{192, 192, 192, 255};
  static constexpr core::Rgba8 kBackgroundPaused{56, 56, 56, 255};

  /// sRGB background. Opaque (alpha 255): the frame is opaque, composited as `look`
  /// says. Alpha below 255 (0 for `render --alpha`): the frame keeps alpha, premultiplied —
  /// the light or paint over the background at that opacity. Light is its render over black
  /// (in sRGB values) with alpha = its brightest channel, so "over" black or "screen" in sRGB
  /// values gives back the opaque frame on black; paint is its pigment with alpha = its
  /// coverage, exact "over" any background in linear light (docs/rendering.md, "Alpha and
  /// backgrounds").
  core::Rgba8 background = kBackgroundNormal;
  /// What lies behind besides the plain colour (core::Backdrop, as in 2D scenes): kGradient
  /// from `background` at the top row to backdrop.bottom at the bottom, kImage the image of
  /// BillboardRenderer::set_background_image() cover-fit over `background` (without one the
  /// colour alone); drawn by BackgroundPass, under the floor and every look, composited like
  /// the colour (in linear light, premultiplied where it is translucent). Where a colour of
  /// the background is needed as one — the default fog colour, the floor's line contrast —
  /// it is the backdrop's mean (BillboardRenderer::backdrop_mean()).
  core::Backdrop backdrop{};
  /// Billboard diameter [m], > 0: the footprint of one particle, shrinking with distance.
  float diameter = 0.01f;
  /// Radius [px] of the pixel filter that every billboard is widened by, as in EWA splatting
  /// (Zwicker et al. 2001, the screen-space low-pass filter): a billboard of projected radius
  /// R [px] is drawn with radius sqrt(R² + f²) and its weight scaled by R²/(R² + f²), so its
  /// total light is kept. A particle far smaller than a pixel then neither vanishes between
  /// pixel centres nor twinkles as it moves: with f = 1.5 the light it puts into the pixels
  /// varies by < 7 % with its sub-pixel position (f = 1: 20 %, f = 0.75: it can vanish),
  /// while a billboard 10 px across grows by 4 %. Clamped to [kMinPixelFilterPx,
  /// kMaxPixelFilterPx].
  float pixel_filter_px = 1.5f;
  /// k of the tone mapping 1 − exp(−k·L) [1 per unit of summed light], > 0: a single opaque
  /// white particle's centre reaches 1 − exp(−k·g) of the way from background to white (g =
  /// R²/(R² + f²) the pixel filter's dimming, ≈ 1 for billboards of several pixels), and
  /// N white particles stacked at one point stay below 8-bit white while
  /// k·g·N < ln((1 − bg)/0.0045), bg the linear background (about 5.4 on black, 4.6 on
  /// kBackgroundNormal). Dense sketches want it lower; it is the studio's brightness slider.
  /// That is kGlow's meaning; kPaint: the coverage rate k of 1 − exp(−k·Σw); kLit: the light's
  /// brightness, exposure / 0.5 times the designed key and ambient light.
  float exposure = 0.5f;
  /// Hue of dense light in kGlow, 0..1. 0: the tone curve is applied to the brightest
  /// channel and the colour scaled along, so a dense red stroke stays red; 1: the curve is
  /// applied per channel and dense strokes of any colour burn out towards white (classic
  /// additive over-saturation). Ignored by kPaint and kLit.
  float whitening = 0.3f;
  /// How the particles meet the background (docs/rendering.md, "3D styles"):
  /// - kGlow ([seed001 §4.7]): particles emit light. The summed linear colour L is tone-mapped
  ///   to T = 1 − exp(−exposure·L) (see whitening for the hue) and screened over the
  ///   background: out = bg + (1 − bg)·T. Never brighter than white, never darker than bg.
  /// - kPaint: each pixel shows the weighted mean linear colour of the particles over it,
  ///   covering the background by 1 − exp(−exposure·Σw) (order-independent weighted
  ///   blending), so a dense stroke converges to exactly its own colour. Ignores whitening.
  /// - kLit: particles are spheres lit by a key light and an ambient term. A depth pass
  ///   finds the nearest particle of each pixel; only particles within kLitDepthLayer
  ///   diameters behind it are blended (surface splatting, Botsch et al. 2005), so a near
  ///   stroke hides a far one, and the blend's coverage 1 − exp(−kLitCoverage·Σw) gives soft
  ///   silhouettes. exposure scales the light (0.5: as designed).
  core::SketchStyle look = core::SketchStyle::kGlow;
  /// Depth fog for every look (core::Fog3D; density 0: none). Its default colour is
  /// `background` (a gradient's or image's mean colour), so far particles fade into whatever
  /// is behind them.
  core::Fog3D fog{};
  /// The floor (core::Ground3D; off by default): grid lines and the contact shadow, drawn
  /// under the particles at height floor_y over floor_area (x → world x, y → world z).
  /// Not drawn while the eye is at or below the floor.
  core::Ground3D ground{};
  float floor_y = 0.0f;                                 ///< [m]
  core::Box2 floor_area{{-1.0f, -1.0f}, {1.0f, 1.0f}};  ///< grid and shadow footprint [m]
};

/// Depth of the layer kLit blends behind each pixel's nearest particle, in billboard diameters.
inline constexpr float kLitDepthLayer = 1.5f;
/// Coverage rate of kLit: a particle's centre (weight 1) covers 1 − e⁻³ = 95 %.
inline constexpr float kLitCoverage = 3.0f;

/// The camera and the look a sketch scene's view asks for (its yaw at t = 0; a turntable adds
/// orbit_deg_per_s per second to it); the floor lies at the bottom of `volume` (the sketch's
/// interaction volume) and spans its footprint. One place, so the batch render and the studio
/// agree.
OrbitCamera camera_for(const core::View3D& view);
BillboardStyle style_for(const core::View3D& view, const core::Box3& volume);

/// A tool sphere overlay: the hand interaction region ([seed001 §4.5.1], white) or the eraser
/// ([seed001 §4.5.3], red). Drawn translucent with a stronger rim, so it reads as an outline that
/// does not hide the sketch (the study's request).
struct ToolSphere {
  static constexpr core::Rgba8 kHandColor{255, 255, 255, 70};
  static constexpr core::Rgba8 kEraserColor{230, 40, 40, 90};

  core::Vec3 center{};             ///< [m]
  float radius = 0.1f;             ///< [m], > 0 (r_sphere of [seed001 eq.2])
  core::Rgba8 color = kHandColor;  ///< sRGB, straight alpha: the alpha facing the camera
  /// kOutline: a translucent bubble whose rim is stronger; kSolid: an opaque, lit ball (the
  /// paper's "white solid sphere"). (Hidden is the caller not drawing it.)
  enum class Look : std::uint8_t { kOutline, kSolid } look = Look::kOutline;
};

/// The blow cone overlay ([seed001 §4.5.2], the cone of [seed001 eq.3]), drawn as a wireframe: base
/// circle, a ring of generator lines from the apex and the axis.
struct ToolCone {
  /// Half of the 60° opening angle of [seed001 §4.5.2] (α of [seed001 eq.3]) [rad].
  static constexpr float kSeedHalfAngle = 0.5235988f;
  static constexpr core::Rgba8 kColor{120, 180, 255, 200};

  core::Vec3 apex{};                   ///< [m]
  core::Vec3 axis{0.0f, 0.0f, -1.0f};  ///< blowing direction, non-zero (need not be unit)
  float height = 0.3f;                 ///< h_cone of [seed001 eq.3] [m], > 0
  float half_angle = kSeedHalfAngle;   ///< α of [seed001 eq.3] [rad], in (0, π/2)
  core::Rgba8 color = kColor;          ///< sRGB, straight alpha
};

/// Draws the 3D sketch ([seed001 §4.7]) in one of three looks (BillboardStyle::look), with
/// optional depth fog and a floor (docs/rendering.md, "3D styles").
///
/// Each active particle becomes a camera-facing point sprite (a square parallel to the image
/// plane) of BillboardStyle::diameter [m] in perspective, widened by the pixel filter, with
/// the radial falloff w = (1 − r²)² (r: distance to the centre over the drawn radius, 1 on
/// the rim), weighted by its alpha. kGlow and kPaint add the weights times the linearized
/// sRGB colours up with glBlendFunc(GL_ONE, GL_ONE) in an RGBA16F buffer, with no depth test
/// or write, so the result does not depend on particle order. kLit first draws every
/// particle's core into a depth buffer, pushed back by kLitDepthLayer diameters, then adds up
/// the shaded colours of the particles that pass that depth (GL_LEQUAL): the front layer of
/// each pixel, in any order. With a floor, a contact shadow map is splatted first
/// (ContactShadow). A gradient or image background is drawn by BackgroundPass into a
/// frame-sized RGBA8 texture (one more full-screen pass; a plain colour needs none). A
/// full-screen pass draws the background, the floor and the tone-mapped particle layer
/// (premultiplied "over", back to front, in linear light) and writes sRGB to the bound
/// framebuffer.
///
/// Per frame the particle arrays go to the GPU as one orphaned buffer (5 copies, 17 bytes per
/// particle) and are drawn with one GL_POINTS draw call per pass (chunks of 2048 with a flush
/// between them on a software rasterizer such as llvmpipe, which then shades while it bins);
/// inactive particles are dropped in the vertex shader, so the engine's arrays are used as
/// they are. kLit and the floor's shadow each add one more pass over the particles.
///
/// Limits: a billboard is at most GL_POINT_SIZE_RANGE's upper end across (255 px on
/// llvmpipe; nearer ones are drawn at that size), and one more than 64 px across whose centre
/// leaves the frame disappears at once where the driver clips points by their centre.
///
/// Needs a current OpenGL 3.3 core context for init(), draw(), draw_tools() and destruction;
/// not thread safe. Reuses its buffers, so steady-state drawing allocates nothing.
class BillboardRenderer : core::NonCopyable {
 public:
  BillboardRenderer() = default;
  /// Deletes the GL objects; the context that init() ran in must be current.
  ~BillboardRenderer();

  /// Compiles the GLSL 330 core shaders and creates the buffers and the sphere mesh. Errors
  /// carry the shader or link log on one line. Calling it again recreates everything.
  core::Status init();

  /// Draws a frame of fb_width x fb_height [px] (> 0) into the framebuffer bound as
  /// GL_DRAW_FRAMEBUFFER, which is bound again afterwards, setting viewport and blending
  /// itself. The particle arrays must hold particles.count entries (count 0 draws the
  /// background and the floor, an invalid style only the background). The camera's aspect is
  /// fb_width / fb_height. Fails only when the floating-point buffer cannot be allocated at this
  /// size (the target then shows the background) or the texture of a gradient or image
  /// background (the frame is then drawn over the plain colour). Requires init() to have
  /// succeeded.
  core::Status draw(const core::ParticleView3D& particles, const OrbitCamera& camera,
                    const BillboardStyle& style, int fb_width, int fb_height);

  /// The image that a style with Backdrop::Kind::kImage shows (BackgroundPass::set_image:
  /// RGBA8, straight alpha, top row first; empty forgets it). Needs init() first.
  core::Status set_background_image(int w, int h, std::span<const std::uint8_t> rgba);

  /// The one colour that stands for `style`'s background where one is needed (fog, floor
  /// lines): the colour itself; a gradient's middle row (the mean of top and bottom in sRGB
  /// values); the image's mean colour over the colour (sRGB values; the colour alone without
  /// an image).
  core::Rgba8 backdrop_mean(const BillboardStyle& style) const;

  /// Draws tool feedback over the current frame (no clear, no depth test), blended with
  /// premultiplied alpha: spheres first, then cones. Same camera and state rules as draw().
  void draw_tools(std::span<const ToolSphere> spheres, std::span<const ToolCone> cones,
                  const OrbitCamera& camera, int fb_width, int fb_height);

 private:
  /// Uniform locations of one particle program (-1: the program has no such uniform).
  struct PointUniforms {
    int view = -1, proj = -1, radius = -1, px_per_m = -1, filter_px2 = -1, max_size_px = -1;
    int active_mask = -1, fog = -1, fog_color = -1, paint = -1, layer = -1, light = -1;
    void locate(unsigned program);
  };
  /// What every particle pass of one frame sets.
  struct PointFrame;

  void release();
  core::Status link_programs();
  core::Status ensure_hdr_target(int width, int height);
  core::Status draw_backdrop(const BillboardStyle& style, int width, int height);
  void upload(const core::ParticleView3D& particles);
  void set_point_uniforms(const PointUniforms& u, const PointFrame& f) const;
  void draw_particles(const PointFrame& f, const BillboardStyle& style);
  void composite(const BillboardStyle& style, const OrbitCamera& camera, bool floor_on,
                 bool backdrop_on, int fb_width, int fb_height);

  /// Width of the summed buffer's border beyond the frame on each side [px]: billboards up to
  /// 2·kGuardPx across leave the frame smoothly although points are clipped by their centre.
  static constexpr int kGuardPx = 32;

  bool ready_ = false;
  unsigned particle_program_ = 0;   // glow and paint
  unsigned lit_depth_program_ = 0;  // lit, pass 1
  unsigned lit_program_ = 0;        // lit, pass 2
  unsigned composite_program_ = 0;
  unsigned overlay_program_ = 0;
  unsigned particle_vao_ = 0;
  unsigned particle_vbo_ = 0;
  unsigned empty_vao_ = 0;
  unsigned sphere_vao_ = 0;
  unsigned sphere_vbo_ = 0;
  unsigned sphere_ibo_ = 0;
  unsigned line_vao_ = 0;
  unsigned line_vbo_ = 0;
  unsigned hdr_fbo_ = 0;
  unsigned hdr_tex_ = 0;
  unsigned hdr_depth_ = 0;  // depth texture of the summed buffer (kLit)
  int hdr_width_ = 0;
  int hdr_height_ = 0;
  std::size_t capacity_ = 0;  ///< particles the vertex buffer's layout has room for
  int sphere_index_count_ = 0;
  float max_point_size_ = 1.0f;       ///< GL_POINT_SIZE_RANGE's upper end [px]
  bool software_rasterizer_ = false;  ///< llvmpipe and the like: draw in flushed chunks
  ContactShadow shadow_;
  BackgroundPass background_;
  unsigned backdrop_fbo_ = 0;  // a gradient or image background, drawn once per frame
  unsigned backdrop_tex_ = 0;  // RGBA8, the frame's size
  int backdrop_width_ = 0;
  int backdrop_height_ = 0;
  std::array<float, 4> image_mean_{};  ///< set_background_image()'s mean, premultiplied 0..1
  GroundUniforms ground_u_;
  PointUniforms glow_u_, lit_depth_u_, lit_u_;
  int c_u_hdr_ = -1, c_u_guard_ = -1, c_u_background_ = -1, c_u_exposure_ = -1, c_u_whitening_ = -1;
  int c_u_mode_ = -1, c_u_lit_coverage_ = -1, c_u_fog_ = -1, c_u_depth_ = -1, c_u_clip_ = -1;
  int c_u_halo_ = -1, c_u_backdrop_on_ = -1, c_u_backdrop_ = -1;
  int o_u_view_proj_ = -1, o_u_xform_ = -1, o_u_color_ = -1, o_u_eye_ = -1, o_u_shaded_ = -1;
  std::vector<float> line_scratch_;
};

}  // namespace flowsculpt::render
