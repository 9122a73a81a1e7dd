#pragma once
/// Hand-gesture commands of seed 000 ([seed000 §3] Table 1, [seed000 §4.1]–[seed000 §4.6]) as an explicit state machine.
///
/// GestureRecognizer turns a stream of HandFrames into timestamped core::Commands. Each hand's
/// finger combination is first classified into a HandPose, then debounced (a pose counts only
/// after `debounce_frames` consecutive frames), and the state machine reacts to the changes of
/// the debounced poses and to the positions while a pose is held. Poses are written thumb to
/// pinky, a letter for a raised finger and '.' for a lowered one ("TIMRP"); docs/gestures.md
/// has the full description.
///
///  No Table 1 command   left hand (debounced)     right hand (debounced)  Commands emitted
///  -- ----------------- ------------------------- ----------------------- ---------------------
///  3  shape control 4.1 not TI... / TIM..         .I... enter/move/leave  stroke_begin/_extend/
///                                                                         _end  target=control
///  3  attraction    4.1 ..... enter / leave       -                       attract on / off
///  4  flow          4.2 -                         .IM.. (after a control  flow value=speed [m/s]
///                                                 stroke), moving; leave  ...; flow 0
///  5  range         4.3 TI... (fluid) or TIM..    .I... enter/move/leave  stroke_* target=lasso
///                       (control) held when the
///                       right stroke begins
///                       then ..... (clench)       -                       select fluid|control
///  6  scaling       4.4 -                         .IM.. then TIM..        scale on
///                       -                         TIMRP                   scale off
///  7  viscosity     4.5 -                         TI... tips < 2 cm       viscosity_begin nu_max
///                       -                         TI... held, tips apart  viscosity s in [0, 1]
///  1  touch         4.6 .IMRP tips together       .IMRP tips together     touch on (outline) /
///                       (hand 1; again: lift)     (again after release)   touch off (hand 0)
///  2  reset             TIMRP for 1 s             TIMRP for 1 s           reset (once)
///  -  hands absent      absent: attract off       absent: stroke_end, flow 0, scale off,
///                                                 touch off
///
/// Recognition depends only on the frames (their order, fields and `t`), never on wall time:
/// the same frames give the same Commands.
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"
#include "core/math.hpp"
#include "input/hand_state.hpp"

