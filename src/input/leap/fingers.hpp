#pragma once
/// Finger up / down from joint positions ([seed000 §3], fig. 3), with hysteresis.
///
/// [seed000 §3]: "The center of the palm and the position of each finger tip are found ...
/// From these positions, a vector in the direction the hand is pointing from the palm and a
/// vector vertically downward from the palm are calculated. Vertical movement of each finger is
/// determined by the inner products of the vector from the center of the palm to each finger
/// tip and the above two reference vectors." docs/hand-tracking.md gives the measured
/// agreement of each variant with the tracker's own `extended` labels.
///
/// Per hand: palm centre P, pointing direction d, palm-down normal n, and the thumb-side axis
/// s = d × n (right hand; −d × n for the left), all from the frame. Hand size H = |P → middle
/// mcp| + the middle finger's bone chords (mcp → pip → dip → tip), about 115 mm for an adult.
///
///  - Thumb, ThumbMethod::kJoints (default): the thumb's own geometry. With I the index MCP
///    and L_t the thumb's own length (mcp → pip → dip → tip chords), score =
///    ((tip − I)·a) / L_t − 0.125, a = 0.906 s − 0.423 d: how far the thumb tip stands out
///    past the index knuckle, along the palm-plane axis turned 25° from the thumb side towards
///    the wrist, in thumb lengths. Up when the tip clears the knuckle by more than 1/8 of the
///    thumb (≈ 12 mm, about half a finger's width plus a few mm); down when it lies along the
///    index or crosses the palm. Free of the palm centre's position and of the hand's size.
///    ThumbMethod::kPalmTip (the rule before issue 18): score = (0.906 (tip − P)·s − 0.423
///    (tip − P)·d) / H − 0.262.
///  - Index..pinky, kChord (default): score = û·d − c_f with û the unit vector pip → tip (the
///    two distal bones), c_f = 0.25, 0.28, 0.29, 0.24: the finger's outer half points within
///    about 75° of the hand direction. kPalmTip (the paper's literal rule): score =
///    (a_f (tip − P)·d + b_f (tip − P)·n) / H − c_f.
///
/// A finger goes up when its score exceeds +hysteresis and down when it falls below
/// −hysteresis (in the score's units: a cosine, or hand / thumb sizes for the thumb). The
/// thumb's band follows the hand's confidence (ThumbBand): ±(0.005 + 0.05 (1 − confidence))
/// thumb lengths, and below confidence 0.2 the thumb keeps its last state.
#include <array>
#include <cstdint>

#include "input/hand_state.hpp"
#include "input/leap/frame.hpp"

namespace flowsculpt::input::leap {

/// How index..pinky are decided (the thumb: ThumbMethod).
enum class FingerMethod : std::uint8_t {
  kChord,    ///< pip → tip direction against the hand direction (default, ≥ 98 % agreement)
  kPalmTip,  ///< [seed000 §3] literally: palm → tip inner products with d and n
};

/// How the thumb is decided.
enum class ThumbMethod : std::uint8_t {
  kJoints,   ///< the tip against the index MCP, in thumb lengths (default, issue 18)
  kPalmTip,  ///< [seed000 §3]: the palm → tip vector against s and d, in hand sizes (before)
};

/// The thumb's hysteresis from the hand's confidence c (clamped to [0, 1]): half-band
/// base + per_doubt (1 − c) in the thumb score's units; below hold_below the state is kept
/// (a hand the tracker barely sees does not flip its thumb). {0.01, 0, 0} is the fixed band
/// of the other fingers.
struct ThumbBand {
  float base = 0.005f;      ///< ≥ 0, at full confidence (≈ 0.5 mm on a 96 mm thumb)
  float per_doubt = 0.05f;  ///< ≥ 0: at confidence 0.5 the half-band is 0.03 (≈ 3 mm)
  float hold_below = 0.2f;  ///< confidence below which the thumb holds its state
  float half_band(float confidence) const;
};

/// The geometry of one hand that the rules read, all in the hand's own frame.
struct HandGeometry {
  core::Vec3 palm, dir, down, side;  ///< P, d, n, s (unit)
  float size_mm = 0.0f;              ///< H [mm], > 0
  float thumb_mm = 0.0f;             ///< L_t, the thumb's mcp → tip chords [mm], > 0
  float confidence = 1.0f;           ///< the hand's confidence, clamped to [0, 1]
  /// Thumb tip – index tip distance [mm] and the same / H ([seed000 §4.5]'s interval).
  float pinch_mm = 0.0f;
  float pinch = 0.0f;
  /// Scores per finger (thumb first); > 0 means "up" without hysteresis.
  std::array<float, finger::kCount> score{};
};

/// Tuning of the rules; the defaults are the values above.
struct FingerOptions {
  FingerMethod method = FingerMethod::kChord;
  float hysteresis = 0.01f;  ///< ≥ 0, half the dead band around each threshold
  std::array<float, finger::kCount> chord_threshold{0.0f, 0.25f, 0.28f, 0.29f, 0.24f};
  /// kPalmTip: (a, b, c) per finger, index..pinky (entry 0 unused).
  std::array<std::array<float, 3>, finger::kCount> palm_tip{{{0, 0, 0},
                                                             {0.94f, 0.342f, 0.698f},
                                                             {0.94f, 0.342f, 0.794f},
                                                             {0.94f, 0.342f, 0.711f},
                                                             {0.985f, 0.174f, 0.394f}}};
  ThumbMethod thumb_method = ThumbMethod::kJoints;
  /// kJoints: (along s, along d, threshold) of the index MCP → tip vector / L_t.
  std::array<float, 3> thumb_joints{0.906f, -0.423f, 0.125f};
  /// kPalmTip: (along s, along d, threshold) of the palm → tip vector / H.
  std::array<float, 3> thumb{0.906f, -0.423f, 0.262f};
  ThumbBand thumb_band{};
  /// The rules before issue 18 (palm → tip thumb, the fixed ±0.01 band for it too): the
  /// "before" column of docs/hand-tracking.md.
  static FingerOptions palm_thumb();
};

/// The geometry and raw scores of one hand (no hysteresis). Needs the hand's mcp/pip/dip/tip
/// joints to be finite (parse_frame guarantees it); a degenerate hand (H < 1 mm) gets H = 1.
HandGeometry measure(const LeapHand& hand, const FingerOptions& options = {});

/// Finger states of one hand over time: the hysteresis memory.
class FingerTracker {
 public:
  explicit FingerTracker(FingerOptions options = {}) : opts_(options) {}
  /// Next frame of this hand; returns the up flags (thumb first).
  std::array<bool, finger::kCount> update(const HandGeometry& g);
  /// The hand left the view: the next update starts without memory.
  void lose() { has_ = false; }
  const FingerOptions& options() const { return opts_; }

 private:
  FingerOptions opts_;
  bool has_ = false;
  std::array<bool, finger::kCount> up_{};
};

}  // namespace flowsculpt::input::leap
