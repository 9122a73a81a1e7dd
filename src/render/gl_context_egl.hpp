#pragma once
/// A headless OpenGL 3.3+ core context (EGL, no window system) with a 4x multisampled
/// framebuffer, for batch renders and golden-image tests. The renderers never depend on this
/// class: they draw into whatever framebuffer is bound, so a windowed context (GLFW in the
/// studio app) works the same way.
#include "core/noncopyable.hpp"
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace flowsculpt::render {

/// An EGL context without any display server (Mesa's surfaceless platform first, then an EGL
/// device, then the default display), made current on the calling thread, with an offscreen
/// RGBA8 framebuffer: draws go to a multisampled FBO that is resolved for readback.
///
/// Use it from the thread that created it. Construction makes the context current on that
/// thread (replacing whichever was current) and leaves the multisampled FBO bound as
/// GL_FRAMEBUFFER with the viewport covering it; bind(), resize() and read_rgba() make it
/// current again when needed. Destroy GL objects made by others in this context (e.g. a
/// SplatRenderer2D) before the context. Displays are left initialized unless EGL offers
/// EGL_KHR_display_reference, because terminating a shared display would break other contexts.
class OffscreenContext : core::NonCopyable {
 public:
  /// Samples per pixel of the multisampled colour buffer (clamped to GL_MAX_SAMPLES).
  static constexpr int kSamples = 4;

  /// Creates the context and a width x height framebuffer [px], each 1..16384 (and at most
  /// GL_MAX_RENDERBUFFER_SIZE). Errors say which step failed, e.g. when no EGL display or no
  /// OpenGL 3.3 core profile is available.
  static core::Result<std::unique_ptr<OffscreenContext>> create(int width, int height);

  /// Deletes the framebuffers and the context; the context is released from this thread.
  ~OffscreenContext();

  /// Makes the context current and binds the multisampled FBO as GL_FRAMEBUFFER with a
  /// viewport covering it. Call it before drawing if other GL state may have changed.
  void bind();

  /// Reallocates the framebuffers as width x height [px] (same range as create()); contents
  /// are undefined afterwards. Leaves the multisampled FBO bound as in bind(). On error (size
  /// out of range or allocation failure) the previous framebuffers are kept.
  core::Status resize(int width, int height);

  /// Framebuffer width [px].
  int width() const { return width_; }
  /// Framebuffer height [px].
  int height() const { return height_; }
  /// Samples per pixel actually allocated (1..kSamples).
  int samples() const { return samples_; }
  /// GL name of the multisampled framebuffer that draws go to.
  unsigned framebuffer() const { return msaa_fbo_; }

  /// The GL_RENDERER string, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer_name() const;

  /// Resolves the multisampled framebuffer and reads it back as RGBA8, top row first
  /// (width*height*4 bytes; `out` is resized and reused). Waits for rendering to finish.
  void read_rgba(std::vector<std::uint8_t>& out);

 private:
  struct Egl;  // EGL handles, kept out of this header so that users need no EGL includes
  OffscreenContext();
  core::Status allocate(int width, int height);
  void release_framebuffers();

  std::unique_ptr<Egl> egl_;
  int width_ = 0;
  int height_ = 0;
  int samples_ = 0;
  unsigned msaa_fbo_ = 0;
  unsigned msaa_rb_ = 0;
  unsigned resolve_fbo_ = 0;
  unsigned resolve_rb_ = 0;
  std::vector<std::uint8_t> row_scratch_;
};

}  // namespace flowsculpt::render
