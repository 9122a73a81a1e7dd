#pragma once
/// The blow detector of flowsculpt ([seed001 §4.5.2]): blowing, not speaking.
///
/// [seed001 §4.5.2] feeds "the amplitude of recorded sound" to the cone of [seed001 eq.3], "exponentially
/// smoothed over time" and "multiplied with a user-configurable strength factor"; [seed001 §5.2.1]
/// reports that 6 of 10 users triggered it by speaking. flowsculpt decides per block whether
/// the sound is a blow, from features.hpp, before any strength reaches the cone:
///
///   floor     a noise floor per band (noise_floor.hpp: minimum statistics, Martin 2001) over
///             the kBands bands of features.hpp: the smallest smoothed power of the last
///             floor_window_s, so stationary and slowly varying noise (a fan, a running tap,
///             traffic, a hum) is floor within floor_window_s·(1 + 1/floor_subwindows); the
///             floor used is the mean over the blocks within floor_gate_db of that minimum
///             (Cohen & Berdugo 2002). It is held while a blow is on (a blow is not its own
///             floor) and follows underneath.
///   snr       band_snr_db: the mean over bands of power / floor, each capped at band_cap_db
///             [dB] (a hiss in bands that
///             are otherwise quiet counts, though quieter than the bed elsewhere); snr_low
///             the same below 2 kHz (where voicing is: harmonicity describes the new sound
///             only when that part rose). Onsets wait for half of calibration_s.
///   rise      a blow is an onset: the snr rose by rise_db within rise_s (a noise that swells
///             slowly never does), and the onset completes within onset_window_s of that rise.
///   candidate snr ≥ on_snr_db, harmonicity ≤ max_harmonicity (when snr_low ≥ on_snr_db),
///             local_flatness ≥ min_local_flatness (noise-like in every sub-band), not a
///             sibilant: high_ratio ≤ max_high_ratio (turbulence on the membrane) or a hiss
///             whose centroid_hz ≤ max_hiss_centroid_hz (a soft or distant blow; an /s/ is
///             higher), and steady: spectral_change_db ≤
///             max_change_db (not tested when the level rose ≥ 6 dB within 3 blocks).
///   voiced    snr_low ≥ off_snr_db and (harmonicity ≥ voiced_harmonicity or local_flatness <
///             voiced_flatness): speech or singing (harmonicity on the spectrum with the
///             floor subtracted, FeatureExtractor::set_noise).
///   onset     (hysteresis) onset_blocks candidates in a row (15 ms at the default 5 ms
///             block); away from speech (no voiced block within voiced_hold_s) a block that
///             is loud, unvoiced, steady, local_flatness ≥ sustain_flatness and not a sibilant
///             pauses the run instead of restarting it. Within voiced_hold_s
///             of a voiced block no more than voiced_margin_db quieter than this one (the
///             speaker may be talking: fricatives and breaths between syllables are
///             noise-like but short), voiced_onset_blocks in a row instead, no pauses.
///   young     a blow younger than young_blocks ends at its first voiced block (the noise was
///             the consonant before a vowel), when young_rough_blocks of its blocks had
///             local_flatness < min_local_flatness (a fricative or breathy onset turning into
///             a vowel), or, younger than steady_blocks, at an unsteady block (a plosive
///             burst changing shape: the next young_blocks then need voiced_onset_blocks).
///             The third such young blow within voiced_hold_s counts as voicing.
///   sustain   while blowing, a block sustains when snr ≥ off_snr_db, it is not voiced and
///             local_flatness ≥ sustain_flatness. The blow ends after release_blocks
///             non-sustaining blocks in a row, or more than release_blocks of the last
///             2·release_blocks, or at once when speech_votes of the last speech_window
///             blocks since the onset are voiced (the speech veto; voicing before the onset,
///             drowned by the blow, does not vote). No blow lasts longer than max_blow_s
///             (a person runs out of breath): then the floor takes what it tracked meanwhile
///             and a new blow needs a new rise.
///   swing     a rhythmic machine (an exercise bike's flywheel, a washing machine, footsteps)
///             swings its level at a steady 0.5–3 Hz: its bursts rise like a blow but fall
///             back to the bed, and come again within a period. The bed's swing is the peak
///             snr of what was not a blow, held swing_hold_s (a period at 0.4 Hz and faster),
///             then falling at swing_decay_db_s. It learns from idle blocks away from voicing,
///             0.2–0.4 s late (in 0.2 s chunks: a blow that starts meanwhile takes its own
///             rise back), from blows shorter than burst_s that faded (released, not vetoed:
///             a whoosh), never from a longer blow nor the 100 ms after one (its fall). A
///             candidate needs snr ≥ swing + swing_margin_db as well as on_snr_db: in a
///             rhythmic room a blow rises above the machine's peaks, not only above its
///             troughs (the floor). In a stationary bed the swing stays under on_snr_db.
///   Counts are in blocks; the defaults are for the default 5 ms block.
///   strength  from the level over the floor (all bands together, not capped: level_snr)
///             raw = clamp((level_snr − off_snr_db) / (full_snr_db − off_snr_db), 0, 1) while
///             blowing, else 0; smoothed s += (1 − e^(−block/smoothing_s))·(raw − s);
///             reported as s · strength_factor (the user's factor, [seed001 §4.5.2]).
///
/// Deterministic: the same blocks give the same frames bit for bit. docs/blowing.md has the
/// feature distributions the thresholds were chosen from and the evaluation.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/error.hpp"
#include "input/audio/audio_file.hpp"
#include "input/audio/features.hpp"
#include "input/audio/noise_floor.hpp"

