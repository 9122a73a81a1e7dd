#pragma once
/// From Leap frames to what the rest of flowsculpt consumes: input::HandFrame on the 2D canvas
/// (for GestureRecognizer, seed 000 Table 1), the hands' projected skeletons for drawing over
/// the fluid ([seed000 §3]: "By projecting the 3D hands onto the 2D plane, they are being
/// displayed over the simulated fluid"), and 3D brush / hand-sphere Commands for Sketch mode
/// (seed 001).
#include <array>
#include <cstdint>
#include <vector>

#include "core/command.hpp"
#include "core/math.hpp"
#include "input/gesture_table.hpp"
#include "input/hand_state.hpp"
#include "input/leap/fingers.hpp"
#include "input/leap/frame.hpp"

namespace flowsculpt::input::leap {

/// The interaction box's x (right) and y (up) onto the canvas rectangle: one uniform scale, so
/// hands keep their shape, and the box centre on the canvas centre. Depth (z) is dropped.
struct CanvasMapping {
  core::Vec2 canvas_center{0.5f, 0.5f};
  core::Vec2 box_center_mm{0.0f, 200.0f};
  float scale = 1.0f / 235.0f;  ///< canvas metres per device millimetre, > 0

  /// The largest uniform scale at which the box's x–y face fits the canvas.
  static CanvasMapping fit(const InteractionBox& box, const core::Box2& canvas);
  core::Vec2 map(core::Vec3 mm) const {
    return canvas_center + core::Vec2{mm.x - box_center_mm.x, mm.y - box_center_mm.y} * scale;
  }
  /// Canvas metres for a real length [mm].
  float length(float mm) const { return mm * scale; }
};

/// A typical adult hand size H [mm] (fingers.hpp): HandState::pinch is the hand-size
/// normalized interval expressed for this hand, so a small and a large hand pinch alike.
inline constexpr float kReferenceHandMm = 115.0f;

/// GestureOptions whose hand-sized lengths (pinch_touch, together_spread,
/// viscosity_reference, touch_margin) are given in real millimetres of a reference hand and
/// carried onto the canvas by `m`: pinch_touch = 25 mm (Leap tip positions never meet: a
/// pinch bottoms out near 18 mm), together_spread = 30 mm, viscosity_reference = 100 mm,
/// touch_margin = 15 mm. Canvas-resolution lengths (stroke_spacing, touch_min_move) and the
/// rest stay as in `base`.
GestureOptions leap_gesture_options(const CanvasMapping& m, GestureOptions base = {});

/// One hand projected onto the canvas, for drawing: the palm and, per finger, the polyline
/// mcp → pip → dip → tip [canvas m]; `up` as recognized.
struct HandDrawing {
  bool present = false;
  core::Vec2 palm{};
  std::array<std::array<core::Vec2, 4>, finger::kCount> finger{};
  std::array<bool, finger::kCount> up{};
};

/// Dots along a drawing's palm → knuckle and finger polylines, at most `spacing` [m] > 0
/// apart (and the joints themselves): ready for SplatRenderer::draw_overlay as points.
std::vector<core::Vec2> overlay_points(const HandDrawing& hand, float spacing);

/// One hand's recognition result for one frame (both sides per frame in TrackedFrame).
struct TrackedHand {
  bool present = false;
  HandGeometry geometry;
  std::array<bool, finger::kCount> up{};
  const LeapHand* source = nullptr;  ///< into the frame passed to update(); valid until then
};

/// Everything one Leap frame gives.
struct TrackedFrame {
  HandFrame hands;  ///< for GestureRecognizer (canvas metres, t [s] from the first frame)
  HandDrawing left_drawing, right_drawing;
  TrackedHand left, right;
  int extra_hands = 0;  ///< hands beyond the first left and first right one (ignored)
};

/// Leap frames → finger states with hysteresis (per side) → projected HandFrame.
class HandTracker {
 public:
  /// The canvas rectangle [m] that the interaction box maps onto (the scene's container).
  explicit HandTracker(core::Box2 canvas = {{0, 0}, {1, 1}}, FingerOptions fingers = {});
  /// The mapping in use: fitted to the first frame's interaction box (the service reports a
  /// fixed box), until then to the default box.
  const CanvasMapping& mapping() const { return map_; }
  /// Processes the next frame; `t` = (timestamp − first timestamp) / 10⁶ s, never decreasing.
  TrackedFrame update(const LeapFrame& frame);
  void reset();

