#pragma once
/// The live microphone (PortAudio) feeding the blow detector ([seed001 §4.5.2]).
///
/// Threads: PortAudio's callback only copies samples (mixed to mono) into a lock-free SPSC
/// ring (ring_buffer.hpp) — it never allocates, locks or waits. A worker thread drains the
/// ring in fixed blocks of block_ms, runs the BlowDetector and publishes the strength through
/// atomics, so the studio's UI or simulation thread reads strength() at any time without
/// waiting. A device that fails to open, or stops or goes silent while running (unplugged),
/// becomes a status with a message naming the device; the strength then reads 0 and the app
/// goes on without blowing.
///
///   auto mic = MicSource::open({.device = "USB"});          // or {} for the default device
///   if (!mic) show(mic.error().message);                   // "audio: no input device ..."
///   ... each frame: float s = mic.value()->strength();     // [0, strength_factor]
///       if (mic.value()->status().state == MicState::kFailed) show(status().message) once
#include "core/noncopyable.hpp"
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "core/error.hpp"
#include "input/audio/blow_detector.hpp"
#include "input/audio/music_levels.hpp"
#include "input/audio/ring_buffer.hpp"

namespace flowsculpt::input::audio {

/// An audio input device as PortAudio lists it.
struct InputDevice {
  int index = -1;             ///< PortAudio device index
  std::string name;           ///< "<host API>: <device name>"
  int channels = 0;           ///< most input channels
  double default_rate = 0.0;  ///< [Hz]
  bool is_default = false;    ///< the host's default input
};

/// Every device with input channels. Error: PortAudio cannot start ("audio: ...").
core::Result<std::vector<InputDevice>> list_input_devices();

struct MicOptions {
  /// "" the default input; digits: a device index of list_input_devices(); otherwise the
  /// first device whose name contains this text (case-insensitive).
  std::string device;
  int rate = 0;       ///< sample rate [Hz]; 0: the device's default (≥ 8000)
  BlowParams params;  ///< detector parameters (validate() must pass)
  /// Called on the worker thread after every block (may be empty). Must not block long.
  std::function<void(const BlowFrame&)> on_frame;
  /// Called on the worker thread with every block's samples before it is analysed (may be
  /// empty; `flowsculpt blow --calibrate --mic` records with it). Must not block long.
  std::function<void(std::span<const float>)> on_samples;
};

enum class MicState : std::uint8_t { kRunning, kFailed, kStopped };

struct MicStatus {
  MicState state = MicState::kStopped;
  std::string message;        ///< why it failed, naming the device (empty when running)
  std::uint64_t dropped = 0;  ///< samples lost because the worker fell behind
  std::uint64_t blocks = 0;   ///< blocks analysed
};

class MicSource : core::NonCopyable {
 public:
  /// Opens and starts the device. Errors name the device: "audio: no input device matches
  /// \"USB\" (3 devices: ...)", "audio: <device>: 96000 Hz is not supported: ...".
  static core::Result<std::unique_ptr<MicSource>> open(const MicOptions& options);
  ~MicSource();  // stops the stream and the worker

  /// Latest smoothed strength × strength factor; 0 unless running. Any thread.
  float strength() const { return strength_.load(std::memory_order_relaxed); }
  /// The latest smoothed music levels (level, low, mid, high in [0, 1]; music_levels.hpp),
  /// zeros unless running. Any thread.
  MusicLevels music() const {
    MusicLevels m;
    for (std::size_t k = 0; k < m.size(); ++k) m[k] = music_[k].load(std::memory_order_relaxed);
    return m;
  }
  /// Whether the last block was a blow. Any thread.
  bool blowing() const { return blowing_.load(std::memory_order_relaxed); }
  /// Changes the user strength factor (0..10) from the next block on. Any thread.
  void set_strength_factor(float factor) { factor_.store(factor, std::memory_order_relaxed); }
  /// Running, or failed with a message. Any thread (takes a short lock, never in the callback).
  MicStatus status() const;
  const std::string& device_name() const { return device_name_; }
  int rate() const { return rate_; }

  struct Impl;  // PortAudio stream and callback (mic_source.cpp)

 private:
  MicSource() = default;
  void run_worker();
  void fail(const std::string& why);

  std::unique_ptr<Impl> impl_;
  std::string device_name_;
  int rate_ = 0;
  MicOptions options_;
  std::unique_ptr<SpscRing> ring_;
  std::atomic<float> strength_{0.0f}, factor_{1.0f};
  std::array<std::atomic<float>, 4> music_{};
  std::atomic<bool> blowing_{false}, stop_{false};
  std::atomic<std::uint64_t> blocks_{0};
  mutable std::mutex status_mutex_;
  MicState state_ = MicState::kStopped;
  std::string message_;
  std::thread worker_;
};

}  // namespace flowsculpt::input::audio
