#pragma once
/// PNG files: atomic writing of RGBA8 images (frame exports) and reading them back (golden
/// image tests, thumbnails); reading PNG or JPEG images (scene backgrounds); turning a
/// premultiplied framebuffer into the straight alpha that PNG stores.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace flowsculpt::io {

/// An 8-bit RGBA image, top row first, straight alpha, w*h*4 bytes.
struct Image {
  int w = 0;                       ///< width [px]
  int h = 0;                       ///< height [px]
  std::vector<std::uint8_t> rgba;  ///< pixels, row-major, top row first
};

/// Writes a w x h RGBA8 image (top row first, w*h*4 bytes; w, h in 1..65535) to `path` as
/// PNG. Atomic: the file is written to a temporary name in the same folder, flushed to disk
/// and renamed, so `path` holds either its old content or the complete new image. Errors name
/// the file and the reason (missing folder, no permission, disk full, size mismatch).
core::Status write_png(const std::string& path, int w, int h, std::span<const std::uint8_t> rgba);

/// Reads a PNG (any bit depth or colour type) from `path` and converts it to RGBA8. Errors
/// name the file and the reason.
core::Result<Image> read_png(const std::string& path);

/// The largest image read_image() accepts [px per side].
inline constexpr int kMaxImageSide = 16384;

/// Reads a PNG or JPEG (baseline or progressive; any bit depth or colour type) from `path` as
/// RGBA8, straight alpha (255 where the file has none), at most kMaxImageSide per side.
/// Errors name the file and the reason: "'bg.jpg': cannot open (No such file or directory)",
/// "'bg.jpg': cannot decode (...)", "'bg.jpg': 20000x100 px is larger than 16384 per side".
core::Result<Image> read_image(const std::string& path);

/// Turns premultiplied RGBA8 (what the renderers leave in the framebuffer) into straight
/// alpha, in place: c = round(255·c_p / a), clamped to 255 (rounded, not truncated, so soft
/// edges do not darken); where a = 0 the colour is 0. Opaque pixels are unchanged.
void unpremultiply(std::span<std::uint8_t> rgba);

}  // namespace flowsculpt::io
