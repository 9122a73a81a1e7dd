#pragma once
/// Per-block spectral features for telling blowing from speech (docs/blowing.md).
///
/// Every block of block_ms (default 5 ms, ≤ 20 ms) the extractor analyses the last window_ms of signal
/// (an asymmetric window — sin² rise over 3/4, cos² fall over the last 1/4, so the newest
/// samples count most — zero-padded real FFT of at least twice the window so that the
/// autocorrelation below is not circular). All lengths are in milliseconds and all bands in
/// Hz, so the features mean the same at any sample rate (bands above 0.45·rate are cut there).
///
///  level_db        band power 60 Hz..7 kHz of the window, mean square [dBFS]: a full-scale
///                  sine reads −3 dB.
///  flatness        spectral flatness (geometric / arithmetic mean of the power spectrum)
///                  over the band, 0..1: 1 for white noise, small for coloured noise too.
///  local_flatness  the same in 400 Hz sub-bands from 60 Hz to 4 kHz, each with its linear
///                  trend of log power removed, energy-weighted: a noise spectrum of any
///                  colour or tilt reads ≈ 0.5 (chi-square periodogram bins), a harmonic one
///                  (voiced speech, singing) far less, its energy being in peaks.
///  high_ratio      power above 3 kHz / band power: sibilants (/s/, /ʃ/) read > 0.5; breath
///                  and blow turbulence on a microphone is mostly low-frequency.
///  low_ratio       power below 200 Hz / band power (rumble; a near-mic breath reads high).
///  zcr             zero crossings of the block per second [1/s].
///  harmonicity     pitch strength 0..1: the largest cepstral peak at quefrencies 1/400..1/70 s
///                  of the log power spectrum in 60 Hz..2 kHz after its linear trend is
///                  removed, normalized so that a pure harmonic ripple reads 1 and a noise
///                  periodogram ~0.1–0.25. The log takes the spectral envelope out and the
///                  detrend the tilt, so low-pass noise (breath near 100 Hz, brown noise)
///                  reads as low as white noise; voiced speech and singing read high. The
///                  noise set by set_noise() is subtracted from the spectrum first.
///  spectral_change_db  RMS difference [dB] of the spectral shape against the window 3 blocks
///                  (15 ms at the default block) earlier: 12 log-spaced band levels (60 Hz..7 kHz, each floored 30 dB
///                  below the loudest) minus their mean. A blow's shape is steady while it
///                  swells; speech changes shape from phone to phone.
///  pitch_hz        the lag of that peak as a frequency [Hz] (0 when harmonicity is 0).
///  centroid_hz     spectral centroid over the band [Hz]: a soft blow's hiss reads 2–3.5 kHz,
///                  an /s/ 5 kHz and more (at 16 kHz and up).
///  band_power      mean square power of each of the kBands log-spaced bands that spectral
///                  change uses (unfloored): what the detector's per-band noise floor tracks.
#include "core/noncopyable.hpp"
#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace flowsculpt::input::audio {

/// Analysis lengths and bands.
struct FeatureParams {
  float block_ms = 5.0f;  ///< hop: one feature vector per block [ms], 2..20
  float window_ms = 64.0f;  ///< analysis window ending at the block's end [ms], ≥ block_ms, ≤ 100
};

/// Log-spaced bands (60 Hz .. min(7 kHz, 0.45·rate)) of spectral change and band_power.
inline constexpr int kBands = 12;
/// Lower edge of band b (b = kBands: the top edge) at `rate` [Hz].
float band_edge_hz(int b, int rate);

/// One block's features (see the file comment for each one's definition).
struct BlockFeatures {
  float level_db = -120.0f;
  float flatness = 0.0f;
  float local_flatness = 0.0f;
  float high_ratio = 0.0f;
  float low_ratio = 0.0f;
  float zcr = 0.0f;
  float harmonicity = 0.0f;
  float pitch_hz = 0.0f;
  float spectral_change_db = 0.0f;
  float centroid_hz = 0.0f;
  std::array<float, kBands> band_power{};
};

/// Turns fixed blocks of mono samples into BlockFeatures. Allocates only when constructed;
/// process() is deterministic (same blocks → same bits). Not thread-safe per instance;
/// separate instances may run on separate threads (FFTW plans are made under a lock).
class FeatureExtractor : core::NonCopyable {
 public:
  /// rate [Hz] ≥ 8000; params as documented (FS_ASSERT on a bad value: validate first).
  FeatureExtractor(int rate, FeatureParams params);
  ~FeatureExtractor();
  FeatureExtractor(FeatureExtractor&&) noexcept;
  FeatureExtractor& operator=(FeatureExtractor&&) noexcept;

  int rate() const;
  /// Samples per block: round(block_ms · rate / 1000).
  std::size_t block_size() const;
  /// Features of the window ending with `block` (exactly block_size() samples).
  BlockFeatures process(std::span<const float> block);
  /// Forgets the signal history (the next window starts from silence).
  void reset();
  /// The noise power per band (the detector's floor, mean square as band_power): from the
  /// next block on, harmonicity is measured on the spectrum with 1.5 × that noise subtracted
  /// (spectral subtraction, Boll 1979), so that a voice over a fan or running water still reads
  /// voiced. All zeros (the default): nothing is subtracted.
  void set_noise(const std::array<float, kBands>& band_noise);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flowsculpt::input::audio
