#include "sph2d/shape.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/hash.hpp"
#include "core/polygon.hpp"
#include "core/simd.hpp"
#include "sph2d/kernel.hpp"
#include "sph2d/neighbours.hpp"

namespace flowsculpt::sph2d {

namespace {

using core::Command;
using core::CommandKind;
using core::CommandTarget;

core::Error command_error(const Command& c, const std::string& what) {
  return core::Error{std::string(core::to_string(c.kind)) + ": " + what};
}

/// Resamples a polyline at arc-length spacing `ds`; returns points and unit tangents.
void resample(const std::vector<Vec2>& line, float ds, bool closed, std::vector<Vec2>& pts,
              std::vector<Vec2>& tangents) {
  std::vector<Vec2> path = line;
  if (closed) path.push_back(line.front());
  float carry = 0.0f;  // arc length since the last emitted point
  pts.push_back(path.front());
  Vec2 first_dir{0, 0};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec2 a = path[k - 1], d = path[k] - a;
    const float len = core::length(d);
    if (len <= 0) continue;
    const Vec2 dir = d * (1.0f / len);
    if (tangents.empty()) first_dir = dir, tangents.push_back(dir);
    float along = ds - carry;
    while (along <= len) {
      pts.push_back(a + dir * along);
      tangents.push_back(dir);
      along += ds;
    }
    carry = len - (along - ds);
  }
  if (tangents.empty()) tangents.push_back(first_dir);  // a single point: no direction
  // A closed loop's last sample may sit on top of the first one.
  if (closed && pts.size() > 2 && core::length(pts.back() - pts.front()) < 0.5f * ds) {
    pts.pop_back();
    tangents.pop_back();
  }
}

/// What the control-field kernel reads: control particles sorted by the cells of `grid`
/// (padded by 8 so full-width loads stay in bounds) and the fluid particles to evaluate.
struct FieldCtx {
  const core::UniformGrid* grid;
  const float *sx, *sy, *stx, *sty, *salpha;
  float support2, inv_h, sigma;
  const float *x, *y;
  const std::uint32_t* id;
  const std::uint8_t* selected;  // by id
  float *ax, *ay, *tx, *ty, *w;  // out, by id
};

using core::simd::f8;
using core::simd::i8;
namespace simd = core::simd;

/// For fluid particles [begin, end): Σ_c α_c r̂_ic W(r_ic, h_c) ([seed000 eq.2] without w/ρ_i),
/// Σ_c W t_c and Σ_c W over the control particles in the 3 × 3 cells around each. 8 lanes,
/// partial sums combined in lane order: identical on every ISA clone and thread count.
__attribute__((target_clones("avx2", "default")))
void control_field_simd(const FieldCtx& ctx, std::int64_t begin, std::int64_t end) {
  const FieldCtx c = ctx;  // a copy no store can change: its constants stay in registers
  for (std::int64_t i = begin; i < end; ++i) {
    const std::uint32_t id = c.id[i];
    if (!c.selected[id]) continue;
    const float px = c.x[i], py = c.y[i];
    f8 ax{}, ay{}, tx{}, ty{}, ws{};
    for_each_candidate<8>(
        rows_around(*c.grid, px, py), c.sx, c.sy, px, py, c.support2,
        [&](const Candidates<8>& k) __attribute__((always_inline)) {
          const i8 in = k.in & (k.r2 > 0.0f);
          const f8 r = simd::sqrt(k.r2);
          const f8 wk = simd::keep(in, c.sigma * spline_shape(r * c.inv_h));
          const f8 s = simd::keep(in, simd::load(c.salpha + k.j0) * wk / r);
          ax -= s * k.dx, ay -= s * k.dy;  // k.dx = x_i − x_c: towards the control particle
          tx += wk * simd::load(c.stx + k.j0), ty += wk * simd::load(c.sty + k.j0);
          ws += wk;
        });
    c.ax[id] = simd::sum(ax), c.ay[id] = simd::sum(ay);
    c.tx[id] = simd::sum(tx), c.ty[id] = simd::sum(ty);
    c.w[id] = simd::sum(ws);
  }
}

/// The outline of a closed control stroke with its signed distance on a grid over its
/// bounding box grown by half its size (a particle farther out reads the border's value plus
/// its distance to the border).
detail::ShapeState::Outline make_outline(const std::vector<Vec2>& line, std::uint32_t set,
                                         float spacing) {
  detail::ShapeState::Outline o;
  o.set = set;
  o.area = std::abs(core::signed_area(line));
  o.centroid = core::area_centroid(line);
  const Box2 b = core::bounds(line);
  const float margin = 0.5f * std::max(b.width(), b.height());
  o.cell = std::max(spacing, std::max(b.width(), b.height()) / 256.0f);
  o.lo = {b.lo.x - margin, b.lo.y - margin};
  o.cols = int(std::ceil((b.width() + 2 * margin) / o.cell)) + 1;
  o.rows = int(std::ceil((b.height() + 2 * margin) / o.cell)) + 1;
  o.sdf.resize(std::size_t(o.cols) * o.rows);
  for (int y = 0; y < o.rows; ++y)
    for (int x = 0; x < o.cols; ++x) {
      const Vec2 p{o.lo.x + x * o.cell, o.lo.y + y * o.cell};
      const float d = core::length(core::closest_on_boundary(line, p) - p);
      o.sdf[std::size_t(y) * o.cols + x] = core::inside(line, p) ? -d : d;
    }
  return o;
}

}  // namespace

