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
      {p.floor_window_s, 0.2f, 10.0f},
      {float(p.floor_subwindows), 1.0f, 20.0f},
      {p.floor_smoothing_s, 0.0f, 1.0f},
      {p.floor_gate_db, 1.0f, 40.0f},
      {p.floor_mean_s, 0.0f, 5.0f},
      {p.floor_min_db, -120.0f, 0.0f},
      {p.rise_db, 0.0f, 40.0f},
      {p.rise_s, 0.01f, 0.3f},
      {p.onset_window_s, 0.0f, 2.0f},
      {p.max_blow_s, 1.0f, 60.0f},
      {p.burst_s, 0.0f, 1.0f},
      {p.swing_hold_s, 0.0f, 10.0f},
      {p.swing_decay_db_s, 0.0f, 100.0f},
      {p.swing_margin_db, 0.0f, 20.0f},
      {p.max_hiss_centroid_hz, 0.0f, 8000.0f},
      {p.band_cap_db, 10.0f, 60.0f},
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
      "block_ms",         "window_ms",          "calibration_s",       "floor_window_s",
      "floor_subwindows", "floor_smoothing_s",  "floor_gate_db",       "floor_mean_s",
      "floor_min_db",        "rise_db",
      "rise_s",           "onset_window_s",     "max_blow_s",          "burst_s",
      "swing_hold_s",     "swing_decay_db_s",   "swing_margin_db",     "max_hiss_centroid_hz",
      "band_cap_db",     "on_snr_db",          "off_snr_db",          "full_snr_db",
      "max_harmonicity",  "voiced_harmonicity", "voiced_flatness",     "min_local_flatness",
      "max_high_ratio",   "onset_blocks",       "voiced_onset_blocks", "voiced_hold_s",
      "voiced_margin_db", "max_change_db",      "speech_window",       "speech_votes",
      "sustain_flatness", "release_blocks",     "young_blocks",        "young_rough_blocks",
      "steady_blocks",    "smoothing_s",        "strength_factor"};
  for (std::size_t i = 0; i < std::size(names); ++i)
    if (auto s = range(names[i], checks[i][0], checks[i][1], checks[i][2]); !s) return s;
  return {};
}

namespace {
constexpr float kLowTopHz = 2000.0f;  // snr_low: the bands below (voicing)
constexpr double kChunkS = 0.2;       // the swing learns the bed this late (and twice that)
}  // namespace

BlowDetector::BlowDetector(int rate, const BlowParams& params)
    : params_(params),
      features_(rate, params.features),
      floor_(params.features.block_ms / 1000.0, params.floor_window_s, params.floor_subwindows,
             params.floor_smoothing_s,
             std::pow(10.0f, params.floor_min_db / 10.0f) / float(kBands), params.floor_gate_db,
             params.floor_mean_s) {
  FS_ASSERT(validate(params).ok(), "BlowDetector needs valid BlowParams");
  calibration_blocks_ =
      std::max<std::size_t>(1, std::size_t(std::lround(params.calibration_s / block_seconds())));
  // The first window is partly the silence before the signal: the floor does not learn it.
  skip_blocks_ = std::size_t(std::ceil(params.features.window_ms / params.features.block_ms));
  while (low_bands_ < kBands && band_edge_hz(low_bands_ + 1, rate) <= kLowTopHz * 1.01f) ++low_bands_;
  low_bands_ = std::max(low_bands_, 1);
  chunk_blocks_ = std::max<std::size_t>(1, std::size_t(std::lround(kChunkS / block_seconds())));
  rise_blocks_ = std::clamp(int(std::lround(params.rise_s / block_seconds())), 1, 63);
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
  floor_.reset();
  features_.set_noise(NoiseFloor::Bands{});
  blocks_ = 0;
  run_ = misses_ = 0;
  blow_blocks_ = young_rough_ = 0;
  last_voiced_ = -1e9;
  rise_t_ = young_ends_[0] = young_ends_[1] = plosive_until_ = -1e9;
  voiced_bits_ = 0;
  for (float& l : levels_) l = 0.0f;  // loud: the first blocks never skip the change test
  for (float& s : snr_hist_) s = 0.0f;
  level_pos_ = 0;
  fail_bits_ = 0;
  voiced_level_ = -200.0f;
  blowing_ = false;
  steady_ = true;
  smooth_ = 0.0f;
  swing_db_ = run_peak_ = -100.0f;
  swing_t_ = swing_after_ = -1e9;
  chunk_[0] = chunk_[1] = -100.0f;
}

float BlowDetector::swing(double t) const {
  const double late = t - swing_t_ - double(params_.swing_hold_s);
  return late <= 0.0 ? swing_db_ : swing_db_ - float(double(params_.swing_decay_db_s) * late);
}

void BlowDetector::feed_swing(float snr_db, double t) {
  if (snr_db >= swing(t)) swing_db_ = snr_db, swing_t_ = t;
}

