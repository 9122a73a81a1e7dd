#include "frame_sink.hpp"

#include <cstdio>
#include <filesystem>

#include "io/png.hpp"

namespace flowsculpt::cli {

core::Result<FrameSink> FrameSink::open(const std::string& out_dir, const std::string& video,
                                        int width, int height, int fps) {
  if (!video.empty() && (width % 2 || height % 2))
    return core::Error{"--size: H.264 video needs an even width and height, got " +
                       std::to_string(width) + "x" + std::to_string(height)};
  FrameSink sink;
  sink.out_dir_ = out_dir, sink.width_ = width, sink.height_ = height;
  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) return core::Error{out_dir + ": cannot create directory: " + ec.message()};
  }
  if (!video.empty()) {
    auto v = io::Mp4Writer::open(video, width, height, fps);
    if (!v) return v.error();
    sink.video_ = std::move(v).value();
  }
  return sink;
}

core::Status FrameSink::add(int f, const std::vector<std::uint8_t>& rgba) {
  if (!out_dir_.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    const std::string path = (std::filesystem::path(out_dir_) / name).string();
    if (auto st = io::write_png(path, width_, height_, rgba); !st) return st;
  }
  if (video_) return video_->add_frame(rgba);
  return {};
}

core::Status FrameSink::finish() { return video_ ? video_->finish() : core::Status{}; }

}  // namespace flowsculpt::cli