namespace flowsculpt::input {

/// Which hand a HandState belongs to; the left hand has a smaller pose vocabulary.
enum class Side : std::uint8_t { kLeft, kRight };

/// A classified finger combination of one hand in one frame (seed 000 Table 1 / [seed000 §3]).
enum class HandPose : std::uint8_t {
  kAbsent,            ///< hand not tracked
  kFist,              ///< "....." no finger up (left: clench, [seed000 §4.1] / [seed000 §4.3])
  kIndex,             ///< ".I..." only the index up (right: stroke, [seed000 §4.1] / [seed000 §4.3])
  kIndexMiddle,       ///< ".IM.." index + middle (right: flow, [seed000 §4.2])
  kThumbIndex,        ///< "TI..." thumb + index, tips apart (left: fluid range [seed000 §4.3]; right:
                      ///< viscosity adjustment while active [seed000 §4.5])
  kPinch,             ///< "TI..." right only, tips closer than pinch_touch (viscosity [seed000 §4.5])
  kThumbIndexMiddle,  ///< "TIM.." (left: control range [seed000 §4.3]; right: scaling [seed000 §4.4])
  kFourTogether,      ///< ".IMRP" tips within together_spread (touch [seed000 §4.6]; either hand)
  kAllFive,           ///< "TIMRP" (right: scale off [seed000 §4.4]; both hands held: reset)
  kOther,             ///< any other combination: no command of its own
};

/// The current mode of the recognizer, by priority (the first that applies).
enum class GestureMode : std::uint8_t {
  kIdle,            ///< nothing below applies
  kResetHold,       ///< both hands hold TIMRP; reset fires after reset_hold seconds
  kDrawingControl,  ///< a control-particle stroke is open ([seed000 §4.1])
  kDrawingLasso,    ///< a range (lasso) stroke is open ([seed000 §4.3])
  kFlow,            ///< flow is generated from the right hand's speed ([seed000 §4.2])
  kViscosity,       ///< viscosity control is active ([seed000 §4.5])
  kScaling,         ///< scaling is on ([seed000 §4.4]); it stays on until TIMRP
  kRange,           ///< a left range pose is held, or a closed lasso awaits the clench ([seed000 §4.3])
};

/// The stable spelling of a pose / mode in messages and tests ("index", "drawing_control").
std::string_view to_string(HandPose pose);
std::string_view to_string(GestureMode mode);

/// Tuning of GestureRecognizer. Lengths are canvas metres, times simulated seconds.
struct GestureOptions {
  /// A pose counts only after it is seen in this many consecutive frames (≥ 1; 1 = no
  /// debounce). A shorter flicker never fires a command and never ends one.
  int debounce_frames = 3;
  /// Right thumb–index tip distance [m] below which the tips count as together ([seed000 §4.5]), > 0.
  float pinch_touch = 0.02f;
  /// Right index..pinky tips count as put together ([seed000 §4.6]) when each is within this distance
  /// [m] of its neighbour, > 0.
  float together_spread = 0.03f;
  /// ν_max [m²/s] latched by kViscosityBegin ([seed000 §4.5]), > 0.
  float viscosity_max = 0.05f;
  /// Thumb–index distance [m] that maps to s = 1 (ν = ν_max): s = clamp(pinch / this, 0, 1).
  float viscosity_reference = 0.10f;
  /// kViscosity is emitted when s differs from the last emitted (or starting) s by more than
  /// this, in (0, 1).
  float viscosity_step = 0.01f;
  /// Both hands must hold TIMRP this long [s] (after debounce) before kReset, ≥ 0.
  double reset_hold = 1.0;
  /// kFlow value = flow_gain · speed of the index/middle tip midpoint ([seed000 §4.2]), > 0.
  float flow_gain = 1.0f;
  /// The speed is the path length of the midpoint over the last flow_window frame intervals
  /// divided by their duration (≥ 1).
  int flow_window = 4;
  /// kFlow is emitted when the value changed by more than max(flow_rel_step · last value,
  /// flow_abs_step) since the last emitted value (≥ 0 each; abs in m/s).
  float flow_rel_step = 0.05f;
  float flow_abs_step = 0.01f;
  /// kStrokeExtend is emitted when the index tip is at least this far [m] from the last
  /// emitted stroke point, > 0.
  float stroke_spacing = 0.005f;
  /// The touch outline keeps at least this distance [m] around the palm and every fingertip,
  /// > 0 ([seed000 §4.6]).
  float touch_margin = 0.015f;
  /// A new touch outline is emitted when the palm or a fingertip moved at least this far [m]
  /// since the last emitted outline, > 0.
  float touch_min_move = 0.002f;
};

/// Checks the ranges documented on GestureOptions; the error names the first bad field.
core::Status validate(const GestureOptions& options);

/// Classifies one hand's fingers into a pose ([seed000 §3]). The left hand knows only kAbsent,
/// kFist, kThumbIndex, kThumbIndexMiddle, kFourTogether (its touch), kAllFive and kOther; the
/// right hand also kIndex, kIndexMiddle and kPinch (decided from `pinch` and the tip distances).
HandPose classify(const HandState& hand, Side side, const GestureOptions& options);

/// The touch outline of a hand ([seed000 §4.6]): the convex hull, counter-clockwise, of octagons
/// circumscribing discs of radius `margin` [m] > 0 around the palm and the five fingertips, so
/// every point within `margin` of them is inside. At least 8 vertices.
std::vector<core::Vec2> hand_outline(const HandState& hand, float margin);

/// Seed 000 Table 1 as a state machine from HandFrames to Commands (see the table above).
class GestureRecognizer {
 public:
  /// `options` must pass validate() (checked with FS_ASSERT).
  explicit GestureRecognizer(GestureOptions options = {});

