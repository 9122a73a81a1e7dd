#pragma once
/// PNG files: atomic writing of RGBA8 images (frame exports) and reading them back (golden
/// image tests, thumbnails).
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

}  // namespace flowsculpt::io