float detail::ShapeState::Outline::distance(Vec2 p, Vec2& gradient) const {
  // Bilinear in the cell; outside the grid, the border's value plus the distance to it.
  const float gx = (p.x - lo.x) / cell, gy = (p.y - lo.y) / cell;
  const float cx = std::clamp(gx, 0.0f, float(cols - 1) - 1e-3f);
  const float cy = std::clamp(gy, 0.0f, float(rows - 1) - 1e-3f);
  const int x0 = int(cx), y0 = int(cy);
  const float fx = cx - x0, fy = cy - y0;
  auto at = [&](int x, int y) { return sdf[std::size_t(y) * cols + x]; };
  const float d00 = at(x0, y0), d10 = at(x0 + 1, y0), d01 = at(x0, y0 + 1), d11 = at(x0 + 1, y0 + 1);
  const float d = (d00 * (1 - fx) + d10 * fx) * (1 - fy) + (d01 * (1 - fx) + d11 * fx) * fy;
  Vec2 g{((d10 - d00) * (1 - fy) + (d11 - d01) * fy) / cell,
         ((d01 - d00) * (1 - fx) + (d11 - d10) * fx) / cell};
  const Vec2 off{(gx - cx) * cell, (gy - cy) * cell};
  const float out = core::length(off);
  if (out > 0.0f) g = off * (1.0f / out);  // beyond the grid: away from it
  const float gl = core::length(g);
  gradient = gl > 0.0f ? g * (1.0f / gl) : Vec2{};
  return d + out;
}

// ---------------------------------------------------------------------------------------------

ShapeEngine::ShapeEngine(const SceneDesc& scene, SolverOptions options, ShapeParams params)
    : detail::ShapeState(scene, options, params),
      scene_(scene),
      options_(options),
      initial_params_(params),
      initial_(solver_) {
  FS_ASSERT(validate(params).ok(), "ShapeEngine needs valid ShapeParams");
  if (scene.settle > 0) solver_.settle(scene.settle, 0.05);
  fluid_selected_.assign(solver_.count(), 1);
  initial_ = solver_;
  max_particles_ =
      scene.max_particles > 0 ? scene.max_particles : default_max_particles(solver_.count());
  fluid_rgba_ =
      (scene.blocks.empty() ? scene.polygons.front().color : scene.blocks.front().color).packed();
  install_forces();
  last_call_ = solver_.time();
}

void ShapeEngine::install_forces() {
  force_handle_ = solver_.add_external_force([this](const ForceContext& c) { control_forces(c); });
}

ShapeEngine::Snapshot ShapeEngine::snapshot() const {
  Snapshot s(static_cast<const detail::ShapeState&>(*this));
  s.state_.solver_.remove_external_force(force_handle_);  // never a pointer to this engine
  return s;
}

void ShapeEngine::restore(const Snapshot& snapshot) {
  static_cast<detail::ShapeState&>(*this) = snapshot.state_;  // vectors reuse their memory
  install_forces();
}

float ShapeEngine::control_spacing() const {
  return params_.control_spacing > 0 ? std::max(params_.control_spacing, scene_.spacing)
                                     : 4.0f * scene_.spacing;
}

float ShapeEngine::control_radius() const {
  return params_.control_radius > 0 ? params_.control_radius : control_spacing();
}

float ShapeEngine::scale() const {
  if (scale_mode_ == ScaleMode::kOff) return 1.0f;
  if (scale_mode_ == ScaleMode::kHold) return scale_hold_;
  // Narrow at scale_rate down to scale_min, then spread at the same rate up to scale_max.
  const double t = time() - scale_t0_;
  const double t_turn = (1.0 - params_.scale_min) / params_.scale_rate;
  if (t <= t_turn) return float(1.0 - params_.scale_rate * t);
  return float(std::min<double>(params_.scale_max,
                                params_.scale_min + params_.scale_rate * (t - t_turn)));
}

ControlView ShapeEngine::controls() const { return {cx_, cy_, csel_, cset_, alpha_}; }

core::Status ShapeEngine::apply(const Command& c) {
  field_valid_ = false;  // any command may change what the control field sums
  switch (c.kind) {
    case CommandKind::kStrokeBegin:
      if (c.target != CommandTarget::kControl && c.target != CommandTarget::kLasso)
        return command_error(c, "target must be control or lasso");
      if (!stroke_.empty()) finish_stroke();
      stroke_target_ = c.target;
      stroke_.assign(1, c.point);
      return {};
    case CommandKind::kStrokeExtend:
      if (stroke_.empty()) return command_error(c, "no stroke begun");
      stroke_.push_back(c.point);
      return {};
    case CommandKind::kStrokeEnd:
      if (stroke_.empty()) return command_error(c, "no stroke begun");
      finish_stroke();
      return {};
    case CommandKind::kAttract:
      attract_ = c.on;
      return {};
    case CommandKind::kFlow:
      if (!(c.value >= 0.0f)) return command_error(c, "speed must be >= 0");
      flow_speed_ = c.value;
      return {};
    case CommandKind::kSelect:
      return apply_select(c);
    case CommandKind::kScale:
      return apply_scale(c);
    case CommandKind::kViscosityBegin:
      if (!(c.value > 0.0f && c.value <= 1.0f)) return command_error(c, "nu_max must be in (0, 1]");
      viscosity_max_ = c.value;
      return {};
    case CommandKind::kViscosity:
      if (viscosity_max_ < 0) return command_error(c, "no viscosity_begin before it");
      if (!(c.value >= 0.0f && c.value <= 1.0f)) return command_error(c, "s must be in [0, 1]");
      // [seed000 §4.5]: ν from the normalized thumb–index distance, ν_max latched at the start.
      solver_.physics().viscosity = c.value * viscosity_max_;
      return {};
    case CommandKind::kTouch:
      return apply_touch(c);
    case CommandKind::kReset:
      apply_reset();
      return {};
    case CommandKind::kSetParam:
      return set_param(params_, solver_.physics(), c.name, c.value);
    case CommandKind::kBlow:
      return apply_blow(c);
    case CommandKind::kEmit:
      return apply_emit(c);
    case CommandKind::kSymmetry:
      return apply_symmetry(c);
    case CommandKind::kBrushBegin:
    case CommandKind::kBrushExtend:
    case CommandKind::kBrushEnd:
    case CommandKind::kHand:
    case CommandKind::kErase:
    case CommandKind::kFreeze:
    case CommandKind::kPause:
    case CommandKind::kPreset:
    case CommandKind::kModulate:
    case CommandKind::kRecolor:
    case CommandKind::kAdjustColor:
      return command_error(c, "a 3D sketch command (seed 001); this is a 2D liquid scene");
  }
  return command_error(c, "unknown command");
}

