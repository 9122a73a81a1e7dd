#include "input/audio/blow_detector.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>

namespace flowsculpt::input::audio {

namespace {

core::Status range(const char* name, float v, float lo, float hi) {
  if (!(v >= lo && v <= hi)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "blow detector: %s must be in [%g, %g], got %g", name,
                  double(lo), double(hi), double(v));
    return core::Error{buf};
  }
  return {};
}

}  // namespace

core::Status validate(const BlowParams& p) {
  const float checks[][3] = {
      {p.features.block_ms, 2.0f, 20.0f},
      {p.features.window_ms, p.features.block_ms, 100.0f},
      {p.calibration_s, 0.1f, 10.0f},
      {p.floor_rise_db_per_s, 0.0f, 20.0f},
      {p.floor_min_db, -120.0f, 0.0f},
      {p.on_snr_db, 0.0f, 60.0f},
      {p.off_snr_db, 0.0f, p.on_snr_db},
      {p.full_snr_db, p.off_snr_db + 1e-3f, 100.0f},
      {p.max_harmonicity, 0.0f, 1.0f},
      {p.voiced_harmonicity, p.max_harmonicity, 1.0f},
      {p.voiced_flatness, 0.0f, p.min_local_flatness},
      {p.min_local_flatness, 0.0f, 1.0f},
      {p.max_high_ratio, 0.0f, 1.0f},
      {float(p.onset_blocks), 1.0f, 20.0f},
      {float(p.voiced_onset_blocks), float(p.onset_blocks), 100.0f},
      {p.voiced_hold_s, 0.0f, 5.0f},
      {p.voiced_margin_db, 0.0f, 60.0f},
      {p.max_change_db, 0.0f, 100.0f},
      {float(p.speech_window), 1.0f, 64.0f},
      {float(p.speech_votes), 1.0f, float(p.speech_window)},
      {p.sustain_flatness, 0.0f, p.min_local_flatness},
      {float(p.release_blocks), 1.0f, 15.0f},
      {float(p.young_blocks), 0.0f, 64.0f},
      {float(p.young_rough_blocks), 1.0f, 64.0f},
      {float(p.steady_blocks), 0.0f, 20.0f},
      {p.smoothing_s, 0.0f, 5.0f},
      {p.strength_factor, 0.0f, 10.0f},
  };
  const char* names[] = {
      "block_ms",         "window_ms",          "calibration_s",       "floor_rise_db_per_s",
      "floor_min_db",     "on_snr_db",          "off_snr_db",          "full_snr_db",
      "max_harmonicity",  "voiced_harmonicity", "voiced_flatness",     "min_local_flatness",
      "max_high_ratio",   "onset_blocks",       "voiced_onset_blocks", "voiced_hold_s",
      "voiced_margin_db", "max_change_db",      "speech_window",       "speech_votes",
      "sustain_flatness", "release_blocks",     "young_blocks",        "young_rough_blocks",
      "steady_blocks",    "smoothing_s",        "strength_factor"};
  for (std::size_t i = 0; i < std::size(names); ++i)
    if (auto s = range(names[i], checks[i][0], checks[i][1], checks[i][2]); !s) return s;
  return {};
}

BlowDetector::BlowDetector(int rate, const BlowParams& params)
    : params_(params), features_(rate, params.features) {
  FS_ASSERT(validate(params).ok(), "BlowDetector needs valid BlowParams");
  calibration_blocks_ =
      std::max<std::size_t>(1, std::size_t(std::lround(params.calibration_s / block_seconds())));
  calibration_.reserve(calibration_blocks_);
  sorted_.reserve(calibration_blocks_);
  set_smoothing(params.smoothing_s);
  reset();
}

void BlowDetector::set_strength_factor(float factor) {
  params_.strength_factor = std::clamp(factor, 0.0f, 10.0f);
}

void BlowDetector::set_smoothing(float seconds) {
  params_.smoothing_s = std::clamp(seconds, 0.0f, 5.0f);
  alpha_ = params_.smoothing_s > 0.0f
               ? float(1.0 - std::exp(-block_seconds() / double(params_.smoothing_s)))
               : 1.0f;
}

void BlowDetector::reset() {
  features_.reset();
  calibration_.clear();
  blocks_ = 0;
  floor_db_ = params_.floor_min_db;
  run_ = misses_ = 0;
  blow_blocks_ = young_rough_ = 0;
  last_voiced_ = -1e9;
  voiced_bits_ = 0;
  for (float& l : levels_) l = 0.0f;  // loud: the first blocks never skip the change test
  level_pos_ = 0;
  fail_bits_ = 0;
  voiced_level_ = -200.0f;
  blowing_ = false;
  smooth_ = 0.0f;
}

