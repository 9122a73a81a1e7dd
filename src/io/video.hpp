#pragma once
/// MP4 video export: RGBA8 frames in, H.264 (libx264, yuv420p) in an MP4 container out, the
/// kind of file every player, browser and editor opens.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/error.hpp"

namespace flowsculpt::io {

/// Encodes frames one by one into an MP4 file: H.264 High profile, yuv420p (BT.709, limited
/// range), constant quality (CRF 18, preset "medium"), constant frame rate, moov atom at the
/// front (+faststart) so that it streams. The file is written under a temporary name next to
/// `path` and renamed only when finish() succeeds, so a crash or an error never leaves a
/// half-written file under the final name.
///
/// Not thread safe; one writer per file. libav may print progress lines at AV_LOG_INFO; the
/// app chooses the process-wide log level.
class Mp4Writer {
 public:
  /// Opens an encoder for w x h [px] frames at `fps` frames per second. w and h must be even
  /// (yuv420p halves chroma) and in 2..16384; fps in 1..240. Errors name the file: odd or out
  /// of range sizes, no libx264 in libavcodec, folder missing or not writable.
  static core::Result<std::unique_ptr<Mp4Writer>> open(const std::string& path, int w, int h,
                                                       int fps);

  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;
  /// Calls finish() if it has not been called; its error, if any, is dropped.
  ~Mp4Writer();

  /// Encodes one frame: w*h*4 bytes of RGBA8, top row first (alpha is ignored). Frames are
  /// shown 1/fps s apart in the order added. After an error the writer is failed: later calls
  /// return the same error and finish() writes nothing.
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
  explicit Mp4Writer(std::unique_ptr<Av> av);
  std::unique_ptr<Av> av_;
};

}  // namespace flowsculpt::io
