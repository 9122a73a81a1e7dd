#include "frame_sink.hpp"

#include <cstdio>
#include <filesystem>

#include "core/json_reader.hpp"

namespace flowsculpt::cli {

core::Result<std::optional<BackgroundOption>> background_override(bool alpha,
                                                                  const std::string& text) {
  if (alpha && !text.empty())
    return core::Error{"--alpha: the background is transparent; leave out --background"};
  BackgroundOption bg;
  if (alpha) {
    bg.color = {0, 0, 0, 0};  // premultiplied transparent black
    return std::optional(bg);
  }
  if (text.empty()) return std::optional<BackgroundOption>();
  if (text[0] == '#') {
    const auto comma = text.find(',');
    const std::string top = text.substr(0, comma);
    if (!core::json::hex_color(top, bg.color) ||
        (comma != std::string::npos &&
         !core::json::hex_color(std::string_view(text).substr(comma + 1), bg.backdrop.bottom)))
      return core::Error{"--background: expected #rrggbb, #rrggbbaa, a gradient #top,#bottom or "
                         "an image file, got \"" + core::json::printable(text, 80) + "\""};
    if (comma != std::string::npos) bg.backdrop.kind = core::Backdrop::Kind::kGradient;
    return std::optional(bg);
  }
  auto image = io::read_image(text);
  if (!image) return core::Error{"--background: cannot read image: " + image.error().message};
  bg.color = core::View2D{}.background;  // under the image's transparent parts
  bg.backdrop = {core::Backdrop::Kind::kImage, {0, 0, 0, 255}, text};
  bg.image = std::make_shared<const io::Image>(std::move(image).value());
  return std::optional(bg);
}

core::Result<FrameSink> FrameSink::open(const std::string& out_dir, const std::string& video,
                                        int width, int height, int fps, bool alpha) {
  const io::VideoFormat format = io::video_format_for(video);
  if (!video.empty() && alpha && format != io::VideoFormat::kProRes4444Mov)
    return core::Error{"--alpha: an MP4 (H.264) video has no alpha channel; give --video "
                       "FILE.mov (ProRes 4444 with alpha) or PNG frames with --out"};
  if (!video.empty() && format == io::VideoFormat::kH264Mp4 && (width % 2 || height % 2))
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
    auto v = io::VideoWriter::open(video, width, height, fps, format);
    if (!v) return v.error();
    sink.video_ = std::move(v).value();
  }
  return sink;
}

core::Status FrameSink::add(int f, const std::vector<std::uint8_t>& rgba) {
  straight_.assign(rgba.begin(), rgba.end());
  io::unpremultiply(straight_);
  if (!out_dir_.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    const std::string path = (std::filesystem::path(out_dir_) / name).string();
    if (auto st = io::write_png(path, width_, height_, straight_); !st) return st;
  }
  if (video_) return video_->add_frame(straight_);
  return {};
}

core::Status FrameSink::finish() { return video_ ? video_->finish() : core::Status{}; }

}  // namespace flowsculpt::cli
