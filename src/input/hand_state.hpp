#pragma once
/// Per-hand finger state: what any hand tracker supplies to the gesture recognizer.
///
/// A Leap Motion client (a later issue), a recording, or a mouse / gamepad emulation fills one
/// HandFrame per tracker frame. Positions are already projected onto the 2D canvas, in metres,
/// in the same frame as the simulation ([seed000 §3]: "projecting the 3D hands onto the 2D
/// plane"). Whether a finger is "up" is the tracker's call ([seed000 §3]: the inner products of
/// palm→tip with the pointing and palm-down vectors); the recognizer only reads the flags.
#include "core/math.hpp"

namespace flowsculpt::input {

/// Finger indices into HandState::up and HandState::tip, thumb first.
namespace finger {
inline constexpr int kThumb = 0;
inline constexpr int kIndex = 1;
inline constexpr int kMiddle = 2;
inline constexpr int kRing = 3;
inline constexpr int kPinky = 4;
inline constexpr int kCount = 5;
}  // namespace finger

/// One hand in one frame ([seed000 §3] / Table 1: commands are the up-and-down combinations of
/// the ten fingers). All fields other than `present` are ignored while `present` is false.
struct HandState {
  /// The tracker sees this hand in this frame.
  bool present = false;
  /// Finger raised, indexed by finger::kThumb .. finger::kPinky.
  bool up[finger::kCount] = {};
  /// Thumb-tip to index-tip distance [m], ≥ 0 ([seed000 §4.5]: "interval of the index finger
  /// and thumb").
  float pinch = 0.0f;
  /// Fingertip positions on the canvas [m], indexed like `up`.
  core::Vec2 tip[finger::kCount] = {};
  /// Centre of the palm on the canvas [m].
  core::Vec2 palm{};

  bool operator==(const HandState&) const = default;
};

/// Both hands at one instant.
struct HandFrame {
  /// Simulated (canvas) time [s] of the frame, ≥ 0 and non-decreasing from frame to frame;
  /// never wall time, so a recording replays to the same Commands.
  double t = 0.0;
  /// The user's left hand: the assisting hand (attract, range mode, confirm).
  HandState left;
  /// The user's right hand: the primary hand (strokes, flow, scaling, viscosity, touch).
  HandState right;

  bool operator==(const HandFrame&) const = default;
};

}  // namespace flowsculpt::input