namespace flowsculpt::input::audio {

/// Detector parameters (units in the names; ranges checked by validate()).
struct BlowParams {
  FeatureParams features;
  float calibration_s = 1.0f;        ///< no onset before half of this [s], 0.1..10
  float floor_window_s = 1.25f;      ///< minimum-statistics search window [s], 0.2..10
  int floor_subwindows = 5;          ///< its sub-windows, 1..20
  float floor_smoothing_s = 0.03f;   ///< band power smoothing before the search [s], 0..1
  float floor_gate_db = 10.0f;       ///< the floor averages the blocks within this of the minimum [dB], 1..40
  float floor_mean_s = 0.15f;        ///< ... with this time constant [s], 0..5
  float floor_min_db = -80.0f;       ///< the floor (all bands) never goes below this [dBFS], −120..0
  float rise_db = 6.0f;              ///< an onset rises this much [dB] ..., 0..40
  float rise_s = 0.15f;              ///< ... within this [s], 0.01..0.3
  float onset_window_s = 0.4f;       ///< the onset completes within this of the rise [s], 0..2
  float max_blow_s = 8.0f;           ///< no blow lasts longer [s], 1..60
  float burst_s = 0.25f;             ///< a blow shorter than this that fades was a burst of the bed [s], 0..1
  float swing_hold_s = 2.5f;         ///< the bed's swing (its recent peak snr) is held this long [s], 0..10
  float swing_decay_db_s = 2.0f;     ///< ... then falls at this rate [dB/s], 0..100
  float swing_margin_db = 2.0f;      ///< an onset is this much above the swing [dB], 0..20
  float max_hiss_centroid_hz = 4000.0f;  ///< a hiss (high_ratio over max) up to this centroid [Hz], 0..8000
  float band_cap_db = 20.0f;         ///< each band's power / floor counts up to this in snr [dB], 10..60
  float on_snr_db = 10.0f;           ///< candidate level above the floor [dB], 0..60
  float off_snr_db = 6.0f;           ///< sustain level above the floor [dB], 0..on_snr_db
  float full_snr_db = 40.0f;         ///< level for strength 1 [dB], > off_snr_db, ≤ 100
  float max_harmonicity = 0.40f;     ///< candidate: at most this harmonicity [0, 1]
  float min_local_flatness = 0.45f;  ///< candidate: at least this local flatness [0, 1]
  float max_change_db = 6.0f;        ///< candidate: at most this spectral change [dB], 0..100
  float voiced_harmonicity = 0.45f;  ///< voiced: at least this harmonicity [max_harmonicity, 1]
  float voiced_flatness = 0.20f;     ///< ... or local flatness below this [0, min_local_flatness]
  int speech_window = 20;            ///< blocks looked back for the speech veto, 1..64
  int speech_votes = 4;              ///< voiced blocks among them that end a blow, 1..speech_window
  float sustain_flatness =
      0.30f;                     ///< sustain: at least this local flatness [0, min_local_flatness]
  float max_high_ratio = 0.2f;   ///< candidate: at most this high-band ratio [0, 1]
  int onset_blocks = 3;          ///< candidates in a row to start, 1..20
  int voiced_onset_blocks = 40;  ///< ... within voiced_hold_s of voicing, onset_blocks..100
  float voiced_hold_s = 2.0f;    ///< [s], 0..5
  float voiced_margin_db =
      3.0f;  ///< ... unless the block is this much louder than the voicing [dB], 0..60
  int release_blocks = 12;  ///< stop after this many non-sustaining blocks in a row, or more than
                            ///< this many among the last 2×, 1..15
  int young_blocks = 20;    ///< a blow younger than this is young (see the file comment), 0..64
  int young_rough_blocks = 2;    ///< young blocks under min_local_flatness that end it, 1..64
  int steady_blocks = 4;         ///< a blow younger than this ends at an unsteady block, 0..20
  float smoothing_s = 0.08f;     ///< exponential smoothing time constant [s], 0..5 (0: none)
  float strength_factor = 1.0f;  ///< user strength factor, 0..10
};

/// Checks every range documented on BlowParams; the error names the field.
core::Status validate(const BlowParams& params);

/// What the detector said about one block.
struct BlowFrame {
  double t = 0.0;  ///< end of the block [s] since the first block
  BlockFeatures features;
  float floor_db = 0.0f;   ///< noise floor used for this block [dBFS]
  float snr_db = 0.0f;     ///< level above the floor [dB] (band_snr_db, all bands)
  float snr_low_db = 0.0f; ///< the same below 2 kHz
  bool candidate = false;  ///< the block alone looks like a blow
  bool voiced = false;     ///< the block is voiced sound (speech, singing)
  bool blowing = false;    ///< the decision after hysteresis
  float strength = 0.0f;   ///< smoothed strength × strength_factor, [0, strength_factor]
};

/// Blocks → decisions and strength. Allocation only in the constructor.
class BlowDetector {
 public:
  /// rate [Hz] ≥ 8000; params must pass validate() (FS_ASSERT).
  BlowDetector(int rate, const BlowParams& params);