 private:
  core::Box2 canvas_;
  FingerTracker left_, right_;
  CanvasMapping map_;
  bool started_ = false;
  std::int64_t ts0_ = 0;
  double last_t_ = 0.0;
};

/// The interaction box onto the sketch volume (seed 001): uniform scale, centre on centre,
/// device axes kept (x right, y up, z toward the user) [m per mm]; positions outside the box
/// are clamped onto the volume's boundary.
struct VolumeMapping {
  core::Vec3 volume_center{0.0f, 1.0f, 0.0f};
  core::Vec3 box_center_mm{0.0f, 200.0f, 0.0f};
  float scale = 0.01f;
  static VolumeMapping fit(const InteractionBox& box, const core::Box3& volume);
  core::Vec3 volume_lo{-1.5f, 0.0f, -1.5f}, volume_hi{1.5f, 2.5f, 1.5f};
  core::Vec3 map(core::Vec3 mm) const;
};

/// Tuning of SketchHands.
struct SketchHandOptions {
  /// Right thumb–index interval / H below which the pinch holds (draws) and above which it
  /// releases; a dead band in between. 0 < on < off.
  float pinch_on = 0.25f;
  float pinch_off = 0.35f;
  /// A pinch change counts after this many consecutive frames (≥ 1): a one-frame flicker
  /// never begins or ends a stroke.
  int debounce_frames = 3;
  /// kBrushExtend when the tip moved at least this far [m] in the volume, > 0.
  float brush_spacing = 0.005f;
  /// kHand is re-emitted when the palm moved at least this far [m], > 0.
  float hand_min_move = 0.002f;
};

/// Sketch mode (seed 001 with hands): the right index tip is the brush tip and a right
/// thumb–index pinch draws (kBrushBegin / kBrushExtend / kBrushEnd, direction = the index's
/// dip → tip); the left palm is hand sphere 0 (kHand on at the palm, repeated as it moves;
/// off once the hand is gone for debounce_frames) and the right palm, while it is held open
/// (all five fingers up) and does not pinch, hand sphere 1 (kHand with hand 1; off at once
/// when it draws, after debounce_frames when it closes or is gone). Both hands shape at once.
class SketchHands {
 public:
  explicit SketchHands(core::Box3 volume = {{-1.5f, 0.0f, -1.5f}, {1.5f, 2.5f, 1.5f}},
                       SketchHandOptions options = {});
  /// Commands for one tracked frame (HandTracker output and the frame it came from).
  std::vector<core::Command> update(const TrackedFrame& tracked, const LeapFrame& frame);
  bool drawing() const { return drawing_; }
  const VolumeMapping& mapping() const { return map_; }

 private:
  core::Box3 volume_;
  SketchHandOptions opts_;
  VolumeMapping map_;
  bool fitted_ = false;
  bool pinched_ = false;  // debounced pinch
  int flip_count_ = 0;    // consecutive frames disagreeing with pinched_
  bool drawing_ = false;
  core::Vec3 last_tip_{};
  /// One palm's hand sphere: on, frames without it, where it was last sent.
  struct Palm {
    bool on = false;
    int absent = 0;
    core::Vec3 last{};
  };
  /// kHand Commands for palm `id` (0 left, 1 right) seen at `palm` (present) or not.
  void palm_commands(Palm& p, std::uint8_t id, bool present, core::Vec3 palm, double t,
                     std::vector<core::Command>& out) const;
  Palm palms_[2];
};

}  // namespace flowsculpt::input::leap