BlowFrame BlowDetector::process(std::span<const float> block) {
  const BlowParams& p = params_;
  BlowFrame f;
  f.features = features_.process(block);
  ++blocks_;
  const double dt = block_seconds();
  f.t = double(blocks_) * dt;
  const float level = f.features.level_db;

  // Noise floor: calibration percentile, then tracking (the block is judged against the
  // floor from before it; the floor then learns from it).
  if (calibration_.size() < calibration_blocks_) {
    calibration_.push_back(level);
    sorted_.assign(calibration_.begin(), calibration_.end());
    const std::size_t k = sorted_.size() / 5;
    std::nth_element(sorted_.begin(), sorted_.begin() + std::ptrdiff_t(k), sorted_.end());
    floor_db_ = std::max(p.floor_min_db, sorted_[k]);
  }
  f.floor_db = floor_db_;
  f.snr_db = level - floor_db_;

  const BlockFeatures& x = f.features;
  const bool loud = f.snr_db >= p.on_snr_db;
  f.voiced =
      loud && (x.harmonicity >= p.voiced_harmonicity || x.local_flatness < p.voiced_flatness);
  // Spectral change compares with 3 blocks back: meaningless when a new, louder sound has
  // come in since (that block was ≥ 6 dB quieter).
  const bool comparable = level <= levels_[(level_pos_ + 1) % 4] + 6.0f;
  levels_[level_pos_] = level;
  level_pos_ = (level_pos_ + 1) % 4;
  const bool steady = !comparable || x.spectral_change_db <= p.max_change_db;
  f.candidate = loud && x.harmonicity <= p.max_harmonicity &&
                x.local_flatness >= p.min_local_flatness && x.high_ratio <= p.max_high_ratio &&
                steady;
  voiced_bits_ = (voiced_bits_ << 1) | std::uint64_t(f.voiced);
  if (f.voiced) {
    voiced_level_ =
        f.t - last_voiced_ <= double(p.voiced_hold_s) ? std::max(voiced_level_, level) : level;
    last_voiced_ = f.t;
  }
  // Voiced blocks among the last speech_window blocks (≤ 64).
  const std::uint64_t mask =
      p.speech_window >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << p.speech_window) - 1;
  // Only blocks since the blow began vote: voicing that the blow has drowned out (someone
  // stopped talking as the blow started) is no evidence against it.
  const std::uint64_t since =
      blow_blocks_ >= 63 ? ~std::uint64_t{0} : (std::uint64_t{1} << (blow_blocks_ + 1)) - 1;
  const int recent_voiced = std::popcount(voiced_bits_ & mask & since);

  if (!blowing_) {
    // Recent voicing at a level like this block's: the speaker may be talking.
    const bool after_voice =
        f.t - last_voiced_ <= double(p.voiced_hold_s) && level < voiced_level_ + p.voiced_margin_db;
    // Away from speech, a block that is noise-like and steady but misses a candidate
    // threshold (the local flatness of low-pass noise scatters around 0.45) pauses the run
    // instead of restarting it. Near speech every miss restarts it.
    const bool pause = f.t - last_voiced_ > double(p.voiced_hold_s) && loud && !f.voiced &&
                       steady && x.local_flatness >= p.sustain_flatness &&
                       x.high_ratio <= p.max_high_ratio;
    run_ = f.candidate ? run_ + 1 : pause ? run_ : 0;
    const bool calibrated = 2 * calibration_.size() >= calibration_blocks_;
    if (calibrated && run_ >= (after_voice ? p.voiced_onset_blocks : p.onset_blocks)) {
      blowing_ = true;
      blow_blocks_ = 0;
      young_rough_ = 0;
      misses_ = 0;
      fail_bits_ = 0;
    }
  } else {
    ++blow_blocks_;
    const bool young = blow_blocks_ < p.young_blocks;
    if (young && x.local_flatness < p.min_local_flatness) ++young_rough_;
    if (recent_voiced >= (young ? 1 : p.speech_votes)) {
      // Speech veto: voicing keeps coming back (in a young blow, once: the noise was the
      // consonant before a vowel).
      blowing_ = false, run_ = 0;
    } else if ((blow_blocks_ < p.steady_blocks && !steady) ||
               (young && young_rough_ >= p.young_rough_blocks)) {
      // A young blow that changes its spectral shape at once (a plosive burst turning into
      // aspiration) or whose flatness keeps dropping under the candidate threshold (a
      // fricative or breathy onset turning into a vowel) was not a blow.
      blowing_ = false, run_ = 0;
    } else {
      const bool sustain =
          f.snr_db >= p.off_snr_db && !f.voiced && x.local_flatness >= p.sustain_flatness;
      fail_bits_ = (fail_bits_ << 1) | std::uint32_t(!sustain);
      misses_ = sustain ? 0 : misses_ + 1;
      const int window = 2 * p.release_blocks;
      const std::uint32_t wmask = window >= 32 ? ~0u : (1u << window) - 1;
      if (misses_ >= p.release_blocks || std::popcount(fail_bits_ & wmask) > p.release_blocks)
        blowing_ = false, run_ = 0;
    }
  }
  f.blowing = blowing_;

  if (calibration_.size() >= calibration_blocks_ && blocks_ > calibration_blocks_) {
    if (level < floor_db_) {
      floor_db_ = std::max(p.floor_min_db, level);
    } else if (!blowing_) {
      floor_db_ = std::min(level, floor_db_ + float(p.floor_rise_db_per_s * dt));
    }
  }

  const float raw =
      blowing_ ? std::clamp((f.snr_db - p.off_snr_db) / (p.full_snr_db - p.off_snr_db), 0.0f, 1.0f)
               : 0.0f;
  smooth_ += alpha_ * (raw - smooth_);
  f.strength = smooth_ * p.strength_factor;
  return f;
}

std::vector<BlowFrame> analyze(const AudioClip& clip, const BlowParams& params) {
  BlowDetector d(clip.rate, params);
  const std::size_t b = d.block_size();
  std::vector<BlowFrame> frames;
  frames.reserve(clip.samples.size() / b);
  for (std::size_t i = 0; i + b <= clip.samples.size(); i += b)
    frames.push_back(d.process(std::span(clip.samples).subspan(i, b)));
  return frames;
}

std::vector<BlowSegment> segments(std::span<const BlowFrame> frames, double block_s) {
  std::vector<BlowSegment> out;
  for (const BlowFrame& f : frames) {
    if (!f.blowing) continue;
    const double start = f.t - block_s;
    if (!out.empty() && std::abs(out.back().end - start) < 0.5 * block_s) {
      out.back().end = f.t;
      out.back().peak_strength = std::max(out.back().peak_strength, f.strength);
    } else {
      out.push_back({start, f.t, f.strength});
    }
  }
  return out;
}

}  // namespace flowsculpt::input::audio
