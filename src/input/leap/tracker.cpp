#include "input/leap/tracker.hpp"

#include <algorithm>
#include <cmath>

namespace flowsculpt::input::leap {

using core::Command;
using core::CommandKind;
using core::Vec2;
using core::Vec3;

CanvasMapping CanvasMapping::fit(const InteractionBox& box, const core::Box2& canvas) {
  CanvasMapping m;
  m.canvas_center = (canvas.lo + canvas.hi) * 0.5f;
  m.box_center_mm = {box.center.x, box.center.y};
  const float sx = canvas.width() / box.size.x, sy = canvas.height() / box.size.y;
  const float s = std::min(sx, sy);
  if (std::isfinite(s) && s > 0.0f) m.scale = s;
  return m;
}

GestureOptions leap_gesture_options(const CanvasMapping& m, GestureOptions base) {
  base.pinch_touch = m.length(25.0f);
  base.together_spread = m.length(30.0f);
  base.viscosity_reference = m.length(100.0f);
  base.touch_margin = m.length(15.0f);
  return base;
}

std::vector<Vec2> overlay_points(const HandDrawing& hand, float spacing) {
  std::vector<Vec2> pts;
  if (!hand.present || !(spacing > 0.0f)) return pts;
  auto segment = [&](Vec2 a, Vec2 b) {
    const float len = length(b - a);
    // Bounded: a hand spans well under a metre; clamp the count anyway.
    const int n = std::clamp(int(std::ceil(len / spacing)), 1, 1000);
    for (int k = 0; k < n; ++k) pts.push_back(a + (b - a) * (float(k) / float(n)));
  };
  for (const auto& f : hand.finger) {
    segment(hand.palm, f[0]);
    for (std::size_t j = 0; j + 1 < f.size(); ++j) segment(f[j], f[j + 1]);
    pts.push_back(f.back());
  }
  return pts;
}

HandTracker::HandTracker(core::Box2 canvas, FingerOptions fingers)
    : canvas_(canvas),
      left_(fingers),
      right_(fingers),
      map_(CanvasMapping::fit(InteractionBox{}, canvas)) {}

void HandTracker::reset() {
  left_.lose();
  right_.lose();
  started_ = false;
  last_t_ = 0.0;
  map_ = CanvasMapping::fit(InteractionBox{}, canvas_);
}

TrackedFrame HandTracker::update(const LeapFrame& frame) {
  if (!started_) {
    started_ = true;
    ts0_ = frame.timestamp_us;
    map_ = CanvasMapping::fit(frame.box, canvas_);
  }
  TrackedFrame out;
  double t = double(frame.timestamp_us - ts0_) * 1e-6;
  if (!(t >= last_t_)) t = last_t_;
  last_t_ = t;
  out.hands.t = t;

  const LeapHand* found[2] = {nullptr, nullptr};  // left, right
  for (const LeapHand& h : frame.hands) {
    const int side = h.type == HandType::kLeft ? 0 : 1;
    if (found[side]) {
      ++out.extra_hands;
    } else {
      found[side] = &h;
    }
  }
  FingerTracker* trackers[2] = {&left_, &right_};
  TrackedHand* tracked[2] = {&out.left, &out.right};
  HandState* states[2] = {&out.hands.left, &out.hands.right};
  HandDrawing* drawings[2] = {&out.left_drawing, &out.right_drawing};
  for (int side = 0; side < 2; ++side) {
    const LeapHand* h = found[side];
    if (!h) {
      trackers[side]->lose();
      continue;
    }
    TrackedHand& th = *tracked[side];
    th.present = true;
    th.source = h;
    th.geometry = measure(*h, trackers[side]->options());
    th.up = trackers[side]->update(th.geometry);

    HandState& s = *states[side];
    s.present = true;
    s.palm = map_.map(h->palm);
    for (int f = 0; f < finger::kCount; ++f) {
      s.up[f] = th.up[std::size_t(f)];
      s.tip[f] = map_.map(h->fingers[std::size_t(f)].tip);
    }
    // [seed000 §4.5]'s interval, hand-size normalized, expressed for the reference hand.
    s.pinch = map_.length(th.geometry.pinch * kReferenceHandMm);

    HandDrawing& d = *drawings[side];
    d.present = true;
    d.palm = s.palm;
    d.up = th.up;
    for (std::size_t f = 0; f < d.finger.size(); ++f) {
      const LeapFinger& fg = h->fingers[f];
      d.finger[f] = {map_.map(fg.mcp), map_.map(fg.pip), map_.map(fg.dip), map_.map(fg.tip)};
    }
  }
  return out;
}

VolumeMapping VolumeMapping::fit(const InteractionBox& box, const core::Box3& volume) {
  VolumeMapping m;
  m.volume_center = (volume.lo + volume.hi) * 0.5f;
  m.box_center_mm = box.center;
  m.volume_lo = volume.lo;
  m.volume_hi = volume.hi;
  const Vec3 ext = volume.hi - volume.lo;
  const float s = std::min({ext.x / box.size.x, ext.y / box.size.y, ext.z / box.size.z});
  if (std::isfinite(s) && s > 0.0f) m.scale = s;
  return m;
}

Vec3 VolumeMapping::map(Vec3 mm) const {
  const Vec3 p = volume_center + (mm - box_center_mm) * scale;
  return {std::clamp(p.x, volume_lo.x, volume_hi.x), std::clamp(p.y, volume_lo.y, volume_hi.y),
          std::clamp(p.z, volume_lo.z, volume_hi.z)};
}

SketchHands::SketchHands(core::Box3 volume, SketchHandOptions options)
    : volume_(volume), opts_(options), map_(VolumeMapping::fit(InteractionBox{}, volume)) {
  FS_ASSERT(opts_.pinch_on > 0.0f && opts_.pinch_on < opts_.pinch_off,
            "SketchHands: need 0 < pinch_on < pinch_off");
  FS_ASSERT(opts_.debounce_frames >= 1, "SketchHands: debounce_frames must be >= 1");
  FS_ASSERT(opts_.brush_spacing > 0.0f && opts_.hand_min_move > 0.0f,
            "SketchHands: spacings must be > 0");
}

std::vector<Command> SketchHands::update(const TrackedFrame& tracked, const LeapFrame& frame) {
  if (!fitted_) {
    fitted_ = true;
    map_ = VolumeMapping::fit(frame.box, volume_);
  }
  std::vector<Command> out;
  const double t = tracked.hands.t;
  // A Command of `kind` at `position` (the 3D kinds' field), `on` for the kinds that switch.
  auto make = [&](CommandKind kind, Vec3 position = {}, bool on = false) {
    Command c;
    c.t = t;
    c.kind = kind;
    c.position = position;
    c.on = on;
    return c;
  };

  // Right hand: the brush. The raw pinch with a dead band, then debounced.
  const TrackedHand& r = tracked.right;
  bool raw = false;
  if (r.present) {
    const float p = r.geometry.pinch;
    raw = pinched_ ? !(p > opts_.pinch_off) : p < opts_.pinch_on;
  }
  if (raw != pinched_) {
    if (++flip_count_ >= opts_.debounce_frames) {
      pinched_ = raw;
      flip_count_ = 0;
    }
  } else {
    flip_count_ = 0;
  }
  // A right hand gone for debounce_frames ends the stroke (raw = false); a shorter drop-out
  // neither ends it nor adds a sample.
  if (pinched_ && r.present && r.source) {
    const LeapFinger& index = r.source->fingers[finger::kIndex];
    const Vec3 tip = map_.map(index.tip);
    Vec3 dir = index.tip - index.dip;
    if (!(length(dir) > 1e-3f)) dir = r.geometry.dir;
    if (!drawing_ || length(tip - last_tip_) >= opts_.brush_spacing) {
      Command c = make(drawing_ ? CommandKind::kBrushExtend : CommandKind::kBrushBegin, tip);
      c.direction = dir;
      out.push_back(std::move(c));
      drawing_ = true;
      last_tip_ = tip;
    }
  } else if (!pinched_ && drawing_) {
    out.push_back(make(CommandKind::kBrushEnd));
    drawing_ = false;
  }

  // The palms: the hand spheres ([seed001 eq.2]); the right one only while it does not draw.
  const TrackedHand& l = tracked.left;
  // The right palm pushes only when held open and flat (all five up), so a hand that aims the
  // brush does not push what it is about to draw on.
  const HandState& rs = tracked.hands.right;
  const bool open = rs.up[0] && rs.up[1] && rs.up[2] && rs.up[3] && rs.up[4];
  const bool left = l.present && l.source;
  const bool right = r.present && r.source && open && !pinched_ && !drawing_;
  palm_commands(palms_[0], 0, left, left ? map_.map(l.source->palm) : Vec3{}, t, out);
  if (pinched_ || drawing_) palms_[1].absent = opts_.debounce_frames;  // drawing: lift it now
  palm_commands(palms_[1], 1, right, right ? map_.map(r.source->palm) : Vec3{}, t, out);
  return out;
}

void SketchHands::palm_commands(Palm& p, std::uint8_t id, bool present, Vec3 palm, double t,
                                std::vector<Command>& out) const {
  p.absent = present ? 0 : p.absent + 1;
  Command c{.t = t, .kind = CommandKind::kHand, .on = true, .position = palm, .hand = id};
  if (present) {
    if (!p.on || length(palm - p.last) >= opts_.hand_min_move) {
      out.push_back(c);
      p.on = true;
      p.last = palm;
    }
  } else if (p.on && p.absent >= opts_.debounce_frames) {
    c.on = false, c.position = p.last;
    out.push_back(c);
    p.on = false;
  }
}

}  // namespace flowsculpt::input::leap
