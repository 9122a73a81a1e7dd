#pragma once
/// Where a headless render's frames go: numbered PNGs in a folder (frame_00000.png, ...) and/or
/// an H.264 MP4. One place for both renders (2D scenes and 3D sketches).
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/video.hpp"

namespace flowsculpt::cli {

class FrameSink {
 public:
  /// Creates `out_dir` (when not empty) and opens `video` (when not empty; it needs an even
  /// width and height). Errors name the folder, the file or the size.
  static core::Result<FrameSink> open(const std::string& out_dir, const std::string& video,
                                      int width, int height, int fps);
  /// Writes frame `f` (RGBA8, top row first) to every destination.
  core::Status add(int f, const std::vector<std::uint8_t>& rgba);
  /// Finishes the video (its index and trailer); the PNGs are complete already.
  core::Status finish();

 private:
  std::string out_dir_;
  int width_ = 0, height_ = 0;
  std::unique_ptr<io::Mp4Writer> video_;
};

}  // namespace flowsculpt::cli
