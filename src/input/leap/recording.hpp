#pragma once
/// LeapJS playback recordings (`{"metadata": {...}, "frames": [...]}`, protocol v6), frame
/// sources and paced playback.
///
/// A source yields frames with their device timestamps; a MessageSource yields raw text
/// messages (a WebSocket client delivers each text message as a std::string) and
/// MessageFrameSource turns them into frames, counting refused ones. Playback paces a source
/// at its own timing through an injected Clock, so tests never sleep.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "input/leap/frame.hpp"

namespace flowsculpt::input::leap {

/// A recording read into memory.
struct Recording {
  std::vector<LeapFrame> frames;  ///< the frame objects, in file order
  /// Index in the file's "frames" array of each entry of `frames` (for messages).
  std::vector<std::size_t> file_index;
  std::size_t skipped = 0;            ///< non-object entries (playback metadata), skipped
  std::int64_t declared_frames = -1;  ///< metadata.frames, -1 when absent
};

/// Bounds on a recording file.
struct RecordingLimits {
  std::size_t max_file_bytes = std::size_t(512) << 20;  ///< 512 MiB
  std::size_t max_frames = 1000000;
  /// JSON values (numbers, strings, arrays, ...) in the file; bounds the parsed tree (of the
  /// order of 150 bytes a value). Real recordings hold one value per 11 bytes, so every real
  /// file up to max_file_bytes fits.
  std::size_t max_values = std::size_t(64) << 20;
  FrameLimits frame;  ///< each frame (its size limit does not apply: the file's does)
};

/// Parses recording text with the strict positioned reader of every user-written file
/// (core/json_reader.hpp). Frame entries that are not objects are skipped (counted); a frame
/// object that fails validation makes the whole recording an error. Every error is one line
/// "NAME:LINE:COL: FIELD: what", e.g. "gun.json:3:1207: frames[12].hands[0].palmPosition: not
/// finite", at the offending value (or the object that lacks a key).
core::Result<Recording> parse_recording(std::string_view text, std::string_view name,
                                        const RecordingLimits& limits = {});
/// Reads and parses the file at `path` (at most limits.max_file_bytes); errors name the file
/// ("PATH: cannot open file: No such file or directory").
core::Result<Recording> load_recording(const std::string& path, const RecordingLimits& limits = {});

/// Collects live messages and writes them as a recording in the same format (the raw frame
/// text is kept, so every field the service sent survives). Bounded by `max_bytes`: frames
/// beyond it are dropped and counted.
class Recorder {
 public:
  explicit Recorder(std::size_t max_bytes = std::size_t(256) << 20) : max_bytes_(max_bytes) {}
  /// Keeps `message` when it parses as a frame; returns whether it was kept. Refused
  /// messages are counted in drops() (kTooLarge also for the recorder's own byte bound).
  bool add(std::string_view message, const FrameLimits& limits = {});
  std::size_t size() const { return frames_.size(); }
  const DropCounter& drops() const { return drops_; }
  /// The recording text: {"metadata":{"formatVersion":1,"generatedBy":"flowsculpt",
  /// "protocolVersion":6,"frames":N},"frames":[...]} (write it with core::write_file_atomic).
  std::string to_json() const;

 private:
  std::size_t max_bytes_;
  std::size_t bytes_ = 0;
  std::vector<std::string> frames_;
  DropCounter drops_;
};

/// Anything that yields frames in order: a recording, a live connection.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame, or nullopt at the end of the stream.
  virtual std::optional<LeapFrame> next() = 0;
};

/// Anything that yields raw text messages: the seam for the WebSocket client (each received
/// text message is one std::string).
class MessageSource {
 public:
  virtual ~MessageSource() = default;
  /// The next message, or nullopt when the connection closed.
  virtual std::optional<std::string> next() = 0;
};

/// Frames from a MessageSource: each message is parsed; refused ones are counted in drops()
/// and skipped (never a crash, never unbounded memory: parse_frame's limits).
class MessageFrameSource final : public FrameSource {
 public:
  explicit MessageFrameSource(MessageSource& messages, FrameLimits limits = {})
      : messages_(messages), limits_(limits) {}
  std::optional<LeapFrame> next() override;
  const DropCounter& drops() const { return drops_; }
  /// Messages that parsed as frames.
  std::uint64_t accepted() const { return accepted_; }

 private:
  MessageSource& messages_;
  FrameLimits limits_;
  DropCounter drops_;
  std::uint64_t accepted_ = 0;
};

/// The frames of a Recording, in order.
class RecordingSource final : public FrameSource {
 public:
  explicit RecordingSource(const Recording& recording) : rec_(recording) {}
  std::optional<LeapFrame> next() override;

 private:
  const Recording& rec_;
  std::size_t i_ = 0;
};

/// Time for paced playback; injected so tests run without sleeping.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Monotonic time [µs] since an arbitrary origin.
  virtual std::int64_t now_us() = 0;
  /// Returns at or after `t_us` (immediately when it has passed).
  virtual void sleep_until_us(std::int64_t t_us) = 0;
};

/// std::chrono::steady_clock and std::this_thread::sleep_until.
class SteadyClock final : public Clock {
 public:
  std::int64_t now_us() override;
  void sleep_until_us(std::int64_t t_us) override;
};

/// How Playback releases frames.
enum class Pacing : std::uint8_t {
  kAsFastAsPossible,  ///< no waiting
  kOwnTiming,         ///< frame k is released at start + (timestamp_k − timestamp_0)
};

/// Paces a FrameSource. With kOwnTiming a frame whose timestamp goes backwards, or jumps
/// more than `max_gap_us` ahead, is released at once (the schedule restarts from it), so a
/// bad timestamp never stalls playback.
class Playback {
 public:
  Playback(FrameSource& source, Pacing pacing, Clock& clock, std::int64_t max_gap_us = 2'000'000)
      : src_(source), pacing_(pacing), clock_(clock), max_gap_us_(max_gap_us) {}
  /// The next frame, after waiting for its time; nullopt at the end.
  std::optional<LeapFrame> next();

 private:
  FrameSource& src_;
  Pacing pacing_;
  Clock& clock_;
  std::int64_t max_gap_us_;
  bool started_ = false;
  std::int64_t wall0_ = 0, ts0_ = 0, last_ts_ = 0;
};

}  // namespace flowsculpt::input::leap
