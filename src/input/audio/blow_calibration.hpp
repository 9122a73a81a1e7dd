#pragma once
/// Calibration of the blow detector to one microphone and room (docs/blowing.md
/// "Calibration"): a recording of a few seconds of quiet, one blow and one sentence. The
/// detector runs with the defaults over all of it; the thresholds that depend on the
/// microphone's gain and the room — on_snr_db, off_snr_db, full_snr_db — are set from what
/// the quiet and the blow read against the noise floor, and then checked on the sentence
/// (raised until it reads ≤ 1% blowing). Saved as JSON (`blow.json` in the user's config
/// folder, written atomically); a bad file is one line naming file:line:column: field, and
/// the defaults are used.
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "input/audio/audio_file.hpp"
#include "input/audio/blow_detector.hpp"

namespace flowsculpt::input::audio {

/// The three parts of a calibration recording [s], each [start, end).
struct CalibrationSpans {
  double quiet[2] = {0.0, 3.0};
  double blow[2] = {3.0, 6.0};
  double speech[2] = {6.0, 11.0};
};

/// What a calibration found and sets.
struct BlowCalibration {
  float on_snr_db = 10.0f, off_snr_db = 6.0f, full_snr_db = 40.0f;  ///< the thresholds set
  float quiet_snr_db = 0.0f;       ///< 99th percentile of the snr over the quiet part [dB]
  float blow_snr_db = 0.0f;        ///< median snr of the blow's loud blocks [dB]
  float blow_recall = 0.0f;        ///< share of the blow's blocks detected with the new thresholds
  float speech_blowing = 0.0f;     ///< share of the sentence's blocks blowing with them
};

/// Parses "A-B" (seconds, A < B) into span; false when it is not that.
bool parse_span(std::string_view text, double span[2]);

/// Calibrates from `clip` (spans inside it, in order, quiet ≥ 1 s, blow ≥ 0.2 s, speech ≥
/// 1 s). Errors say which span is wrong, or that no blow was heard in the blow span.
core::Result<BlowCalibration> calibrate(const AudioClip& clip, const CalibrationSpans& spans,
                                        const BlowParams& base = {});

/// Copies the thresholds of `c` into `p`.
void apply(const BlowCalibration& c, BlowParams& p);

/// The JSON text of a calibration (what save_calibration writes).
std::string calibration_json(const BlowCalibration& c);
/// Reads a calibration file; errors are one line "PATH:LINE:COL: FIELD: what".
core::Result<BlowCalibration> load_calibration(const std::string& path);
/// Writes it atomically (core/atomic_file), creating its folder.
core::Status save_calibration(const std::string& path, const BlowCalibration& c);

/// `dir`/blow.json ("" when dir is empty).
std::string calibration_path(const std::string& dir);
/// For the apps: applies `dir`/blow.json to `p` when it exists. Returns the line to show the
/// user: "" when there is none, "using calibration PATH" or the file's error with ", using the
/// defaults" (p unchanged).
std::string apply_saved_calibration(const std::string& dir, BlowParams& p);

}  // namespace flowsculpt::input::audio
