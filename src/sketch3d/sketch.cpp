#include "sketch3d/sketch.hpp"

#include <cmath>
#include <cstdio>
#include <string_view>

#include "core/hash.hpp"

namespace flowsculpt::sketch3d {

namespace {

using core::Command;
using core::CommandKind;

/// The curl-noise speed [m/s] at diffusion speed 1 (FluidSettings::diffusion_speed scales it).
constexpr float kBaseNoiseSpeed = 0.1f;

core::Error refused(const Command& c, const std::string& why) {
  return core::Error{std::string(core::to_string(c.kind)) + ": " + why};
}

/// The brush sample of a brush Command; `blow` is the blow level now (a modulation source).
TipSample tip_of(const Command& c, float blow) {
  TipSample s;
  s.time = c.t;
  s.position = c.position;
  s.direction = c.direction;
  s.joystick_x = c.joystick.x;
  s.joystick_y = c.joystick.y;
  s.pressure = c.pressure;
  s.blow = blow;
  s.audio = c.audio;
  return s;
}

/// The engine parameters with the preset's fluid settings ([seed001 §4.3]) applied.
EngineParams with_fluid(EngineParams e, const FluidSettings& f) {
  e.noise.persistence = f.turbulence;   // "turbulence" is p of [seed001 eq.1]
  e.noise.scale = f.vorticity;          // "vorticity" is L of [seed001 eq.1]
  e.noise.speed = kBaseNoiseSpeed * f.diffusion_speed;
  e.settling = f.settling;
  e.diffusion_time = f.diffusion_time;
  return e;
}

}  // namespace

core::Result<Sketch> Sketch::create(const EngineParams& engine, const Preset& preset,
                                    std::uint64_t seed, float step) {
  if (!(step > 0.0f && step <= 0.1f)) return core::Error{"step: must be in (0, 0.1] s"};
  if (auto s = validate(preset); !s) return s.error();
  auto e = SketchEngine::create(with_fluid(engine, preset.fluid));
  if (!e) return e.error();
  return Sketch(std::move(e.value()), preset, seed, step);
}

Sketch::Sketch(SketchEngine engine, Preset preset, std::uint64_t seed, float step)
    : engine_(std::move(engine)), settings_(std::move(preset)), brush_(settings_.brush, seed),
      step_(step) {}

core::Status Sketch::use_settings(const Preset& preset) {
  if (auto s = validate(preset); !s) return s;
  if (auto s = engine_.set_params(with_fluid(engine_.params(), preset.fluid)); !s) return s;
  settings_ = preset;
  brush_.set_settings(settings_.brush);
  return {};
}

core::Status Sketch::set_param(const std::string& name, float value) {
  Preset p = settings_;
  if (name.size() == 13 && name.compare(0, 12, "brush_color_") == 0 &&
      std::string_view("rgba").find(name[12]) != std::string_view::npos) {
    if (!(value >= 0.0f && value <= 1.0f)) return core::Error{name + ": must be in [0, 1]"};
    const auto v = std::uint8_t(std::lround(value * 255.0f));
    core::Rgba8& c = p.brush.color;
    (name[12] == 'r' ? c.r : name[12] == 'g' ? c.g : name[12] == 'b' ? c.b : c.a) = v;
    return use_settings(p);
  }
  const FloatParam* row = core::find(float_params(), name);
  if (!row)
    return core::unknown_param(name, core::name_list(float_params()) + ", brush_color_r/g/b/a");
  if (auto s = core::check(*row, value); !s) return s;
  row->set(p, value);
  return use_settings(p);
}

void Sketch::take_sources(const Command& c) {
  live_.joystick_x = c.joystick.x;
  live_.joystick_y = c.joystick.y;
  live_.pressure = c.pressure;
  live_.audio = c.audio;
}

SourceValues Sketch::sources() const {
  SourceValues v = live_;
  v.velocity = brush_.tip_velocity();
  v.blow = blow_level_;
  return v;
}

core::Status Sketch::set_binding(const Command& c) {
  Modulation m;
  if (!parse_binding_name(c.name, m.source, m.target))
    return core::Error{"\"" + c.name + "\" is not a binding (expected <source>_to_<target>, sources " +
                       core::name_list(kModSourceNames) + "; targets " + core::name_list(kModTargetNames) + ")"};
  if (m.target == ModTarget::kColor) {
    if (c.value != 0.0f && c.rgba == 0) return core::Error{"color: the colour target needs a colour"};
    m.weight = c.value;
    m.color = core::Rgba8::unpack(c.rgba);
  } else {
    if (c.rgba != 0) return core::Error{"color: only the colour target takes a colour"};
    m.offset = c.value;
  }
  Preset p = settings_;
  sketch3d::set_binding(p.brush.modulations, m);
  return use_settings(p);
}

core::Status Sketch::add_emitted() {
  if (emitted_.empty()) return {};
  // Symmetric drawing: every map but the identity adds a copy of what the brush emitted.
  const std::size_t drawn = emitted_.size();
  for (std::size_t m = 1; m < symmetry_maps_.size(); ++m) {
    const core::SymmetryMap& map = symmetry_maps_[m];
    for (std::size_t i = 0; i < drawn; ++i) {
      ParticleInit p = emitted_[i];
      p.position = map.point(p.position);
      p.velocity = map.vector(p.velocity);
      emitted_.push_back(p);
    }
  }
  auto s = engine_.add(emitted_);
  emitted_.clear();
  return s;
}

core::Status Sketch::apply(const Command& c) {
  switch (c.kind) {
    case CommandKind::kBrushBegin:
    case CommandKind::kBrushExtend: {
      const bool begin = c.kind == CommandKind::kBrushBegin;
      if (!begin && !brush_.in_stroke()) return refused(c, "no brush stroke open (brush_begin first)");
      const TipSample tip = tip_of(c, blow_level_);
      take_sources(c);
      if (begin) brush_.begin_stroke(tip, emitted_);
      else brush_.add_sample(tip, emitted_);
      if (auto s = add_emitted(); !s) return refused(c, s.error().message);
      return {};
    }
    case CommandKind::kBrushEnd:
      if (!brush_.in_stroke()) return refused(c, "no brush stroke open");
      brush_.end_stroke(emitted_);
      if (auto s = add_emitted(); !s) return refused(c, s.error().message);
      return {};
    case CommandKind::kHand: {
      if (c.hand >= core::kMaxHands) return refused(c, "hand id must be 0 or 1");
      Hand& h = hands_[c.hand];  // the other hand is left as it is
      if (c.on && !h.on) h.prev = c.position;  // appearing is not a push
      h.on = c.on;
      h.at = c.position;
      return {};
    }
    case CommandKind::kSymmetry:
      return apply_symmetry(c);
    case CommandKind::kErase:
      eraser_on_ = c.on;
      eraser_at_ = c.position;
      if (c.on) engine_.erase(eraser_at_, settings_.tools.eraser_radius);
      return {};
    case CommandKind::kBlow:
      if (!(c.value >= 0.0f) || !std::isfinite(c.value)) return refused(c, "level must be >= 0");
      if (c.value > 0.0f && !(core::length(c.direction) > 0.0f))
        return refused(c, "the cone axis (dir) must not be zero");
      blow_level_ = c.value;
      take_sources(c);
      blow_apex_ = c.position;
      if (c.value > 0.0f) blow_axis_ = c.direction;
      return {};
    case CommandKind::kFreeze:
      if (c.on) engine_.freeze();
      else engine_.unfreeze();
      return {};
    case CommandKind::kPause:
      engine_.set_paused(c.on);
      return {};
    case CommandKind::kPreset: {
      if (!loader_) return refused(c, "no preset folder to load \"" + c.name + "\" from");
      auto p = loader_(c.name);
      if (!p) return refused(c, p.error().message);
      if (auto s = use_settings(p.value()); !s) return refused(c, s.error().message);
      return {};
    }
    case CommandKind::kSetParam:
      if (auto s = set_param(c.name, c.value); !s) return refused(c, s.error().message);
      return {};
    case CommandKind::kModulate:
      if (auto s = set_binding(c); !s) return refused(c, s.error().message);
      return {};
    case CommandKind::kRecolor:
      if (c.on && !(c.value >= 0.0f && c.value <= 1.0f)) return refused(c, "strength must be in [0, 1]");
      recolor_on_ = c.on;
      recolor_at_ = c.position;
      if (c.on) engine_.recolor(recolor_at_, 0.5f * settings_.brush.size, settings_.brush.color, c.value);
      return {};
    case CommandKind::kAdjustColor:
      engine_.adjust_colors({c.hsb.x, c.hsb.y, c.hsb.z});
      return {};
    case CommandKind::kStrokeBegin:
    case CommandKind::kStrokeExtend:
    case CommandKind::kStrokeEnd:
    case CommandKind::kAttract:
    case CommandKind::kFlow:
    case CommandKind::kSelect:
    case CommandKind::kScale:
    case CommandKind::kViscosityBegin:
    case CommandKind::kViscosity:
    case CommandKind::kTouch:
    case CommandKind::kReset:
      return refused(c, "a 2D shape-design command (seed 000); this is a 3D sketch");
    case CommandKind::kEmit:
      return refused(c, "a 2D liquid command (the emitter); this is a 3D sketch");
  }
  return refused(c, "unknown command");
}

core::Status Sketch::apply_symmetry(const Command& c) {
  const core::Symmetry y = core::symmetry_of(c);
  if (!(y.radial >= 1 && y.radial <= core::kMaxRadialOrder))
    return refused(c, "the radial order must be 1..24");
  if ((y.mirror & ~core::kMirrorAll) != 0) return refused(c, "mirror planes are x, y and z");
  if (y.radial > 1 && !(core::length(y.axis) > 0.0f))
    return refused(c, "the rotation axis (dir) must not be zero");
  symmetry_ = y;
  symmetry_maps_ = core::symmetry_maps(y);
  return {};
}

ToolState Sketch::tools() const {
  ToolState t;
  for (std::size_t i = 0; i < core::kMaxHands; ++i) t.hand[i] = hands_[i].on, t.hand_at[i] = hands_[i].at;
  t.hand_radius = settings_.tools.hand_radius;
  t.symmetry = symmetry_;
  t.eraser = eraser_on_, t.eraser_at = eraser_at_;
  t.eraser_radius = settings_.tools.eraser_radius;
  t.recolor = recolor_on_, t.recolor_at = recolor_at_;
  t.recolor_radius = 0.5f * settings_.brush.size;
  // The modulated blow strength follows its sources now, not the last brush sample's.
  t.blow = blow_level_ * modulated_blow_strength(settings_, sources());
  t.blow_apex = blow_apex_, t.blow_axis = blow_axis_, t.blow_range = settings_.tools.blow_range;
  return t;
}

void Sketch::advance_to(double t) {
  // Steps end at k·step; a step runs when it ends by t (with a little slack for rounding).
  while (double(steps_ + 1) * double(step_) <= t + 1e-9) {
    const ToolState tools = this->tools();
    std::array<HandSphere, core::kMaxHands> spheres;
    std::size_t n_spheres = 0;
    BlowCone blows[1];
    Influences inf;
    for (const Hand& h : hands_)  // in hand-id order: the same sums every run
      if (h.on) spheres[n_spheres++] = {h.at, h.prev, tools.hand_radius, settings_.tools.hand_strength};
    inf.hands = std::span<const HandSphere>(spheres.data(), n_spheres);
    if (tools.blow > 0.0f) {
      blows[0] = {blow_apex_, blow_axis_, tools.blow_range, tools.blow};
      inf.blows = blows;
    }
    const core::Status s = engine_.step(step_, inf);
    FS_ASSERT(s.ok(), "Sketch keeps its influences valid");
    for (Hand& h : hands_) h.prev = h.at;
    // The eraser erases what moves into it too, not only where it was placed.
    if (eraser_on_) engine_.erase(eraser_at_, settings_.tools.eraser_radius);
    ++steps_;
  }
}

core::ParticleView3D Sketch::view() const {
  const Particles& p = engine_.particles();
  return {std::uint32_t(p.size()), p.x.data(), p.y.data(), p.z.data(), p.rgba.data(),
          p.flags.data(), kActive};
}

std::uint64_t Sketch::state_hash() const {
  core::Hasher h;
  h.value(engine_.state_hash());
  h.value(steps_);
  h.value(std::uint8_t(hands_[0].on));
  h.value(std::uint8_t(eraser_on_));
  const core::Vec3 hand0 = hands_[0].at;
  const float f[13] = {hand0.x,       hand0.y,      hand0.z,      eraser_at_.x, eraser_at_.y,
                       eraser_at_.z, blow_level_,  blow_apex_.x, blow_apex_.y, blow_apex_.z,
                       blow_axis_.x, blow_axis_.y, blow_axis_.z};
  h.span(std::span<const float>(f));
  // Hand 1 and symmetry only once used, so the hashes of one-hand runs stay what they were.
  for (std::size_t i = 1; i < core::kMaxHands; ++i)
    if (hands_[i].on || !(hands_[i].at == core::Vec3{}))
      h.value(std::uint8_t(i)), h.value(std::uint8_t(hands_[i].on)), h.value(hands_[i].at.x),
          h.value(hands_[i].at.y), h.value(hands_[i].at.z);
  if (symmetry_.active()) {
    const core::Symmetry& y = symmetry_;
    h.value(y.mirror), h.value(y.radial), h.value(y.centre.x), h.value(y.centre.y);
    h.value(y.centre.z), h.value(y.axis.x), h.value(y.axis.y), h.value(y.axis.z);
  }
  // The modulation sources now: a modulated blow strength reads them at every step.
  const float src[7] = {live_.joystick_x, live_.joystick_y, live_.pressure, live_.audio[0],
                        live_.audio[1],   live_.audio[2],   live_.audio[3]};
  h.span(std::span<const float>(src));
  return h.digest();
}

}  // namespace flowsculpt::sketch3d