  /// Feeds the next frame; returns the Commands it produces, in order, each stamped with the
  /// frame's t (a t earlier than the previous frame's, or NaN, is taken as the previous t; a
  /// negative first t as 0). Usually empty.
  std::vector<core::Command> update(const HandFrame& frame);

  /// Back to the state before the first frame, emitting nothing.
  void reset();

  /// The current mode (GestureMode lists the priority).
  GestureMode state() const;

  /// Debounced poses of the left and right hands.
  HandPose left_pose() const { return left_.stable; }
  HandPose right_pose() const { return right_.stable; }

  /// kAttract on was emitted and not yet turned off ([seed000 §4.1]).
  bool attracting() const { return attracting_; }
  /// kTouch on was emitted for hand `id` (0: the right hand, 1: the left) and not yet turned
  /// off ([seed000 §4.6]).
  bool touching(std::uint8_t id = 0) const { return touching_[id]; }
  /// kScale on was emitted and not yet turned off ([seed000 §4.4]).
  bool scaling() const { return scaling_; }
  /// At least one control stroke was completed since the start or the last kReset: the
  /// precondition for flow ([seed000 §4.2]).
  bool has_control_particles() const { return control_done_; }
  /// What the left clench would select now: the target of a closed, unconfirmed lasso, else
  /// the target of the held left range pose (kFluid / kControl), else kNone ([seed000 §4.3]).
  core::CommandTarget range_target() const;

  const GestureOptions& options() const { return opts_; }

 private:
  struct Debounce {
    HandPose stable = HandPose::kAbsent;
    HandPose candidate = HandPose::kAbsent;
    int count = 0;
    bool feed(HandPose raw, int frames);  // true when `stable` changed
  };
  struct Sample {
    double t;
    core::Vec2 p;
  };

  void right_leave(HandPose next, double t, std::vector<core::Command>& out);
  void left_change(HandPose prev, HandPose next, const HandState& hand, double t,
                   std::vector<core::Command>& out);
  void right_enter(HandPose prev, HandPose next, const HandState& hand, double t,
                   std::vector<core::Command>& out);
  void follow(const HandState& hand, HandPose raw, double t, std::vector<core::Command>& out);
  void check_reset(double t, std::vector<core::Command>& out);
  void end_stroke(double t, std::vector<core::Command>& out);
  // Touch by hand id (0: the right hand, 1: the left).
  void emit_touch(const HandState& hand, double t, std::vector<core::Command>& out, std::uint8_t id);
  void lift_touch(double t, std::vector<core::Command>& out, std::uint8_t id);
  void follow_touch(const HandState& hand, double t, std::vector<core::Command>& out,
                    std::uint8_t id);
  void clear_modes();

  GestureOptions opts_;
  Debounce left_, right_;
  double last_t_ = 0.0;

  bool stroke_open_ = false;
  core::CommandTarget stroke_target_ = core::CommandTarget::kNone;  // kControl | kLasso
  core::CommandTarget lasso_select_ = core::CommandTarget::kNone;   // kFluid | kControl
  core::Vec2 stroke_last_{};
  bool control_done_ = false;
  core::CommandTarget pending_select_ = core::CommandTarget::kNone;

  bool attracting_ = false;

  bool flow_active_ = false;
  float flow_last_ = 0.0f;
  std::vector<Sample> flow_samples_;

  bool viscosity_active_ = false;
  float viscosity_last_ = 0.0f;

  bool scaling_ = false;

  bool touching_[2] = {};  // per touch hand id
  core::Vec2 touch_ref_[2][finger::kCount + 1] = {};

  bool reset_holding_ = false;
  bool reset_fired_ = false;
  double reset_t0_ = 0.0;
};

}  // namespace flowsculpt::input
