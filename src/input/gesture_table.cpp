#include "input/gesture_table.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/names.hpp"

namespace flowsculpt::input {

using core::Command;
using core::CommandKind;
using core::CommandTarget;
using core::Vec2;

namespace {

bool in_pinch_family(HandPose p) { return p == HandPose::kPinch || p == HandPose::kThumbIndex; }

// A Command of `kind` at `t`; `on` for the kinds that switch something.
Command make(double t, CommandKind kind, bool on = false) {
  Command c;
  c.t = t;
  c.kind = kind;
  c.on = on;
  return c;
}

Vec2 midpoint(Vec2 a, Vec2 b) { return (a + b) * 0.5f; }

// The six points that the touch outline surrounds: palm, then the five tips.
void hand_points(const HandState& hand, Vec2 (&pts)[finger::kCount + 1]) {
  pts[0] = hand.palm;
  for (int f = 0; f < finger::kCount; ++f) pts[f + 1] = hand.tip[f];
}

}  // namespace

std::string_view to_string(HandPose pose) {
  using enum HandPose;
  static constexpr core::Named<HandPose> kNames[] = {{kAbsent, "absent"},
                                                     {kFist, "fist"},
                                                     {kIndex, "index"},
                                                     {kIndexMiddle, "index_middle"},
                                                     {kThumbIndex, "thumb_index"},
                                                     {kPinch, "pinch"},
                                                     {kThumbIndexMiddle, "thumb_index_middle"},
                                                     {kFourTogether, "four_together"},
                                                     {kAllFive, "all_five"},
                                                     {kOther, "other"}};
  static_assert(core::names_every_value(kNames, kOther));
  return core::name_of(kNames, pose);
}

std::string_view to_string(GestureMode mode) {
  using enum GestureMode;
  static constexpr core::Named<GestureMode> kNames[] = {{kIdle, "idle"},
                                                        {kResetHold, "reset_hold"},
                                                        {kDrawingControl, "drawing_control"},
                                                        {kDrawingLasso, "drawing_lasso"},
                                                        {kFlow, "flow"},
                                                        {kViscosity, "viscosity"},
                                                        {kScaling, "scaling"},
                                                        {kRange, "range"}};
  static_assert(core::names_every_value(kNames, kRange));
  return core::name_of(kNames, mode);
}

core::Status validate(const GestureOptions& o) {
  auto bad = [](const char* field, const char* rule) {
    return core::Error{std::string("gesture options: ") + field + " must be " + rule};
  };
  // Written as !(x > 0) so that NaN fails too.
  if (o.debounce_frames < 1) return bad("debounce_frames", ">= 1");
  if (!(o.pinch_touch > 0.0f)) return bad("pinch_touch", "> 0");
  if (!(o.together_spread > 0.0f)) return bad("together_spread", "> 0");
  if (!(o.viscosity_max > 0.0f)) return bad("viscosity_max", "> 0");
  if (!(o.viscosity_reference > 0.0f)) return bad("viscosity_reference", "> 0");
  if (!(o.viscosity_step > 0.0f && o.viscosity_step < 1.0f)) {
    return bad("viscosity_step", "in (0, 1)");
  }
  if (!(o.reset_hold >= 0.0)) return bad("reset_hold", ">= 0");
  if (!(o.flow_gain > 0.0f)) return bad("flow_gain", "> 0");
  if (o.flow_window < 1) return bad("flow_window", ">= 1");
  if (!(o.flow_rel_step >= 0.0f)) return bad("flow_rel_step", ">= 0");
  if (!(o.flow_abs_step >= 0.0f)) return bad("flow_abs_step", ">= 0");
  if (!(o.stroke_spacing > 0.0f)) return bad("stroke_spacing", "> 0");
  if (!(o.touch_margin > 0.0f)) return bad("touch_margin", "> 0");
  if (!(o.touch_min_move > 0.0f)) return bad("touch_min_move", "> 0");
  return {};
}

HandPose classify(const HandState& hand, Side side, const GestureOptions& o) {
  if (!hand.present) return HandPose::kAbsent;
  const bool t = hand.up[finger::kThumb], i = hand.up[finger::kIndex];
  const bool m = hand.up[finger::kMiddle], r = hand.up[finger::kRing];
  const bool p = hand.up[finger::kPinky];
  const bool right = side == Side::kRight;
  if (!t && !i && !m && !r && !p) return HandPose::kFist;
  if (t && i && m && r && p) return HandPose::kAllFive;
  if (right && !t && i && !m && !r && !p) return HandPose::kIndex;
  if (right && !t && i && m && !r && !p) return HandPose::kIndexMiddle;
  if (t && i && !m && !r && !p) {
    return right && hand.pinch < o.pinch_touch ? HandPose::kPinch : HandPose::kThumbIndex;
  }
  if (t && i && m && !r && !p) return HandPose::kThumbIndexMiddle;
  if (!t && i && m && r && p) {  // either hand: the right hand's touch is hand 0, the left's 1
    bool together = true;
    for (int f = finger::kIndex; f < finger::kPinky; ++f) {
      together = together && length(hand.tip[f + 1] - hand.tip[f]) <= o.together_spread;
    }
    if (together) return HandPose::kFourTogether;
  }
  return HandPose::kOther;
}

std::vector<Vec2> hand_outline(const HandState& hand, float margin) {
  FS_ASSERT(margin > 0.0f, "hand_outline: margin must be > 0");
  // Octagon circumscribing the disc of radius `margin`: vertex radius margin / cos(pi / 8).
  constexpr int kSides = 8;
  constexpr double kPi = 3.14159265358979323846;
  const double radius = double(margin) / std::cos(kPi / kSides);
  Vec2 offsets[kSides];
  for (int k = 0; k < kSides; ++k) {
    const double a = 2.0 * kPi * (k + 0.5) / kSides;
    offsets[k] = {float(radius * std::cos(a)), float(radius * std::sin(a))};
  }
  Vec2 centres[finger::kCount + 1];
  hand_points(hand, centres);
  std::vector<Vec2> pts;
  pts.reserve(std::size(centres) * kSides);
  for (Vec2 c : centres) {
    for (Vec2 d : offsets) pts.push_back(c + d);
  }
  // Andrew's monotone chain; collinear points dropped; counter-clockwise.
  std::sort(pts.begin(), pts.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  std::vector<Vec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0f) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0f) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

bool GestureRecognizer::Debounce::feed(HandPose raw, int frames) {
  if (raw == stable) {
    candidate = raw;
    count = 0;
    return false;
  }
  if (raw == candidate) {
    ++count;
  } else {
    candidate = raw;
    count = 1;
  }
  if (count < frames) return false;
  stable = raw;
  count = 0;
  return true;
}

GestureRecognizer::GestureRecognizer(GestureOptions options) : opts_(options) {
  FS_ASSERT(validate(opts_).ok(), "GestureRecognizer: options out of range (see validate)");
  flow_samples_.reserve(std::size_t(opts_.flow_window) + 1);
}

void GestureRecognizer::reset() {
  const GestureOptions o = opts_;
  std::vector<Sample> samples = std::move(flow_samples_);
  *this = GestureRecognizer(o);
  samples.clear();
  flow_samples_ = std::move(samples);  // keep the capacity: no allocation after warm-up
}

void GestureRecognizer::clear_modes() {
  stroke_open_ = false;
  stroke_target_ = lasso_select_ = pending_select_ = CommandTarget::kNone;
  control_done_ = false;
  attracting_ = false;
  flow_active_ = false;
  flow_last_ = 0.0f;
  flow_samples_.clear();
  viscosity_active_ = false;
  scaling_ = false;
  touching_[0] = touching_[1] = false;
}

GestureMode GestureRecognizer::state() const {
  if (reset_holding_) return GestureMode::kResetHold;
  if (stroke_open_) {
    return stroke_target_ == CommandTarget::kLasso ? GestureMode::kDrawingLasso
                                                   : GestureMode::kDrawingControl;
  }
  if (flow_active_) return GestureMode::kFlow;
  if (viscosity_active_) return GestureMode::kViscosity;
  if (scaling_) return GestureMode::kScaling;
  if (range_target() != CommandTarget::kNone) return GestureMode::kRange;
  return GestureMode::kIdle;
}

CommandTarget GestureRecognizer::range_target() const {
  if (pending_select_ != CommandTarget::kNone) return pending_select_;
  if (left_.stable == HandPose::kThumbIndex) return CommandTarget::kFluid;
  if (left_.stable == HandPose::kThumbIndexMiddle) return CommandTarget::kControl;
  return CommandTarget::kNone;
}

std::vector<Command> GestureRecognizer::update(const HandFrame& frame) {
  double t = frame.t;
  if (!(t >= last_t_)) t = last_t_;  // also NaN; last_t_ starts at 0
  last_t_ = t;

  std::vector<Command> out;
  const HandPose raw_left = classify(frame.left, Side::kLeft, opts_);
  const HandPose raw_right = classify(frame.right, Side::kRight, opts_);
  const HandPose prev_left = left_.stable, prev_right = right_.stable;
  const bool left_changed = left_.feed(raw_left, opts_.debounce_frames);
  const bool right_changed = right_.feed(raw_right, opts_.debounce_frames);

  // Fixed order within a frame: the right hand leaves its pose, the left hand acts, the right
  // hand enters its new pose, positions are followed, then the reset hold is checked.
  if (right_changed) right_leave(right_.stable, t, out);
  if (left_changed) left_change(prev_left, left_.stable, frame.left, t, out);
  if (right_changed) right_enter(prev_right, right_.stable, frame.right, t, out);
  if (raw_right != HandPose::kAbsent) follow(frame.right, raw_right, t, out);
  if (raw_left != HandPose::kAbsent) follow_touch(frame.left, t, out, 1);
  check_reset(t, out);
  return out;
}

void GestureRecognizer::end_stroke(double t, std::vector<Command>& out) {
  Command c = make(t, CommandKind::kStrokeEnd);
  c.target = stroke_target_;
  out.push_back(std::move(c));
  if (stroke_target_ == CommandTarget::kControl) {
    control_done_ = true;
  } else {
    pending_select_ = lasso_select_;
  }
  stroke_open_ = false;
}

void GestureRecognizer::right_leave(HandPose next, double t, std::vector<Command>& out) {
  if (stroke_open_) end_stroke(t, out);
  if (flow_active_) {
    if (flow_last_ != 0.0f) {
      Command c = make(t, CommandKind::kFlow);
      c.value = 0.0f;
      out.push_back(std::move(c));
    }
    flow_active_ = false;
    flow_last_ = 0.0f;
    flow_samples_.clear();
  }
  if (viscosity_active_ && !in_pinch_family(next)) viscosity_active_ = false;
}

void GestureRecognizer::left_change(HandPose prev, HandPose next, const HandState& hand, double t,
                                    std::vector<Command>& out) {
  // The left hand's touch ([seed000 §4.6] with either hand): .IMRP together puts its outline
  // down (hand 1) or, again, lifts it; gone, it lifts.
  if (next == HandPose::kFourTogether) {
    if (touching_[1]) lift_touch(t, out, 1);
    else touching_[1] = true, emit_touch(hand, t, out, 1);
  }
  if (next == HandPose::kAbsent && touching_[1]) lift_touch(t, out, 1);
  if (prev == HandPose::kFist && attracting_) {
    out.push_back(make(t, CommandKind::kAttract, false));
    attracting_ = false;
  }
  if (next != HandPose::kFist) return;
  // The clench: confirms a lasso (closing it first if it is still being drawn), else attracts.
  if (stroke_open_ && stroke_target_ == CommandTarget::kLasso) end_stroke(t, out);
  if (pending_select_ != CommandTarget::kNone) {
    Command c = make(t, CommandKind::kSelect);
    c.target = pending_select_;
    out.push_back(std::move(c));
    pending_select_ = CommandTarget::kNone;
    return;
  }
  out.push_back(make(t, CommandKind::kAttract, true));
  attracting_ = true;
}

void GestureRecognizer::emit_touch(const HandState& hand, double t, std::vector<Command>& out,
                                   std::uint8_t id) {
  Command c = make(t, CommandKind::kTouch, true);
  c.points = hand_outline(hand, opts_.touch_margin);
  c.hand = id;
  out.push_back(std::move(c));
  hand_points(hand, touch_ref_[id]);
}

void GestureRecognizer::lift_touch(double t, std::vector<Command>& out, std::uint8_t id) {
  Command c = make(t, CommandKind::kTouch, false);
  c.hand = id;
  out.push_back(std::move(c));
  touching_[id] = false;
}

void GestureRecognizer::follow_touch(const HandState& hand, double t, std::vector<Command>& out,
                                     std::uint8_t id) {
  if (!touching_[id]) return;
  Vec2 pts[finger::kCount + 1];
  hand_points(hand, pts);
  bool moved = false;
  for (std::size_t i = 0; i < std::size(pts); ++i) {
    moved = moved || length(pts[i] - touch_ref_[id][i]) >= opts_.touch_min_move;
  }
  if (moved) emit_touch(hand, t, out, id);
}

void GestureRecognizer::right_enter(HandPose prev, HandPose next, const HandState& hand, double t,
                                    std::vector<Command>& out) {
  switch (next) {
    case HandPose::kIndex: {
      if (left_.stable == HandPose::kThumbIndex || left_.stable == HandPose::kThumbIndexMiddle) {
        stroke_target_ = CommandTarget::kLasso;
        lasso_select_ =
            left_.stable == HandPose::kThumbIndex ? CommandTarget::kFluid : CommandTarget::kControl;
      } else {
        stroke_target_ = CommandTarget::kControl;
        pending_select_ = CommandTarget::kNone;  // an unconfirmed lasso is abandoned
      }
      stroke_open_ = true;
      stroke_last_ = hand.tip[finger::kIndex];
      Command c = make(t, CommandKind::kStrokeBegin);
      c.target = stroke_target_;
      c.point = stroke_last_;
      out.push_back(std::move(c));
      break;
    }
    case HandPose::kIndexMiddle:
      if (control_done_) {
        flow_active_ = true;
        flow_last_ = 0.0f;
        flow_samples_.clear();  // follow() takes the first sample in this same frame
      }
      break;
    case HandPose::kThumbIndexMiddle:
      if (prev == HandPose::kIndexMiddle && !scaling_) {
        out.push_back(make(t, CommandKind::kScale, true));
        scaling_ = true;
      }
      break;
    case HandPose::kPinch:
      if (!viscosity_active_) {
        Command c = make(t, CommandKind::kViscosityBegin);
        c.value = opts_.viscosity_max;
        out.push_back(std::move(c));
        viscosity_active_ = true;
        viscosity_last_ = std::clamp(hand.pinch / opts_.viscosity_reference, 0.0f, 1.0f);
      }
      break;
    case HandPose::kFourTogether:
      if (!touching_[0]) {
        touching_[0] = true;
        emit_touch(hand, t, out, 0);
      } else {
        lift_touch(t, out, 0);
      }
      break;
    case HandPose::kAllFive:
    case HandPose::kAbsent:
      if (scaling_) {
        out.push_back(make(t, CommandKind::kScale, false));
        scaling_ = false;
      }
      if (next == HandPose::kAbsent && touching_[0]) lift_touch(t, out, 0);
      break;
    case HandPose::kFist:
    case HandPose::kThumbIndex:
    case HandPose::kOther:
      break;
  }
}

void GestureRecognizer::follow(const HandState& hand, HandPose raw, double t,
                               std::vector<Command>& out) {
  // Positions are read only from frames whose own pose agrees with the debounced one, so a
  // flicker frame (often a tracking glitch) adds no stroke point and no speed sample.
  if (stroke_open_ && raw == HandPose::kIndex) {
    const Vec2 tip = hand.tip[finger::kIndex];
    if (length(tip - stroke_last_) >= opts_.stroke_spacing) {
      Command c = make(t, CommandKind::kStrokeExtend);
      c.target = stroke_target_;
      c.point = tip;
      out.push_back(std::move(c));
      stroke_last_ = tip;
    }
  }
  if (flow_active_ && raw == HandPose::kIndexMiddle) {
    if (flow_samples_.size() == std::size_t(opts_.flow_window) + 1) {
      flow_samples_.erase(flow_samples_.begin());
    }
    flow_samples_.push_back({t, midpoint(hand.tip[finger::kIndex], hand.tip[finger::kMiddle])});
    const double span = flow_samples_.back().t - flow_samples_.front().t;
    if (flow_samples_.size() >= 2 && span > 0.0) {
      double path = 0.0;
      for (std::size_t i = 1; i < flow_samples_.size(); ++i) {
        path += double(length(flow_samples_[i].p - flow_samples_[i - 1].p));
      }
      const float value = float(double(opts_.flow_gain) * path / span);
      const float step = std::max(opts_.flow_rel_step * flow_last_, opts_.flow_abs_step);
      if (std::fabs(value - flow_last_) > step) {
        Command c = make(t, CommandKind::kFlow);
        c.value = value;
        out.push_back(std::move(c));
        flow_last_ = value;
      }
    }
  }
  if (viscosity_active_ && in_pinch_family(raw)) {
    const float s = std::clamp(hand.pinch / opts_.viscosity_reference, 0.0f, 1.0f);
    if (std::fabs(s - viscosity_last_) > opts_.viscosity_step) {
      Command c = make(t, CommandKind::kViscosity);
      c.value = s;
      out.push_back(std::move(c));
      viscosity_last_ = s;
    }
  }
  follow_touch(hand, t, out, 0);
}

void GestureRecognizer::check_reset(double t, std::vector<Command>& out) {
  const bool held = left_.stable == HandPose::kAllFive && right_.stable == HandPose::kAllFive;
  if (!held) {
    reset_holding_ = false;
    reset_fired_ = false;
    return;
  }
  if (reset_fired_) return;
  if (!reset_holding_) {
    reset_holding_ = true;
    reset_t0_ = t;
  }
  if (t - reset_t0_ >= opts_.reset_hold) {
    out.push_back(make(t, CommandKind::kReset));
    clear_modes();
    reset_holding_ = false;
    reset_fired_ = true;
  }
}

}  // namespace flowsculpt::input