// Select: the fluid or control particles inside the lasso become the range.
core::Status ShapeEngine::apply_select(const Command& c) {
  if (lasso_.size() < 3) return command_error(c, "no range drawn (draw a lasso first)");
  if (c.target == CommandTarget::kFluid) {
    const auto x = solver_.x(), y = solver_.y();
    const auto id = solver_.id();
    for (std::uint32_t i = 0; i < solver_.count(); ++i)
      fluid_selected_[id[i]] = core::inside(lasso_, {x[i], y[i]}) ? 1 : 0;
    fluid_range_ = true;
    return {};
  }
  if (c.target == CommandTarget::kControl) {
    if (cx_.empty()) return command_error(c, "no control particles drawn");
    for (std::size_t k = 0; k < cx_.size(); ++k)
      csel_[k] = core::inside(lasso_, {cx_[k], cy_[k]}) ? 1 : 0;
    return {};
  }
  return command_error(c, "target must be fluid or control");
}

// Scaling on (bake the controls, scale the selection about its centroid) or off (hold).
core::Status ShapeEngine::apply_scale(const Command& c) {
  if (!c.on) {
    if (scale_mode_ == ScaleMode::kNarrow || scale_mode_ == ScaleMode::kSpread) {
      scale_hold_ = scale();
      scale_mode_ = ScaleMode::kHold;
    }
    return {};
  }
  if (cx_.empty()) return command_error(c, "no control particles drawn");
  // Bake the current positions as the new base; scale the selection (all when none is
  // selected) about its centroid.
  update_controls();
  const bool any = std::find(csel_.begin(), csel_.end(), std::uint8_t{1}) != csel_.end();
  double sx = 0, sy = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < cx_.size(); ++k) {
    bx_[k] = cx_[k], by_[k] = cy_[k];
    if (any && !csel_[k]) continue;
    sx += cx_[k], sy += cy_[k], ++n;
  }
  if (!any) std::fill(csel_.begin(), csel_.end(), std::uint8_t{1});
  scale_center_ = {float(sx / double(n)), float(sy / double(n))};
  for (Outline& o : outlines_) o.base_k = o.k, o.base_o = o.o;
  scale_t0_ = time();
  scale_mode_ = ScaleMode::kNarrow;
  return {};
}

// Touch: a hand's outline becomes a moving obstacle (one per hand id), or is lifted; the
// other hand's stays as it is.
core::Status ShapeEngine::apply_touch(const Command& c) {
  if (c.hand >= core::kMaxHands) return command_error(c, "hand id must be 0 or 1");
  std::vector<Vec2>& outline = c.hand == 0 ? hand_ : hands_more_[c.hand - 1];
  double& since = c.hand == 0 ? hand_t_ : hands_more_t_[c.hand - 1];
  if (!c.on) {
    solver_.clear_moving_obstacle(c.hand);
    outline.clear();
    return {};
  }
  if (c.points.size() < 3) return command_error(c, "the hand outline needs 3 points");
  // The hand's velocity from the motion of its outline's centroid since the last update.
  auto centroid = [](const std::vector<Vec2>& p) {
    double x = 0, y = 0;
    for (Vec2 q : p) x += q.x, y += q.y;
    return Vec2{float(x / double(p.size())), float(y / double(p.size()))};
  };
  Vec2 velocity{};
  if (!outline.empty() && time() > since) {
    velocity = (centroid(c.points) - centroid(outline)) * float(1.0 / (time() - since));
  }
  outline = c.points;
  since = time();
  solver_.set_moving_obstacle(outline, velocity, c.hand);
  return {};
}

// Symmetry: later control strokes are drawn again once per copy (core/symmetry.hpp).
core::Status ShapeEngine::apply_symmetry(const Command& c) {
  const core::Symmetry y = core::symmetry_of(c);
  if (!(y.radial >= 1 && y.radial <= core::kMaxRadialOrder))
    return command_error(c, "the radial order must be 1..24");
  if ((y.mirror & ~(core::kMirrorX | core::kMirrorY)) != 0)
    return command_error(c, "a 2D scene mirrors across x and y only (no z plane)");
  symmetry_ = y;
  return {};
}

// Reset: the scene as loaded, every control and tool cleared (symmetry, a drawing setting,
// stays).
void ShapeEngine::apply_reset() {
  solver_ = initial_;  // without a hook: install this engine's own
  install_forces();
  params_ = initial_params_;
  cx_.clear(), cy_.clear(), bx_.clear(), by_.clear(), tx_.clear(), ty_.clear();
  alpha_.clear(), csel_.clear(), cset_.clear();
  outlines_.clear();
  next_set_ = 1;
  stroke_.clear(), lasso_.clear(), hand_.clear();
  for (auto& h : hands_more_) h.clear();
  hands_more_t_ = {};  // symmetry stays: a drawing setting, not part of the scene
  stroke_target_ = CommandTarget::kNone;
  fluid_selected_.assign(solver_.count(), 1);
  fluid_range_ = false;
  emitter_ = {};
  attract_ = false;
  flow_speed_ = 0.0f;
  scale_mode_ = ScaleMode::kOff;
  scale_hold_ = 1.0f;
  viscosity_max_ = -1.0f;
  hand_t_ = 0.0;
  blow_level_ = 0.0f, blow_apex_ = {}, blow_axis_ = {0, -1};
  last_call_ = solver_.time(), fluid_travel_ = 0.0f;
}

// Blowing on the liquid: the cone's level, apex and axis.
core::Status ShapeEngine::apply_blow(const Command& c) {
  // [seed001 §4.5.2] on the 2D liquid: apex position.xy, axis direction.xy.
  if (!(c.value >= 0.0f && std::isfinite(c.value))) return command_error(c, "level must be >= 0");
  if (c.value == 0.0f) {
    blow_level_ = 0.0f;
    return {};
  }
  const float len = std::sqrt(c.direction.x * c.direction.x + c.direction.y * c.direction.y);
  if (!(len > 1e-6f) || !std::isfinite(len))
    return command_error(c, "the cone axis (dir) has no x, y component");
  if (!std::isfinite(c.position.x) || !std::isfinite(c.position.y))
    return command_error(c, "the apex (pos) must be finite");
  blow_level_ = c.value;
  blow_apex_ = {c.position.x, c.position.y};
  blow_axis_ = {c.direction.x / len, c.direction.y / len};
  return {};
}

