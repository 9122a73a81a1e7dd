#pragma once
/// Video export: RGBA8 frames in; out either H.264 (libx264, yuv420p) in an MP4 container, the
/// kind of file every player, browser and editor opens, or Apple ProRes 4444 with its alpha
/// channel (FFmpeg's prores_ks, yuva444p10le) in a QuickTime .mov, the file motion designers
/// composite.
#include "core/noncopyable.hpp"
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/error.hpp"

namespace flowsculpt::io {

/// What a VideoWriter encodes.
enum class VideoFormat : std::uint8_t {
  /// H.264 High profile, yuv420p (BT.709, limited range), constant quality (CRF 18, preset
  /// "medium"), moov atom at the front (+faststart) so that it streams; MP4 container. No
  /// alpha: the frames' alpha is ignored. Needs an even width and height.
  kH264Mp4,
  /// Apple ProRes 4444 (prores_ks, profile 4444, yuva444p10le: 10-bit BT.709 limited-range
  /// colour, no chroma subsampling, plus a 16-bit alpha plane, straight, not premultiplied) in
  /// a QuickTime container: intra-only, large, lossless-looking, and what compositing apps
  /// read with alpha. Any width and height.
  kProRes4444Mov,
};

/// The format a video file name asks for: ".mov" (any case) is kProRes4444Mov, every other
/// name kH264Mp4.
VideoFormat video_format_for(const std::string& path);

/// Encodes frames one by one into a video file (see VideoFormat), constant frame rate. The
/// file is written under a temporary name next to `path` and renamed only when finish()
/// succeeds, so a crash or an error never leaves a half-written file under the final name.
///
/// Not thread safe; one writer per file. libav may print progress lines at AV_LOG_INFO; the
/// app chooses the process-wide log level.
class VideoWriter : core::NonCopyable {
 public:
  /// Opens an encoder for w x h [px] frames at `fps` frames per second. w and h in 2..16384
  /// (and even for H.264: yuv420p halves chroma); fps in 1..240. Errors name the file: odd or
  /// out of range sizes, no libx264 / prores_ks in libavcodec, folder missing or not writable.
  static core::Result<std::unique_ptr<VideoWriter>> open(
      const std::string& path, int w, int h, int fps, VideoFormat format = VideoFormat::kH264Mp4);

  /// Calls finish() if it has not been called; its error, if any, is dropped.
  ~VideoWriter();

  /// Encodes one frame: w*h*4 bytes of RGBA8 with straight alpha, top row first (H.264
  /// ignores the alpha; ProRes 4444 keeps it). Frames are shown 1/fps s apart in the order
  /// added. After an error the writer is failed: later calls return the same error and
  /// finish() writes nothing.
  core::Status add_frame(std::span<const std::uint8_t> rgba);

  /// Flushes the encoder, writes the trailer and renames the temporary file to the final
  /// path. A writer with no frames, or one that failed, writes nothing and returns an error;
  /// the temporary file is removed either way. Idempotent: later calls return the first result.
  core::Status finish();

  /// Frame width [px].
  int width() const;
  /// Frame height [px].
  int height() const;
  /// Frames accepted so far.
  std::int64_t frames() const;

 private:
  struct Av;  // libav state, kept out of this header
  explicit VideoWriter(std::unique_ptr<Av> av);
  std::unique_ptr<Av> av_;
};

/// The H.264 MP4 writer's old name (VideoWriter::open's default format).
using Mp4Writer = VideoWriter;

}  // namespace flowsculpt::io
