#include "io/user_export.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>

#include "io/video.hpp"

namespace flowsculpt::io {

namespace fs = std::filesystem;

core::Result<fs::path> claim_unique(const fs::path& dir, std::string_view stem, std::string_view ext) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return core::Error{dir.string() + ": cannot create folder: " + ec.message()};
  for (int n = 1; n < 10000; ++n) {
    std::string name(stem);
    if (n > 1) name.append(1, '-').append(std::to_string(n));
    name.append(1, '.').append(ext);
    const fs::path p = dir / name;
    const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      return p;
    }
    if (errno != EEXIST) return core::Error{p.string() + ": cannot create file: " + std::strerror(errno)};
  }
  return core::Error{dir.string() + ": no free name for " + std::string(stem) + "." + std::string(ext)};
}

std::string timestamp_stem(std::string_view prefix) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "-%Y-%m-%d-%H%M%S", &tm);
  return std::string(prefix) + buf;
}

core::Result<fs::path> save_new(const fs::path& dir, std::string_view ext,
                                const std::function<core::Status(const std::string& path)>& write) {
  auto path = claim_unique(dir, timestamp_stem(), ext);
  if (!path) return path.error();
  if (core::Status st = write(path.value().string()); !st) {
    std::error_code ec;
    fs::remove(path.value(), ec);  // the claimed name, empty or half written
    return st.error();
  }
  return path;
}

ClipRecorder::ClipRecorder(double seconds, double fps, std::size_t max_bytes, int max_width)
    : seconds_(seconds), fps_(fps), max_bytes_(max_bytes), max_width_(max_width) {}

bool ClipRecorder::due(double t) const { return seconds_ > 0 && t - last_t_ >= 1.0 / fps_ - 1e-3; }

void ClipRecorder::add(int w, int h, const std::vector<std::uint8_t>& rgba, double t) {
  last_t_ = t;
  int shift = 0;
  while ((w >> shift) > max_width_) ++shift;
  auto f = std::make_shared<Frame>();
  // Even sizes: H.264 in 4:2:0 wants them.
  f->w = (w >> shift) & ~1, f->h = (h >> shift) & ~1, f->t = t;
  if (f->w <= 0 || f->h <= 0) return;
  f->rgb.resize(std::size_t(f->w) * f->h * 3);
  const int step = 1 << shift;
  for (int y = 0; y < f->h; ++y)
    for (int x = 0; x < f->w; ++x) {
      // Box filter over the step × step source pixels.
      unsigned sum[3] = {0, 0, 0};
      for (int dy = 0; dy < step; ++dy)
        for (int dx = 0; dx < step; ++dx) {
          const std::uint8_t* s = &rgba[(std::size_t(y * step + dy) * w + std::size_t(x * step + dx)) * 4];
          sum[0] += s[0], sum[1] += s[1], sum[2] += s[2];
        }
      std::uint8_t* d = &f->rgb[(std::size_t(y) * f->w + x) * 3];
      for (int c = 0; c < 3; ++c) d[c] = std::uint8_t(sum[c] / unsigned(step * step));
    }
  bytes_ += f->rgb.size();
  frames_.push_back(std::move(f));
  while (!frames_.empty() && (bytes_ > max_bytes_ || t - frames_.front()->t > seconds_)) {
    bytes_ -= frames_.front()->rgb.size();
    frames_.pop_front();
  }
}

std::vector<std::shared_ptr<const ClipRecorder::Frame>> ClipRecorder::frames() const {
  return {frames_.begin(), frames_.end()};
}

core::Status write_clip(const std::string& path, const std::vector<std::shared_ptr<const ClipRecorder::Frame>>& frames,
                        double fps) {
  if (frames.empty()) return core::Error{path + ": nothing recorded yet"};
  const int w = frames.back()->w, h = frames.back()->h;
  auto writer = io::Mp4Writer::open(path, w, h, int(std::lround(fps)));
  if (!writer) return writer.error();
  std::vector<std::uint8_t> rgba(std::size_t(w) * h * 4);
  for (const auto& f : frames) {
    if (f->w != w || f->h != h) continue;  // the window was resized: only the newest size
    for (std::size_t k = 0, n = std::size_t(w) * h; k < n; ++k) {
      rgba[4 * k] = f->rgb[3 * k], rgba[4 * k + 1] = f->rgb[3 * k + 1], rgba[4 * k + 2] = f->rgb[3 * k + 2];
      rgba[4 * k + 3] = 255;
    }
    if (auto st = writer.value()->add_frame(rgba); !st) return st;
  }
  return writer.value()->finish();
}

}  // namespace flowsculpt::io