core::Status ShapeEngine::apply_emit(const Command& c) {
  if (!c.on) {
    emitter_.on = false;
    return {};
  }
  const Box2 box = scene_.container;
  const Vec2 d{c.direction.x, c.direction.y};
  const float len = core::length(d);
  if (!(len > 0.0f) || !std::isfinite(len))
    return command_error(c, "dir must be a direction [x, y], not zero");
  if (!(c.value > 0.0f && c.value <= 100.0f))
    return command_error(c, "speed (value) must be in (0, 100] m/s");
  if (!(c.width > 0.0f && c.width <= std::max(box.width(), box.height())))
    return command_error(c, "width must be positive and at most the container's larger side");
  if (!(c.point.x >= box.lo.x && c.point.x <= box.hi.x && c.point.y >= box.lo.y &&
        c.point.y <= box.hi.y))
    return command_error(c, "the nozzle centre (x, y) lies outside the container");
  if (c.rgba != 0 && (c.rgba >> 24) == 0) return command_error(c, "color: alpha 0 is invisible");
  if (emitter_.on) {
    emitter_.travel += emitter_.speed * float(time() - emitter_.last_time);  // keep the phase
  } else {
    emitter_.travel = scene_.spacing;  // the first row leaves at once
  }
  emitter_.last_time = time();
  emitter_.on = true;
  emitter_.centre = c.point;
  emitter_.direction = d * (1.0f / len);
  emitter_.speed = c.value;
  emitter_.width = c.width;
  emitter_.rgba = c.rgba != 0 ? c.rgba : fluid_rgba_;
  return {};
}

void ShapeEngine::emit_rows() {
  Emitter& e = emitter_;
  if (!e.on) return;
  const double now = time();
  e.travel += e.speed * float(now - e.last_time);
  e.last_time = now;
  const float dx = scene_.spacing;
  while (e.travel >= dx) {
    e.travel -= dx;
    // This row left the nozzle travel / speed ago: it has come `travel` along the axis since.
    emit_row(e.centre + e.direction * e.travel);
  }
}

void ShapeEngine::emit_row(Vec2 centre) {
  const Emitter& e = emitter_;
  const float dx = scene_.spacing;
  const int across = std::max(1, int(std::lround(e.width / dx)));
  const Vec2 side{-e.direction.y, e.direction.x};
  emit_row_.clear();
  for (int k = 0; k < across; ++k)
    emit_row_.push_back(centre + side * ((float(k) - 0.5f * float(across - 1)) * dx));
  // Skip positions crowded by liquid already there (one pass over the particles near the row).
  const float r = kEmitClearance * dx, r2 = r * r;
  const Box2 b = core::bounds(emit_row_);
  const auto x = solver_.x(), y = solver_.y();
  emit_blocked_.assign(emit_row_.size(), 0);
  for (std::uint32_t i = 0; i < solver_.count(); ++i) {
    if (x[i] < b.lo.x - r || x[i] > b.hi.x + r || y[i] < b.lo.y - r || y[i] > b.hi.y + r) continue;
    for (std::size_t k = 0; k < emit_row_.size(); ++k) {
      const float ex = emit_row_[k].x - x[i], ey = emit_row_[k].y - y[i];
      if (ex * ex + ey * ey < r2) emit_blocked_[k] = 1;
    }
  }
  std::size_t kept = 0;
  for (std::size_t k = 0; k < emit_row_.size(); ++k)
    if (!emit_blocked_[k]) emit_row_[kept++] = emit_row_[k];
  emit_row_.resize(kept);
  const std::uint32_t added =
      solver_.add_particles(emit_row_, e.direction * e.speed, e.rgba, max_particles_);
  if (added == 0) return;
  fluid_selected_.resize(solver_.count(), fluid_range_ ? 0 : 1);  // ids are 0 .. count - 1
  field_valid_ = false;  // the control field is kept per particle id
}

void ShapeEngine::finish_stroke() {
  if (stroke_target_ == CommandTarget::kLasso) {
    lasso_ = stroke_;
  } else if (stroke_target_ == CommandTarget::kControl) {
    // Each copy is a stroke of its own, as if drawn after the one before (one set each).
    for (const core::SymmetryMap& m : core::symmetry_maps_2d(symmetry_)) {
      std::vector<Vec2> copy = stroke_;
      for (Vec2& p : copy) p = m.point(p);
      add_control_set(copy);
    }
  }
  stroke_.clear();
  stroke_target_ = CommandTarget::kNone;
}

void ShapeEngine::add_control_set(const std::vector<Vec2>& raw) {
  const float ds = control_spacing();
  const Box2 box = scene_.container;
  std::vector<Vec2> line;
  line.reserve(raw.size());
  for (Vec2 p : raw)
    line.push_back({std::clamp(p.x, box.lo.x, box.hi.x), std::clamp(p.y, box.lo.y, box.hi.y)});
  float length = 0;
  for (std::size_t k = 1; k < line.size(); ++k) length += core::length(line[k] - line[k - 1]);
  // A trajectory that ends where it began outlines a shape: it is closed and its inside is
  // filled with control particles too, so the fluid fills the shape rather than its rim. One
  // drawn wholly inside another closed shape cuts a hole in it instead (the even-odd fill of
  // drawing programs and font outlines: a ring is two circles).
  const bool closed =
      line.size() >= 3 && length > 4 * ds && core::length(line.back() - line.front()) < 2 * ds;
  update_controls();  // bake any scaling in progress into the existing particles
  const int parent = closed ? enclosing_outline(line) : -1;
  std::vector<Vec2> pts, tan;
  resample(line, ds, closed, pts, tan);
  std::uint32_t set = next_set_++;
  if (closed) {
    // Kept a kernel support 2h inside the filled side of the outline, so that a filled shape
    // covers every control particle ([seed000 eq.3]: α → 0, the pull stops) instead of the rim pulling
    // outward for ever.
    const float inset = std::max(2.0f * solver_.kernel().h, 0.25f * ds);
    if (parent < 0) {
      fill_outline(line, ds, inset, pts, tan);
      outlines_.push_back(make_outline(line, set, solver_.spacing()));
    } else {
      set = cut_hole(line, std::size_t(parent), inset, pts, tan);
    }
  }
  for (std::size_t k = 0; k < pts.size(); ++k) {
    cx_.push_back(pts[k].x), cy_.push_back(pts[k].y);
    bx_.push_back(pts[k].x), by_.push_back(pts[k].y);
    tx_.push_back(tan[k].x), ty_.push_back(tan[k].y);
    alpha_.push_back(1.0f);
    csel_.push_back(0);
    cset_.push_back(set);
  }
  if (scale_mode_ != ScaleMode::kOff) {
    // New particles join unscaled: the scaling so far is baked into the old ones.
    scale_hold_ = scale();
    scale_mode_ = ScaleMode::kHold;
  }
}

