#pragma once
/// The 2D renderer: background, grey solids (container walls, obstacles) and the liquid as
/// antialiased round splats. It draws into whatever framebuffer is bound in the current GL
/// 3.3 core context (an OffscreenContext or a window), so it knows nothing of EGL or windows.
#include "core/noncopyable.hpp"
#include <cstdint>
#include <span>
#include <vector>

#include "core/error.hpp"
#include "core/frame_view.hpp"
#include "core/math.hpp"
#include "core/view.hpp"
#include "render/background.hpp"

namespace flowsculpt::render {

/// Triangulates the simple polygon `poly` (either orientation, convex or concave, at least 3
/// vertices; the closing edge is implicit) by ear clipping. Appends 3 indices into `poly` per
/// triangle to `out`, each triangle counter-clockwise; a simple polygon with n distinct
/// vertices gives n-2 triangles. Repeated consecutive vertices and collinear runs are skipped;
/// self-intersecting outlines get a best-effort fill and never an endless loop. O(n^2).
void triangulate_polygon(std::span<const core::Vec2> poly, std::vector<std::uint32_t>& out);

/// Draws one 2D frame: fills the frame with View2D::background and its backdrop (a colour, a
/// gradient or the image of set_background_image(); BackgroundPass), fills the container walls and obstacle
/// polygons in neutral greys, then draws each particle as a round splat of diameter
/// view.splat_scale * particles.spacing [m] with a ~1.5 px soft edge, in its packed RGBA
/// colour (straight alpha), blended with premultiplied alpha in particle order. Splats are
/// drawn in two passes, first a slightly larger darker rim for every particle and then every
/// body, so overlapping same-coloured splats read as one continuous liquid with a thin darker
/// outline only at its free surface.
///
/// Camera: view.center is the world point at the image centre, view.width [m] spans the
/// framebuffer width, the world height shown follows the framebuffer's aspect, +y is up.
/// The framebuffer receives premultiplied alpha (equal to straight alpha for the default
/// opaque background); a background of alpha 0 leaves a transparent frame whose soft edges
/// composite exactly (docs/rendering.md, "Alpha and backgrounds"). The result is deterministic for a given GL implementation.
///
/// Needs a current OpenGL 3.3 core context for init(), draw() and destruction; not thread
/// safe. Reuses its buffers, so steady-state drawing allocates nothing.
class SplatRenderer2D : core::NonCopyable {
 public:
  /// Neutral grey of the container walls (opaque).
  static constexpr core::Rgba8 kWallColor{132, 132, 132, 255};
  /// Neutral grey of obstacle polygons (opaque), a little lighter than the walls.
  static constexpr core::Rgba8 kObstacleColor{160, 160, 158, 255};
  /// Thickness of the drawn container walls as a fraction of view.width (resolution
  /// independent); the walls lie outside the container's inner box.
  static constexpr float kWallThickness = 0.025f;
  /// Half-width of the splat's soft edge [px]: coverage falls from 1 to 0 over 2x this.
  static constexpr float kEdgeHalfWidthPx = 0.75f;
  /// Width of the darker rim beyond a splat's body, as a fraction of the splat radius,
  /// clamped to [kRimMinPx, kRimMaxPx] pixels.
  static constexpr float kRimFraction = 0.16f;
  static constexpr float kRimMinPx = 0.75f;  ///< see kRimFraction [px]
  static constexpr float kRimMaxPx = 3.0f;   ///< see kRimFraction [px]
  /// Rim colour as a multiple of the particle colour (0..1, 1 = no rim).
  static constexpr float kRimShade = 0.78f;

  SplatRenderer2D() = default;
  /// Deletes the GL objects; the context that init() ran in must be current.
  ~SplatRenderer2D();

  /// Compiles the GLSL 330 core shaders and creates the buffers. Errors carry the shader or
  /// link log on one line. Calling it again recreates everything.
  core::Status init();

  /// The image that a view with Backdrop::Kind::kImage shows (BackgroundPass::set_image: RGBA8,
  /// straight alpha, top row first; empty forgets it). Needs init() to have succeeded.
  core::Status set_background_image(int w, int h, std::span<const std::uint8_t> rgba) {
    return background_.set_image(w, h, rgba);
  }

  /// Draws a frame into the currently bound framebuffer of fb_width x fb_height [px] (> 0),
  /// setting the viewport, blending and clear colour itself. The particle arrays must hold
  /// particles.count entries (count 0 draws only background and solids). An invalid view
  /// (width <= 0) draws just the background. Requires init() to have succeeded.
  void draw(const core::ParticleView2D& particles, const core::SolidsView2D& solids,
            const core::View2D& view, int fb_width, int fb_height);

  /// Draws points over the current frame (no clear, no solids, no rim): overlays such as
  /// control particles, a stroke being drawn or a lasso. Each point is a round dot of
  /// `diameter_px` [px] in its packed RGBA colour. Same camera and state rules as draw().
  void draw_overlay(const core::ParticleView2D& points, const core::View2D& view, int fb_width,
                    int fb_height, float diameter_px);

  /// Draws only the solids (walls and obstacles) over the current frame, no clear: the
  /// surface looks put them back over the liquid's edge where it meets them.
  void draw_solids(const core::SolidsView2D& solids, const core::View2D& view, int fb_width,
                   int fb_height);

  /// One vertex of the solid fills: world position [m] and packed colour.
  struct FillVertex {
    float x, y;
    std::uint32_t rgba;
  };
  /// The solids as triangles (3 vertices each) in world metres, as draw() fills them; valid
  /// until the next call on this renderer. The surface looks splat them into their field.
  std::span<const FillVertex> solid_triangles(const core::SolidsView2D& solids,
                                              const core::View2D& view) {
    build_fills(solids, view);
    return fills_;
  }

 private:
  void release();
  void build_fills(const core::SolidsView2D& solids, const core::View2D& view);
  /// Streams `points` into the splat buffers, binds them with the splat program and sets the
  /// uniforms that place a splat of quad half-size `extent_px` (the edge, the view).
  void begin_splats(const core::ParticleView2D& points, const core::View2D& view, int fb_width,
                    int fb_height, float extent_px);
  /// One instanced draw of the streamed splats with disc radius `radius_px` and `shade`.
  void draw_splats(std::size_t n, float radius_px, float shade);

  bool ready_ = false;
  BackgroundPass background_;
  unsigned fill_program_ = 0;
  unsigned splat_program_ = 0;
  unsigned fill_vao_ = 0;
  unsigned splat_vao_ = 0;
  unsigned fill_vbo_ = 0;
  unsigned corner_vbo_ = 0;
  unsigned x_vbo_ = 0;
  unsigned y_vbo_ = 0;
  unsigned rgba_vbo_ = 0;
  // Uniform locations.
  int fill_u_scale_ = -1, fill_u_center_ = -1;
  int splat_u_scale_ = -1, splat_u_center_ = -1, splat_u_px_to_ndc_ = -1;
  int splat_u_extent_ = -1, splat_u_radius_ = -1, splat_u_edge_ = -1, splat_u_shade_ = -1;
  // Scratch reused across frames; obstacle triangles are cached while the outlines are equal.
  std::vector<FillVertex> fills_;
  std::vector<std::vector<core::Vec2>> cached_polygons_;
  std::vector<FillVertex> cached_obstacle_fills_;
  std::vector<std::uint32_t> tri_scratch_;
};

}  // namespace flowsculpt::render
