#pragma once
/// The 2D frame in the scene's look (core::Look2D, docs/rendering.md): "stripes" draws the
/// particles as splats (SplatRenderer2D); "dye" and "water" draw the background and solids
/// the same way and the liquid as a smooth surface over them (WaterRenderer2D). The CLI's
/// render, the studio's Shape mode and the render bench all draw through this one class.
#include "core/error.hpp"
#include "core/frame_view.hpp"
#include "core/view.hpp"
#include "render/splat_renderer.hpp"
#include "render/water_renderer.hpp"

namespace flowsculpt::render {

/// Dispatches a frame to the renderer of view.look. Same camera, framebuffer and threading
/// rules as SplatRenderer2D (a current GL 3.3 core context; not thread safe).
class LookRenderer2D {
 public:
  /// Compiles both renderers' shaders; errors are one line naming the renderer and stage.
  core::Status init();

  /// Clears to view.background, draws the solids and then the liquid in view.look into the
  /// bound framebuffer of fb_width x fb_height [px]. A surface look that cannot allocate its
  /// field falls back to the splats and returns the error (callers print it once).
  core::Status draw(const core::ParticleView2D& particles, const core::SolidsView2D& solids,
                    const core::View2D& view, int fb_width, int fb_height);

  /// Points over the frame (controls, strokes, lassos): SplatRenderer2D::draw_overlay.
  void draw_overlay(const core::ParticleView2D& points, const core::View2D& view, int fb_width,
                    int fb_height, float diameter_px) {
    splats_.draw_overlay(points, view, fb_width, fb_height, diameter_px);
  }

  /// The image a view with Backdrop::Kind::kImage shows behind every look
  /// (SplatRenderer2D::set_background_image).
  core::Status set_background_image(int w, int h, std::span<const std::uint8_t> rgba) {
    return splats_.set_background_image(w, h, rgba);
  }
  /// The water and dye looks' parameters.
  WaterStyle& water_style() { return water_.style(); }

 private:
  SplatRenderer2D splats_;
  WaterRenderer2D water_;
};

}  // namespace flowsculpt::render