void ShapeEngine::fill_outline(const std::vector<Vec2>& line, float ds, float inset,
                               std::vector<Vec2>& pts, std::vector<Vec2>& tan) const {
  // The inside on a lattice of spacing Δc, `inset` from the outline. Each takes the direction
  // of the nearest outline sample, so flow circulates along the shape.
  const std::vector<Vec2> rim = pts, rim_tan = tan;
  pts.clear(), tan.clear();
  const Box2 b = core::bounds(line);
  for (float y = b.lo.y + 0.5f * ds; y < b.hi.y; y += ds)
    for (float x = b.lo.x + 0.5f * ds; x < b.hi.x; x += ds) {
      const Vec2 p{x, y};
      if (!core::inside(line, p)) continue;
      if (core::length(core::closest_on_boundary(line, p) - p) < inset) continue;
      std::size_t best = 0;
      float best_d = 1e30f;
      for (std::size_t k = 0; k < rim.size(); ++k) {
        const float d = core::length(rim[k] - p);
        if (d < best_d) best_d = d, best = k;
      }
      pts.push_back(p);
      tan.push_back(rim_tan[best]);
    }
  // Rim samples moved inside by the inset, along the inward normal, fill the border.
  const float orient = core::signed_area(line) > 0 ? 1.0f : -1.0f;  // CCW: inward is left
  for (std::size_t k = 0; k < rim.size(); ++k) {
    const Vec2 inward{-rim_tan[k].y * orient, rim_tan[k].x * orient};
    const Vec2 p = rim[k] + inward * inset;
    if (!core::inside(line, p)) continue;
    pts.push_back(p);
    tan.push_back(rim_tan[k]);
  }
}

int ShapeEngine::enclosing_outline(const std::vector<Vec2>& line) const {
  int best = -1;
  for (std::size_t i = 0; i < outlines_.size(); ++i) {
    const Outline& o = outlines_[i];
    if (o.parent >= 0) continue;
    const bool within = std::all_of(line.begin(), line.end(), [&](Vec2 p) {
      Vec2 g;
      return o.distance((p - o.o) * (1.0f / o.k), g) < 0.0f;
    });
    if (within && (best < 0 || o.area * o.k * o.k < outlines_[best].area * outlines_[best].k * outlines_[best].k))
      best = int(i);
  }
  return best;
}

std::uint32_t ShapeEngine::cut_hole(const std::vector<Vec2>& line, std::size_t parent,
                                    float inset, std::vector<Vec2>& pts, std::vector<Vec2>& tan) {
  // The hole's rim samples move outward by the inset (into the liquid's side); the enclosing
  // shape's control particles in the hole or within the inset of it go, so nothing pulls
  // liquid into the hole. The hole joins the enclosing shape's set and moves with it, its
  // outline baked in the same drawn coordinates.
  const Outline& outer = outlines_[parent];
  const std::uint32_t set = outer.set;
  const float orient = core::signed_area(line) > 0 ? 1.0f : -1.0f;
  std::vector<Vec2> rim;
  std::vector<Vec2> rim_tan;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Vec2 outward{tan[k].y * orient, -tan[k].x * orient};
    const Vec2 p = pts[k] + outward * inset;
    if (core::inside(line, p)) continue;
    rim.push_back(p), rim_tan.push_back(tan[k]);
  }
  pts = std::move(rim), tan = std::move(rim_tan);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < cx_.size(); ++k) {
    const Vec2 p{cx_[k], cy_[k]};
    if (cset_[k] == set &&
        (core::inside(line, p) || core::length(core::closest_on_boundary(line, p) - p) < inset))
      continue;
    cx_[kept] = cx_[k], cy_[kept] = cy_[k], bx_[kept] = bx_[k], by_[kept] = by_[k];
    tx_[kept] = tx_[k], ty_[kept] = ty_[k], alpha_[kept] = alpha_[k];
    csel_[kept] = csel_[k], cset_[kept] = cset_[k];
    ++kept;
  }
  for (auto* v : {&cx_, &cy_, &bx_, &by_, &tx_, &ty_, &alpha_}) v->resize(kept);
  csel_.resize(kept), cset_.resize(kept);
  std::vector<Vec2> drawn;
  drawn.reserve(line.size());
  for (Vec2 p : line) drawn.push_back((p - outer.o) * (1.0f / outer.k));
  Outline hole = make_outline(drawn, set, solver_.spacing());
  hole.parent = int(parent);
  hole.k = outer.k, hole.base_k = outer.base_k, hole.o = outer.o, hole.base_o = outer.base_o;
  outlines_.push_back(std::move(hole));
  return set;
}

bool ShapeEngine::set_selected(std::uint32_t set) const {
  for (std::size_t k = 0; k < cset_.size(); ++k)
    if (cset_[k] == set && csel_[k]) return true;
  return false;
}

void ShapeEngine::update_controls() {
  if (scale_mode_ == ScaleMode::kOff) return;
  const float s = scale();
  const Vec2 c = scale_center_;
  if (scale_mode_ == ScaleMode::kNarrow && s <= params_.scale_min) scale_mode_ = ScaleMode::kSpread;
  for (std::size_t k = 0; k < cx_.size(); ++k) {
    if (!csel_[k]) continue;
    cx_[k] = c.x + s * (bx_[k] - c.x);
    cy_[k] = c.y + s * (by_[k] - c.y);
  }
  // An outline moves with its set's control particles when any of them is selected.
  for (Outline& o : outlines_) {
    if (!set_selected(o.set)) continue;
    o.k = s * o.base_k;
    o.o = c + (o.base_o - c) * s;
  }
}