void BlowDetector::judge(BlowFrame& f) {
  const BlowParams& p = params_;
  const BlockFeatures& x = f.features;
  const float level = x.level_db;
  // The block is judged against the floor from before it; the floor learns from it after.
  const NoiseFloor::Bands& floor = floor_.floor();
  double floor_sum = 0.0;
  for (float b : floor) floor_sum += double(b);
  f.floor_db = float(10.0 * std::log10(floor_sum));
  f.snr_db = band_snr_db(x.band_power, floor, p.band_cap_db);
  f.snr_low_db = band_snr_db(x.band_power, floor, p.band_cap_db, 0, low_bands_);
  double power_sum = 0.0;
  for (float b : x.band_power) power_sum += double(b);
  level_snr_ = float(10.0 * std::log10(std::max(power_sum, 1e-30))) - f.floor_db;

  const bool loud = f.snr_db >= p.on_snr_db;
  const bool low_new = f.snr_low_db >= p.on_snr_db;  // the sound below 2 kHz is new
  // Voiced: a new sound below 2 kHz (sustain level is enough: a voice under a fan is often
  // less than on_snr_db above it) that is harmonic or has its energy in peaks.
  f.voiced = f.snr_low_db >= p.off_snr_db &&
             (x.harmonicity >= p.voiced_harmonicity || x.local_flatness < p.voiced_flatness);
  // Spectral change compares with 3 blocks back: meaningless when a new, louder sound has
  // come in since (that block was ≥ 6 dB quieter).
  const bool comparable = level <= levels_[(level_pos_ + 1) % 4] + 6.0f;
  levels_[level_pos_] = level;
  level_pos_ = (level_pos_ + 1) % 4;
  steady_ = !comparable || x.spectral_change_db <= p.max_change_db;
  const bool not_sibilant =
      x.high_ratio <= p.max_high_ratio || x.centroid_hz <= p.max_hiss_centroid_hz;
  const bool above_swing = f.snr_db >= swing(f.t) + p.swing_margin_db;
  f.candidate = loud && above_swing && (!low_new || x.harmonicity <= p.max_harmonicity) &&
                x.local_flatness >= p.min_local_flatness && not_sibilant && steady_;
  // Rise: the snr now against the lowest of the last rise_s.
  const std::size_t pos = blocks_ % 64;
  float lowest = f.snr_db;
  for (int k = 1; k <= rise_blocks_; ++k) lowest = std::min(lowest, snr_hist_[(pos + 64 - std::size_t(k)) % 64]);
  snr_hist_[pos] = f.snr_db;
  if (loud && f.snr_db - lowest >= p.rise_db) rise_t_ = f.t;

  voiced_bits_ = (voiced_bits_ << 1) | std::uint64_t(f.voiced);
  if (f.voiced) {
    voiced_level_ =
        f.t - last_voiced_ <= double(p.voiced_hold_s) ? std::max(voiced_level_, level) : level;
    last_voiced_ = f.t;
  }
}

void BlowDetector::step_idle(const BlowFrame& f) {
  const BlowParams& p = params_;
  const BlockFeatures& x = f.features;
  const bool loud = f.snr_db >= p.on_snr_db;
  // Recent voicing at a level like this block's: the speaker may be talking.
  const bool after_voice = (f.t - last_voiced_ <= double(p.voiced_hold_s) &&
                            x.level_db < voiced_level_ + p.voiced_margin_db) ||
                           f.t < plosive_until_;
  // Away from speech, a block that is noise-like and steady but misses a candidate
  // threshold (the local flatness of low-pass noise scatters around 0.45) pauses the run
  // instead of restarting it. Near speech every miss restarts it.
  const bool pause = f.t - last_voiced_ > double(p.voiced_hold_s) && loud && !f.voiced &&
                     steady_ && x.local_flatness >= p.sustain_flatness &&
                     (x.high_ratio <= p.max_high_ratio || x.centroid_hz <= p.max_hiss_centroid_hz);
  run_ = f.candidate ? run_ + 1 : pause ? run_ : 0;
  const bool calibrated = 2 * blocks_ >= calibration_blocks_;
  const bool rose = f.t - rise_t_ <= double(p.onset_window_s) + 1e-9;
  if (calibrated && rose && run_ >= (after_voice ? p.voiced_onset_blocks : p.onset_blocks)) {
    blowing_ = true;
    blow_blocks_ = 0;
    young_rough_ = 0;
    misses_ = 0;
    fail_bits_ = 0;
    floor_.hold(true);
  }
}

void BlowDetector::stop() {
  blowing_ = false, run_ = 0;
  run_peak_ = -100.0f;  // judged by the caller
  floor_.hold(false);
}

