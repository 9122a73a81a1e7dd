#pragma once
/// The microphone as a music source for the modulation matrix (sketch3d/modulation.hpp,
/// ModSource::kMicLevel … kMicHigh): the level and three bands of each block, from the FFT
/// features the blow detector computes anyway (features.hpp), as values in [0, 1].
///
///   level = map(level_db)                       (60 Hz..7 kHz)
///   low   = map(level_db + 10·log10(low_ratio))   (below 200 Hz)
///   high  = map(level_db + 10·log10(high_ratio))  (above 3 kHz)
///   mid   = map(level_db + 10·log10(1 − low_ratio − high_ratio))  (200 Hz..3 kHz)
/// with map(dB) = (dB + 60) / 60 clamped to [0, 1]: −60 dBFS and below read 0, full scale 1.
/// MusicMeter then smooths them like a VU meter (fast up, slow down), so a beat reads as a
/// pulse and not as 5 ms flicker.
#include <array>

#include "input/audio/features.hpp"

namespace flowsculpt::input::audio {

/// level, low, mid, high, each in [0, 1] (the order of Command::audio).
using MusicLevels = std::array<float, 4>;

/// The unsmoothed levels of one block (see the file comment).
MusicLevels music_levels(const BlockFeatures& f);

/// One-pole smoothing of music_levels(): rises with time constant `attack_s`, falls with
/// `release_s` [s]. Deterministic: the same blocks give the same values.
class MusicMeter {
 public:
  explicit MusicMeter(float attack_s = 0.01f, float release_s = 0.15f)
      : attack_s_(attack_s), release_s_(release_s) {}
  /// Takes one block of `block_s` seconds; returns the smoothed levels.
  const MusicLevels& update(const BlockFeatures& f, float block_s);
  const MusicLevels& levels() const { return levels_; }

 private:
  float attack_s_, release_s_;
  MusicLevels levels_{};
};

}  // namespace flowsculpt::input::audio