void ShapeEngine::blow_forces(const ForceContext& f) {
  // [seed001 eq.3] adapted to the 2D liquid. [seed001 eq.3] gives each particle inside the cone (60°
  // opening, height h_cone = blow_range) a velocity away from the apex,
  //   v_cone = d̂ (1 − ‖p_apex − p‖/h_cone) (1 − θ/α) f_strength,  f_strength = level × blow_speed,
  // d̂ the unit vector apex → particle, θ its angle to the axis, α = 30°. The sketch of seed 001
  // adds it to the particle velocity; an SPH liquid takes forces, so here the speed along d̂
  // relaxes towards |v_cone| with the time constant blow_response (an acceleration
  // (|v_cone| − v·d̂)/τ along d̂, only ever pushing: blowing does not hold fluid back).
  if (blow_level_ <= 0.0f || params_.blow_speed <= 0.0f) return;
  const float h = params_.blow_range, strength = blow_level_ * params_.blow_speed;
  const float inv_tau = 1.0f / params_.blow_response;
  const float cos_alpha = std::cos(kBlowHalfAngle);
  const Vec2 apex = blow_apex_, axis = blow_axis_;
  const std::int64_t n = f.count;
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const float dx = f.x[i] - apex.x, dy = f.y[i] - apex.y;
    const float dist = std::sqrt(dx * dx + dy * dy);
    if (!(dist < h && dist > 0.0f)) continue;
    const float ux = dx / dist, uy = dy / dist;
    const float cos_theta = ux * axis.x + uy * axis.y;
    if (!(cos_theta > cos_alpha)) continue;
    const float theta = std::acos(std::min(1.0f, cos_theta));
    const float target = (1.0f - dist / h) * (1.0f - theta / kBlowHalfAngle) * strength;
    const float along = f.vx[i] * ux + f.vy[i] * uy;
    if (along >= target) continue;
    const float a = (target - along) * inv_tau;
    f.ax[i] += a * ux;
    f.ay[i] += a * uy;
  }
}

void ShapeEngine::control_forces(const ForceContext& f) {
  blow_forces(f);
  const std::size_t nc = cx_.size();
  if (nc == 0 || (!attract_ && flow_speed_ <= 0.0f)) {
    field_valid_ = false;
    return;
  }
  update_controls();

  // Re-evaluate the field once fluid or control particles may have moved control_refresh · h_c.
  fluid_travel_ += solver_.max_speed() * float(f.time - last_call_);
  last_call_ = f.time;
  float control_travel = 0.0f;
  if (field_valid_) {
    for (std::size_t k = 0; k < nc; ++k) {
      const float dx = cx_[k] - field_cx_[k], dy = cy_[k] - field_cy_[k];
      control_travel = std::max(control_travel, dx * dx + dy * dy);
    }
    control_travel = std::sqrt(control_travel);
  }
  if (!field_valid_ || fluid_travel_ + control_travel > params_.control_refresh * control_radius())
    evaluate_control_field(f);

  // [seed000 eq.2] on each selected fluid particle, as an acceleration (F / ρ_i):
  //   a_i = (w/ρ_i) Σ_c α_c (r_c − r_i)/|r_c − r_i| W(r_c − r_i, h_c),  w = ρ0 A Δc²,
  // the sum taken from the field. Flow ([seed000 §4.2]): the W-weighted trajectory direction t̄ near i;
  // the velocity along it relaxes to flow_gain × hand speed with the response time flow_response.
  const float ds = control_spacing();
  const float w = attract_ ? solver_.physics().rest_density * params_.attraction * ds * ds : 0.0f;
  const float flow = flow_speed_ * params_.flow_gain;
  const float inv_tau = 1.0f / params_.flow_response;
  const float inv_damp = attract_ ? 1.0f / params_.control_damping : 0.0f;
  const std::int64_t n = f.count;
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const std::uint32_t id = f.id[i];
    if (!fluid_selected_[id]) continue;
    float out_x = w / f.density[i] * field_ax_[id], out_y = w / f.density[i] * field_ay_[id];
    // Drag among the control particles (Σ W Δc² ≈ 1 inside them): attracted fluid settles.
    // (Coupling to the control particles' own velocities while scaling was tried and drove
    // an incompressible fluid to converge and then spray; resting drag does not.)
    const float wsum = field_w_[id];
    float dvx = 0, dvy = 0;
    if (inv_damp > 0.0f && wsum > 0.0f) {
      const float weight = std::min(1.0f, wsum * ds * ds) * inv_damp;
      dvx = -weight * f.vx[i];
      dvy = -weight * f.vy[i];
    }
    if (flow > 0.0f) {
      // Σ W Δc² is about 1 inside a band of control particles: the weight of the flow there.
      const float tx = field_tx_[id] * ds * ds, ty = field_ty_[id] * ds * ds;
      const float tl = std::sqrt(tx * tx + ty * ty);
      if (tl > 1e-3f) {
        const float ux = tx / tl, uy = ty / tl, weight = std::min(1.0f, tl);
        const float along = f.vx[i] * ux + f.vy[i] * uy;
        const float k = weight * inv_tau * (flow - along);
        out_x += k * ux, out_y += k * uy;
        const float damp_along = dvx * ux + dvy * uy;  // the flow owns the along component
        dvx -= damp_along * ux, dvy -= damp_along * uy;
      }
    }
    out_x += dvx, out_y += dvy;
    f.ax[i] += out_x;
    f.ay[i] += out_y;
  }
  if (attract_) confine(f, params_.attraction);
}

