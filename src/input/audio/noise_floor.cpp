#include "input/audio/noise_floor.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace flowsculpt::input::audio {

NoiseFloor::NoiseFloor(double block_s, double window_s, int subwindows, double smoothing_s,
                       float min_power, float gate_db, double mean_s)
    : gate_(std::pow(10.0f, gate_db / 10.0f)), min_power_(min_power) {
  FS_ASSERT(block_s > 0.0 && window_s > 0.0 && subwindows >= 1 && min_power > 0.0f,
            "NoiseFloor needs a positive block, window and floor and a sub-window");
  alpha_ = smoothing_s > 0.0 ? std::exp(-block_s / smoothing_s) : 0.0;
  mean_alpha_ = mean_s > 0.0 ? std::exp(-block_s / mean_s) : 0.0;
  sub_len_ = std::max<std::size_t>(1, std::size_t(std::lround(window_s / subwindows / block_s)));
  ring_.resize(std::size_t(subwindows));
  reset();
}

void NoiseFloor::reset() {
  smooth_.fill(0.0f);
  sub_min_.fill(0.0f);
  current_.fill(min_power_);
  mean_ = current_;
  frozen_ = current_;
  in_sub_ = ring_pos_ = ring_filled_ = blocks_ = 0;
  held_ = false;
}

void NoiseFloor::hold(bool on) {
  if (on && !held_) frozen_ = mean_;
  held_ = on;
}

void NoiseFloor::update(const Bands& power) {
  const float a = float(alpha_);
  for (int b = 0; b < kBands; ++b) {
    const std::size_t i = std::size_t(b);
    smooth_[i] = blocks_ == 0 ? power[i] : a * smooth_[i] + (1.0f - a) * power[i];
    sub_min_[i] = in_sub_ == 0 ? smooth_[i] : std::min(sub_min_[i], smooth_[i]);
  }
  ++blocks_;
  if (++in_sub_ == sub_len_) {  // a sub-window is complete: it joins the ring
    ring_[ring_pos_] = sub_min_;
    ring_pos_ = (ring_pos_ + 1) % ring_.size();
    ring_filled_ = std::min(ring_filled_ + 1, ring_.size());
    in_sub_ = 0;
  }
  for (int b = 0; b < kBands; ++b) {
    const std::size_t i = std::size_t(b);
    float m = in_sub_ > 0 ? sub_min_[i] : smooth_[i];
    for (std::size_t k = 0; k < ring_filled_; ++k) m = std::min(m, ring_[k][i]);
    current_[i] = std::max(min_power_, m);
    // The mean over the blocks near the minimum (the first block starts it).
    const float am = blocks_ == 1 ? 0.0f : float(mean_alpha_);
    if (power[i] <= gate_ * current_[i]) mean_[i] = am * mean_[i] + (1.0f - am) * power[i];
    mean_[i] = std::max(mean_[i], current_[i]);
  }
}

float band_snr_db(const NoiseFloor::Bands& power, const NoiseFloor::Bands& floor, float cap_db,
                  int first, int last) {
  const double cap = std::pow(10.0, double(cap_db) / 10.0);
  double sum = 0.0;
  for (int b = first; b < last; ++b)
    sum += std::min(cap, double(power[std::size_t(b)]) / double(floor[std::size_t(b)]));
  return float(10.0 * std::log10(std::max(sum / double(std::max(1, last - first)), 1e-12)));
}

}  // namespace flowsculpt::input::audio