void BlowDetector::step_blowing(const BlowFrame& f) {
  const BlowParams& p = params_;
  const BlockFeatures& x = f.features;
  // Voiced blocks among the last speech_window blocks (≤ 64); only blocks since the blow
  // began vote: voicing that the blow has drowned out (someone stopped talking as the blow
  // started) is no evidence against it.
  const std::uint64_t mask =
      p.speech_window >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << p.speech_window) - 1;
  ++blow_blocks_;
  const std::uint64_t since =
      blow_blocks_ >= 63 ? ~std::uint64_t{0} : (std::uint64_t{1} << (blow_blocks_ + 1)) - 1;
  const int recent_voiced = std::popcount(voiced_bits_ & mask & since);
  const bool young = blow_blocks_ < p.young_blocks;
  if (young && x.local_flatness < p.min_local_flatness) ++young_rough_;
  const bool vetoed = recent_voiced >= (young ? 1 : p.speech_votes);
  // Speech veto: voicing keeps coming back (in a young blow, once: the noise was the consonant
  // before a vowel). A young blow that changes its spectral shape at once (a plosive burst
  // turning into aspiration) or whose flatness keeps dropping under the candidate threshold
  // (a fricative or breathy onset turning into a vowel) was not a blow either.
  const bool plosive = blow_blocks_ < p.steady_blocks && !steady_;
  const bool not_a_blow = plosive || (young && young_rough_ >= p.young_rough_blocks);
  if (vetoed || not_a_blow) {
    stop();
    // A plosive (a blow does not change its shape at once): the next young_blocks need the
    // onset of voicing nearby (the vowel comes within them).
    if (plosive) plosive_until_ = f.t + double(p.young_blocks) * block_seconds();
    if (young && f.t - young_ends_[1] <= double(p.voiced_hold_s)) {
      // The third young blow within voiced_hold_s that was not one: it is speech (a blow
      // fading in can trip twice). Hold off as after voicing (a voice under a fan or water
      // often reads unvoiced for a whole first word, whose noisy onsets would otherwise start
      // again and again). The vowels to come are louder: 10 dB are taken for them.
      const float speech_level = x.level_db + 10.0f;
      voiced_level_ = f.t - last_voiced_ <= double(p.voiced_hold_s)
                          ? std::max(voiced_level_, speech_level)
                          : speech_level;
      last_voiced_ = f.t;
    }
    if (young) young_ends_[1] = young_ends_[0], young_ends_[0] = f.t;
  } else if (double(blow_blocks_) * block_seconds() >= double(p.max_blow_s)) {
    // Nobody blows this long: it is a noise that came in with an onset. It becomes floor
    // (what the search tracked under the hold) and a new blow needs a new rise.
    stop();
    rise_t_ = -1e9;
    swing_after_ = f.t + 0.1;
  } else {
    const bool sustain =
        f.snr_db >= p.off_snr_db && !f.voiced && x.local_flatness >= p.sustain_flatness;
    fail_bits_ = (fail_bits_ << 1) | std::uint32_t(!sustain);
    misses_ = sustain ? 0 : misses_ + 1;
    const int window = 2 * p.release_blocks;
    const std::uint32_t wmask = window >= 32 ? ~0u : (1u << window) - 1;
    if (misses_ >= p.release_blocks || std::popcount(fail_bits_ & wmask) > p.release_blocks) {
      // A burst that faded within burst_s was the bed swinging (a rhythmic machine); after a
      // real blow, its fall is not the bed.
      if (double(blow_blocks_) * block_seconds() < double(p.burst_s))
        feed_swing(run_peak_, f.t);
      else
        swing_after_ = f.t + 0.1;
      stop();
    }
  }
}

void BlowDetector::track_swing(const BlowFrame& f, bool began) {
  const BlowParams& p = params_;
  if (began) chunk_[0] = chunk_[1] = -100.0f;  // the blow's own rise is not the bed
  if (blowing_) {
    run_peak_ = std::max(run_peak_, f.snr_db);
    return;
  }
  // What the bed did, fed kChunkS..2·kChunkS late, so that a blow starting meanwhile can take
  // its own rise back (above); speech and a real blow's fall are not the bed.
  const bool calibrated = 2 * blocks_ >= calibration_blocks_;
  if (calibrated && !f.voiced && f.t >= swing_after_ && f.t - last_voiced_ > double(p.voiced_hold_s))
    chunk_[0] = std::max(chunk_[0], f.snr_db);
  if (blocks_ % chunk_blocks_ == 0) {
    feed_swing(chunk_[1], f.t);
    chunk_[1] = chunk_[0], chunk_[0] = -100.0f;
  }
}

BlowFrame BlowDetector::process(std::span<const float> block) {
  const BlowParams& p = params_;
  BlowFrame f;
  f.features = features_.process(block);
  ++blocks_;
  f.t = double(blocks_) * block_seconds();
  judge(f);
  const bool was_blowing = blowing_;
  if (!blowing_)
    step_idle(f);
  else
    step_blowing(f);
  f.blowing = blowing_;
  track_swing(f, blowing_ && !was_blowing);
  if (blocks_ > skip_blocks_) floor_.update(f.features.band_power);
  features_.set_noise(floor_.floor());

  // Strength from the level over the floor, all bands together (the decision's snr is capped).
  const float raw =
      blowing_ ? std::clamp((level_snr_ - p.off_snr_db) / (p.full_snr_db - p.off_snr_db), 0.0f, 1.0f)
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