// Shapes drawn as closed strokes are filled, not ringed: [seed000 eq.2] pulls liquid only within the
// control kernel's reach and only toward uncovered control particles ([seed000 eq.3]), so liquid that
// the filling pushed out beyond a concave feature (a heart's cusp, a star's notches) has
// nothing to bring it back, and the SPH pressure rounds the shape. Each selected fluid particle
// outside a closed outline (less its holes) is therefore pulled toward the outline, at any
// distance:
//   a_i = −A · clamp((d_i + b) / 2h, 0, 1) ∇d,
// d the signed distance to the outline (> 0 outside), A the attraction strength, 2h the fluid
// kernel's support (the pull fades in over the last support so that the surface does not
// ring). It is the distance-field form of the target-driven force of Fattal & Lischinski
// (2004, "Target-driven smoke animation", the gradient of the blurred target), sharpened to
// the outline's distance so that concave corners pull as strongly as convex ones; b = 0.
//
// Scaled together ([seed000 §4.4], fig. 9 (b)–(c)) below the liquid's area, the outline can no
// longer hold the incompressible liquid. The liquid then takes the shape a liquid drawn
// together takes, the one of least outline for its area: a disc (isoperimetric inequality),
// centred where the shape's area is. The target blends from the outline's distance to the
// disc's, d = (1 − s) d_outline + s (|r − c| − R), s rising from 0 to 1 as the outline's room
// falls from 100% to 90% of the liquid's area, and back as it spreads again (fig. 9 (c)–(d)).
// The disc's pull reaches a band b = s · 2h inside its rim: a skin under tension, the
// continuum surface force of Brackbill, Kothe & Zemach (1992) for a circle, whose Laplace
// pressure ≈ ρ A b inside closes any void the folding lobes trap (a pull on the outside only
// leaves a void held by liquid that lies a hair outside the disc, where the pull is ~0).
void ShapeEngine::confine(const ForceContext& f, float strength) {
  if (outlines_.empty()) return;
  std::size_t selected = 0;
  for (std::uint32_t i = 0; i < f.count; ++i) selected += fluid_selected_[f.id[i]];
  const float liquid = float(selected) * solver_.spacing() * solver_.spacing();
  if (liquid <= 0.0f) return;

  // The shapes: each outline drawn outside all others, less its holes, where scaling has
  // moved it; the liquid is shared among them by area.
  struct Shape {
    const Outline* outer;
    std::vector<const Outline*> holes;
    double area, cx, cy;
    Vec2 centre{};
    float radius = 0;
  };
  std::vector<Shape> shapes;
  std::vector<int> shape_of(outlines_.size(), -1);
  for (std::size_t i = 0; i < outlines_.size(); ++i) {
    const Outline& o = outlines_[i];
    if (o.parent >= 0) continue;
    shape_of[i] = int(shapes.size());
    const double a = double(o.k) * o.k * o.area;
    const Vec2 c = o.o + o.centroid * o.k;
    shapes.push_back({&o, {}, a, a * c.x, a * c.y});
  }
  for (const Outline& o : outlines_) {
    if (o.parent < 0) continue;
    Shape& sh = shapes[std::size_t(shape_of[std::size_t(o.parent)])];
    const double a = double(o.k) * o.k * o.area;
    const Vec2 c = o.o + o.centroid * o.k;
    sh.holes.push_back(&o);
    sh.area -= a, sh.cx -= a * c.x, sh.cy -= a * c.y;
  }
  double room = 0;
  for (const Shape& sh : shapes) room += std::max(0.0, sh.area);
  if (room <= 0.0) return;
  for (Shape& sh : shapes) {
    const double a = std::max(0.0, sh.area);
    sh.centre = a > 0 ? Vec2{float(sh.cx / sh.area), float(sh.cy / sh.area)} : sh.outer->o + sh.outer->centroid * sh.outer->k;
    sh.radius = float(std::sqrt(double(liquid) * a / room / 3.14159265358979));
  }
  const float s = std::clamp(float((1.0 - room / liquid) / 0.1), 0.0f, 1.0f);  // toward the disc
  const float ramp = 1.0f / (2.0f * solver_.kernel().h), band = s * 2.0f * solver_.kernel().h;
  const float inv_damp = 1.0f / params_.control_damping;
  const std::int64_t n = f.count;
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!fluid_selected_[f.id[i]]) continue;
    const Vec2 p{f.x[i], f.y[i]};
    float best = 1e30f;
    Vec2 grad{};
    for (const Shape& sh : shapes) {
      Vec2 g{}, gh;
      float d = 0.0f;
      if (s < 1.0f) {
        const Outline& o = *sh.outer;
        d = o.k * o.distance((p - o.o) * (1.0f / o.k), g);
        for (const Outline* h : sh.holes) {
          const float dh = -h->k * h->distance((p - h->o) * (1.0f / h->k), gh);
          if (dh > d) d = dh, g = gh * -1.0f;
        }
      }
      if (s > 0.0f) {
        const Vec2 r = p - sh.centre;
        const float len = core::length(r);
        const Vec2 gd = len > 0.0f ? r * (1.0f / len) : Vec2{};
        d = (1.0f - s) * d + s * (len - sh.radius);
        g = g * (1.0f - s) + gd * s;
      }
      if (d < best) best = d, grad = g;
    }
    const float w = std::clamp((best + band) * ramp, 0.0f, 1.0f);
    if (w <= 0.0f) continue;  // inside the shape (and its skin)
    // The pull, and the drag of [seed000 eq.2]'s control particles (control_damping) so that pulled
    // liquid arrives instead of rushing through the shape and out at its far side.
    f.ax[i] -= strength * w * grad.x + w * inv_damp * f.vx[i];
    f.ay[i] -= strength * w * grad.y + w * inv_damp * f.vy[i];
  }
}

