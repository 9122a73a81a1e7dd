#pragma once
/// The first step of a 2D frame: filling the framebuffer with what lies behind the scene — a
/// colour (possibly transparent, for `render --alpha`), a vertical gradient or an image scaled
/// to cover the frame (core::Backdrop). Output is premultiplied alpha, like every pass after
/// it, so a transparent background composites correctly (docs/rendering.md, "Alpha and
/// backgrounds"). Draws into whatever framebuffer is bound in the current GL 3.3 core context.
#include "core/noncopyable.hpp"
#include <array>
#include <cstdint>
#include <span>

#include "core/error.hpp"
#include "core/math.hpp"
#include "core/view.hpp"

namespace flowsculpt::render {

/// The texture coordinates of the image's visible part when an image of image_w x image_h
/// [px] covers a frame of frame_w x frame_h [px] (cover-fit: scaled uniformly until both
/// sides are covered, centred, the overflow cropped): {u0, v0, u1, v1}, v = 0 the image's top
/// row. All sizes > 0.
std::array<float, 4> cover_fit(int image_w, int image_h, int frame_w, int frame_h);

/// Fills the bound framebuffer with a background. Needs a current OpenGL 3.3 core context for
/// init(), set_image(), draw() and destruction; not thread safe.
class BackgroundPass : core::NonCopyable {
 public:
  BackgroundPass() = default;
  /// Deletes the GL objects; the context that init() ran in must be current.
  ~BackgroundPass();

  /// Compiles the shader and creates the texture. Calling it again recreates everything and
  /// forgets the image.
  core::Status init();

  /// The image that a Backdrop::Kind::kImage background shows: w x h [px] RGBA8, straight
  /// alpha, top row first (w*h*4 bytes; io::read_image's output). It is premultiplied and
  /// uploaded with mipmaps once, here. An empty `rgba` forgets the image. Fails (and forgets
  /// the image) when it is larger than GL_MAX_TEXTURE_SIZE or the sizes do not match.
  core::Status set_image(int w, int h, std::span<const std::uint8_t> rgba);
  /// Whether set_image() holds an image.
  bool has_image() const { return image_w_ > 0; }

  /// Fills fb_width x fb_height [px] of the bound framebuffer: clears to `color`
  /// (premultiplied: alpha 0 is transparent black), then for kGradient draws `color` at the
  /// top row fading to backdrop.bottom at the bottom row (interpolated in sRGB values, like
  /// CSS, with a ±½-level ordered dither against banding), or for kImage the image over the
  /// colour, cover-fit (without an image from set_image() it shows the colour alone). Sets
  /// the viewport, disables depth, stencil and scissor tests, and leaves blending enabled as
  /// premultiplied "over" (GL_ONE, GL_ONE_MINUS_SRC_ALPHA).
  void draw(core::Rgba8 color, const core::Backdrop& backdrop, int fb_width, int fb_height);

 private:
  void release();

  unsigned program_ = 0;
  unsigned vao_ = 0;
  unsigned texture_ = 0;
  int image_w_ = 0, image_h_ = 0;
  int u_mode_ = -1, u_size_ = -1, u_top_ = -1, u_bottom_ = -1, u_uv_ = -1, u_image_ = -1;
};

}  // namespace flowsculpt::render
