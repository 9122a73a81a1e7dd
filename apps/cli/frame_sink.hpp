#pragma once
/// Where a headless render's frames go: numbered PNGs in a folder (frame_00000.png, ...) and/or
/// a video (H.264 MP4, or ProRes 4444 with alpha for a .mov). One place for both renders (2D
/// scenes and 3D sketches).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/view.hpp"
#include "io/png.hpp"
#include "io/video.hpp"

namespace flowsculpt::cli {

/// What `render --background TEXT` asks for.
struct BackgroundOption {
  core::Rgba8 color;                       ///< the colour, a gradient's top or under an image
  core::Backdrop backdrop;                 ///< plain, a gradient or an image
  std::shared_ptr<const io::Image> image;  ///< the image's pixels (Backdrop::Kind::kImage)
};
/// What `render --alpha` and `--background TEXT` ask for, or nullopt when neither is given.
/// --alpha: transparent black (alpha 0, docs/rendering.md). TEXT: "#rrggbb" or "#rrggbbaa" is
/// a colour, "#top,#bottom" a vertical gradient, anything else an image file (PNG or JPEG,
/// read now). Errors name the option: both given, a bad colour, an unreadable image.
core::Result<std::optional<BackgroundOption>> background_override(bool alpha,
                                                                  const std::string& text);

/// Sets up `renderer` (LookRenderer2D, BillboardRenderer) in the current context and hands it
/// the background image, when there is one; the first error.
template <class Renderer>
core::Status init_renderer(Renderer& renderer, const std::shared_ptr<const io::Image>& image) {
  if (auto st = renderer.init(); !st) return st;
  if (image) return renderer.set_background_image(image->w, image->h, image->rgba);
  return {};
}

class FrameSink {
 public:
  /// Creates `out_dir` (when not empty) and opens `video` (when not empty): a name ending in
  /// .mov is ProRes 4444 with alpha, any other H.264 MP4, which needs an even width and height.
  /// `alpha` (render --alpha) asks for transparency, which MP4 cannot hold. Errors name the
  /// option, the folder, the file or the size.
  static core::Result<FrameSink> open(const std::string& out_dir, const std::string& video,
                                      int width, int height, int fps, bool alpha);
  /// Writes frame `f` (RGBA8 as the renderers leave it: premultiplied alpha, top row first) to
  /// every destination, as straight alpha (io::unpremultiply), which PNG and ProRes store.
  core::Status add(int f, const std::vector<std::uint8_t>& rgba);
  /// Finishes the video (its index and trailer); the PNGs are complete already.
  core::Status finish();

 private:
  std::string out_dir_;
  int width_ = 0, height_ = 0;
  std::unique_ptr<io::VideoWriter> video_;
  std::vector<std::uint8_t> straight_;  ///< the frame in straight alpha, reused
};

}  // namespace flowsculpt::cli