void ShapeEngine::evaluate_control_field(const ForceContext& f) {
  const std::size_t nc = cx_.size();
  field_valid_ = true;
  field_time_ = f.time;
  fluid_travel_ = 0.0f;
  field_cx_ = cx_, field_cy_ = cy_;

  // Sort the control particles by cell of a grid with cell = support 2h_c.
  const float hc = control_radius(), support = 2.0f * hc;
  const Box2 box = scene_.container;
  if (support != cgrid_cell_) {  // reconfigure (and reallocate) only when the radius changes
    cgrid_.configure(
        {{box.lo.x - support, box.lo.y - support}, {box.hi.x + support, box.hi.y + support}},
        support);
    cgrid_cell_ = support;
  }
  cgrid_.sort(cx_.data(), cy_.data(), std::uint32_t(nc), keys_);
  const auto order = cgrid_.order();
  for (auto* v : {&sx_, &sy_, &stx_, &sty_, &salpha_}) v->assign(nc + 8, 0.0f);
  for (std::size_t k = 0; k < nc; ++k) {
    const std::uint32_t o = order[k];
    sx_[k] = cx_[o], sy_[k] = cy_[o], stx_[k] = tx_[o], sty_[k] = ty_[o];
  }

  // [seed000 eq.3]: α_c = 1 − min(1, Σ_i V_i W(r_c − r_i, h)), V_i = m/ρ_i, over all fluid,
  // with the fluid's own kernel h: α_c is 0 once fluid covers the control particle.
  const core::UniformGrid& g = *f.grid;
  const CubicSpline2D& wf = solver_.kernel();
  const float fluid_support2 = wf.support() * wf.support();
  const std::int64_t snc = std::int64_t(nc);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < snc; ++k) {
    const float px = sx_[k], py = sy_[k];
    const int gx = g.cell_x(px), gy = g.cell_y(py);
    const int x0 = std::max(0, gx - 1), x1 = std::min(g.cols() - 1, gx + 1);
    const int y0 = std::max(0, gy - 1), y1 = std::min(g.rows() - 1, gy + 1);
    float cover = 0.0f;
    for (int row = y0; row <= y1; ++row) {
      const std::uint32_t b = g.cell_begin(row * g.cols() + x0);
      const std::uint32_t e = g.cell_begin(row * g.cols() + x1 + 1);
      for (std::uint32_t i = b; i < e; ++i) {
        const float dx = px - f.x[i], dy = py - f.y[i], r2 = dx * dx + dy * dy;
        if (r2 < fluid_support2) cover += f.particle_mass / f.density[i] * wf.W(std::sqrt(r2));
      }
    }
    salpha_[k] = 1.0f - std::min(1.0f, cover);
  }
  for (std::size_t k = 0; k < nc; ++k) alpha_[order[k]] = salpha_[k];

  const std::size_t n = f.count;
  for (auto* v : {&field_ax_, &field_ay_, &field_tx_, &field_ty_, &field_w_}) v->resize(n);
  const CubicSpline2D wc(hc);
  const FieldCtx ctx{&cgrid_,           sx_.data(),        sy_.data(),        stx_.data(),
                     sty_.data(),       salpha_.data(),    support * support, 1.0f / hc,
                     wc.sigma,          f.x,               f.y,               f.id,
                     fluid_selected_.data(), field_ax_.data(), field_ay_.data(),
                     field_tx_.data(),  field_ty_.data(),  field_w_.data()};
  const std::int64_t block = 256, blocks = (std::int64_t(n) + block - 1) / block;
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < blocks; ++b)
    control_field_simd(ctx, b * block, std::min<std::int64_t>(std::int64_t(n), (b + 1) * block));
}

void ShapeEngine::advance_to(double t_end) {
  if (!emitter_.on) {
    solver_.advance_to(t_end);
  } else {
    // Solver::advance_to, with the emitter's rows added before each substep.
    while (solver_.time() < t_end) {
      emit_rows();
      if (t_end - solver_.time() < 1e-12) {
        solver_.advance_to(t_end);  // the last sliver: the clock lands on t_end
        break;
      }
      solver_.step(t_end - solver_.time());
    }
  }
  update_controls();
}

std::uint64_t ShapeEngine::state_hash() const {
  core::Hasher h;
  h.value(solver_.state_hash());
  h.span(std::span<const float>(cx_));
  h.span(std::span<const float>(cy_));
  h.span(std::span<const std::uint8_t>(csel_));
  h.span(std::span<const std::uint32_t>(cset_));
  for (const Outline& o : outlines_)
    h.value(o.set), h.value(o.parent), h.value(o.k), h.value(o.o.x), h.value(o.o.y);
  h.span(std::span<const std::uint8_t>(fluid_selected_));
  for (Vec2 p : lasso_) h.value(p.x), h.value(p.y);
  for (Vec2 p : stroke_) h.value(p.x), h.value(p.y);
  for (Vec2 p : hand_) h.value(p.x), h.value(p.y);
  // The other hands and symmetry only when used, so one-hand runs hash as they did.
  for (std::size_t k = 0; k < hands_more_.size(); ++k)
    if (!hands_more_[k].empty()) {
      h.value(std::uint32_t(k + 1));
      for (Vec2 p : hands_more_[k]) h.value(p.x), h.value(p.y);
    }
  if (symmetry_.active()) {
    h.value(symmetry_.mirror), h.value(symmetry_.radial);
    h.value(symmetry_.centre.x), h.value(symmetry_.centre.y);
  }
  h.value(std::uint8_t(attract_));
  h.value(flow_speed_);
  h.value(std::uint8_t(scale_mode_));
  h.value(scale_t0_);
  h.value(scale_hold_);
  h.value(viscosity_max_);
  h.value(solver_.physics().viscosity);
  h.value(blow_level_);
  h.value(blow_apex_.x), h.value(blow_apex_.y), h.value(blow_axis_.x), h.value(blow_axis_.y);
  const Emitter& e = emitter_;
  h.value(std::uint8_t(e.on)), h.value(std::uint8_t(fluid_range_));
  h.value(e.centre.x), h.value(e.centre.y), h.value(e.direction.x), h.value(e.direction.y);
  h.value(e.speed), h.value(e.width), h.value(e.rgba), h.value(e.travel), h.value(e.last_time);
  const float p[13] = {params_.attraction,     params_.control_spacing, params_.control_radius,
                       params_.scale_rate,     params_.scale_min,       params_.scale_max,
                       params_.flow_gain,      params_.flow_response,   params_.control_damping,
                       params_.control_refresh, params_.blow_range,     params_.blow_speed,
                       params_.blow_response};
  h.span(std::span<const float>(p));
  return h.digest();
}

}  // namespace flowsculpt::sph2d
