#pragma once
/// Where a user's exports go and how they are named, and the rolling clip behind "MP4 of the
/// last N seconds". Files go where a Linux desktop user looks for them — the XDG user
/// directories (Pictures, Videos, Documents, from $XDG_CONFIG_HOME/user-dirs.dirs) — under
/// names with the date and time that never overwrite a file (a name is claimed with O_EXCL
/// before anything is written).
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "io/xdg.hpp"

namespace flowsculpt::io {

/// Creates `dir` and claims `dir/stem.ext`, else `dir/stem-2.ext`, `-3`, ... with an exclusive
/// create, so an existing file is never replaced; returns the claimed (empty) file's path.
core::Result<std::filesystem::path> claim_unique(const std::filesystem::path& dir, std::string_view stem,
                                                 std::string_view ext);

/// "flowsculpt-2026-12-12-203015" in local time.
std::string timestamp_stem(std::string_view prefix = "flowsculpt");

/// Claims a new `dir/<timestamp_stem()>[-N].ext` (claim_unique) and lets `write` fill it;
/// when `write` fails the claimed name is removed again. Returns the written path.
core::Result<std::filesystem::path> save_new(const std::filesystem::path& dir, std::string_view ext,
                                             const std::function<core::Status(const std::string& path)>& write);

/// The last `seconds` of the window, captured at `fps` (frames are RGB8; wider than
/// `max_width` pixels they are halved, as often as needed). Memory is bounded by
/// `max_bytes`: older frames go first.
class ClipRecorder {
 public:
  struct Frame {
    int w = 0, h = 0;
    std::vector<std::uint8_t> rgb;
    double t = 0;  ///< wall time [s]
  };
  ClipRecorder(double seconds, double fps, std::size_t max_bytes, int max_width = 1280);
  /// A frame is wanted at wall time `t` (at most fps a second).
  bool due(double t) const;
  /// Adds a frame given as RGBA8 top row first (the alpha is dropped).
  void add(int w, int h, const std::vector<std::uint8_t>& rgba, double t);
  /// The frames kept now (shared with the recorder: the copy is cheap; frames are immutable).
  std::vector<std::shared_ptr<const Frame>> frames() const;
  double seconds() const { return seconds_; }
  double fps() const { return fps_; }
  void clear() { frames_.clear(), bytes_ = 0; }

 private:
  double seconds_, fps_;
  std::size_t max_bytes_;
  int max_width_;
  double last_t_ = -1e300;
  std::size_t bytes_ = 0;
  std::deque<std::shared_ptr<const Frame>> frames_;
};

/// Encodes `frames` (all of one size: frames of another size than the newest are skipped) to
/// an H.264 MP4 at `fps`.
core::Status write_clip(const std::string& path, const std::vector<std::shared_ptr<const ClipRecorder::Frame>>& frames,
                        double fps);

}  // namespace flowsculpt::io
