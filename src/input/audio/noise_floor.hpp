#pragma once
/// A per-band noise floor by minimum statistics (Martin 2001, "Noise power spectral density
/// estimation based on optimal smoothing and minimum statistics"), simplified: each band's
/// power is smoothed over smoothing_s, and the floor is the smallest smoothed value of the
/// last window_s, kept as the minima of `subwindows` sub-windows (Martin's U × V search, so
/// that nothing is sorted and memory is fixed). A quieter sound becomes floor at once; a
/// louder stationary one within window_s + window_s / subwindows.
///
/// The minimum lies below the noise's mean by an amount that depends on how much the band
/// fluctuates (a few dB in a wide band, 10 dB in a narrow one with a tonal room in it), so the
/// floor reported is, as in minima-controlled recursive averaging (Cohen & Berdugo 2002), the
/// mean of the band's power over the blocks within gate_db of that minimum (time constant
/// mean_s): about the mean noise power, whatever its fluctuation, while louder sounds do not
/// enter it.
///
/// hold(true) freezes the floor that floor() reports (a blow must not become its own floor);
/// the search goes on underneath, so that when the hold ends the floor is the minimum of what
/// was heard meanwhile — after a blow that was really a new noise, that noise.
#include <array>
#include <cstddef>
#include <vector>

#include "input/audio/features.hpp"

namespace flowsculpt::input::audio {

class NoiseFloor {
 public:
  using Bands = std::array<float, kBands>;

  /// block_s: the block length [s]; window_s > 0; subwindows ≥ 1; min_power > 0 is the
  /// smallest floor of a band (digital silence).
  NoiseFloor(double block_s, double window_s, int subwindows, double smoothing_s, float min_power,
             float gate_db = 10.0f, double mean_s = 0.15);

  /// Learns one block's band powers.
  void update(const Bands& power);
  /// Freezes (true) or releases (false) the reported floor.
  void hold(bool on);
  bool held() const { return held_; }
  /// The floor per band [mean square]; before the first update, min_power.
  const Bands& floor() const { return held_ ? frozen_ : mean_; }
  /// The minimum the search says now, held or not.
  const Bands& minimum() const { return current_; }
  void reset();

 private:
  double alpha_ = 0.0, mean_alpha_ = 0.0;
  float gate_ = 10.0f;
  std::size_t sub_len_ = 1;
  float min_power_ = 1e-12f;
  Bands smooth_{}, sub_min_{}, current_{}, mean_{}, frozen_{};
  std::vector<Bands> ring_;  // minima of the last sub-windows
  std::size_t in_sub_ = 0, ring_pos_ = 0, ring_filled_ = 0, blocks_ = 0;
  bool held_ = false;
};

/// 10·log10 of the mean over bands of power / floor, each ratio capped at cap_db [dB]: 0 for
/// a block at the floor in every band, X (≤ cap_db) for one X dB above it in every band; a
/// sound in a few bands that are otherwise quiet counts although it is quieter than the noise
/// in other bands, but one band alone (a bed with nothing in it, then anything) reads at most
/// cap_db − 10·log10(bands). `first` and `last` bound the bands used ([first, last)).
float band_snr_db(const NoiseFloor::Bands& power, const NoiseFloor::Bands& floor, float cap_db,
                  int first = 0, int last = kBands);

}  // namespace flowsculpt::input::audio