  int rate() const { return features_.rate(); }
  std::size_t block_size() const { return features_.block_size(); }
  double block_seconds() const { return double(block_size()) / double(rate()); }
  const BlowParams& params() const { return params_; }
  /// Changes the user strength factor (0..10) from the next block on.
  void set_strength_factor(float factor);
  /// Changes the smoothing time constant [s] (0..5) from the next block on.
  void set_smoothing(float seconds);

  /// Analyses one block of exactly block_size() mono samples.
  BlowFrame process(std::span<const float> block);
  /// Back to the state after construction (calibration starts again).
  void reset();

 private:
  void judge(BlowFrame& f);           // floor, snr, candidate, voiced, rise
  void step_idle(const BlowFrame& f);   // hysteresis towards an onset
  void step_blowing(const BlowFrame& f);  // young-blow checks, sustain, release, limit
  void stop();
  float swing(double t) const;        // the bed's swing at t [dB]
  void feed_swing(float snr_db, double t);
  void track_swing(const BlowFrame& f, bool began);  // what was not a blow raises the swing

  BlowParams params_;
  FeatureExtractor features_;
  NoiseFloor floor_;
  std::size_t blocks_ = 0, skip_blocks_ = 0, calibration_blocks_ = 0;
  int low_bands_ = 0, rise_blocks_ = 1;
  float snr_hist_[64] = {};  // the last 64 snr values [dB], ring
  double rise_t_ = -1e9;     // last block that rose
  double young_ends_[2] = {-1e9, -1e9};  // the last two young blows that were not one
  double plosive_until_ = -1e9;          // onsets as after voicing until then
  bool steady_ = true;
  float level_snr_ = 0.0f;  // all bands' power over all bands' floor [dB]: the strength
  int run_ = 0;          // consecutive candidates
  int misses_ = 0;       // consecutive non-sustaining blocks while blowing
  int blow_blocks_ = 0;  // blocks since the blow began (0: the onset block)
  int young_rough_ = 0;  // blocks of this young blow under min_local_flatness
  double last_voiced_ = -1e9;
  std::uint64_t voiced_bits_ = 0;  // bit k: block k back was voiced
  std::uint32_t fail_bits_ = 0;    // bit k: block k back did not sustain the blow
  float voiced_level_ = -200.0f;   // loudest voiced level [dBFS] within voiced_hold_s
  float levels_[4] = {};           // the last 4 block levels [dBFS], ring
  int level_pos_ = 0;
  float swing_db_ = -100.0f;  // the bed's swing: peak snr [dB] ...
  double swing_t_ = -1e9;     // ... heard then
  float run_peak_ = -100.0f;  // peak snr of the current loud idle run, then of the blow
  double swing_after_ = -1e9; // no feeding before then (a real blow's fall)
  float chunk_[2] = {-100.0f, -100.0f};  // peak snr of the bed now and in the chunk before
  std::size_t chunk_blocks_ = 1;
  bool blowing_ = false;
  float smooth_ = 0.0f, alpha_ = 1.0f;
};

/// Runs a detector over a whole clip in blocks (a last partial block is dropped).
std::vector<BlowFrame> analyze(const AudioClip& clip, const BlowParams& params = {});

/// A detected blow: [start, end) in seconds, from the first to the last blowing block.
struct BlowSegment {
  double start = 0.0, end = 0.0;
  float peak_strength = 0.0f;
};

/// The runs of blowing frames; block_s is the block length [s].
std::vector<BlowSegment> segments(std::span<const BlowFrame> frames, double block_s);

}  // namespace flowsculpt::input::audio
