#include "sketch3d/brush.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace flowsculpt::sketch3d {

namespace {

using core::Vec3;

/// Double-precision 3-vector for curve evaluation (times can be hours into a session).
struct D3 {
  double x = 0, y = 0, z = 0;
};
D3 d3(Vec3 v) { return {double(v.x), double(v.y), double(v.z)}; }
Vec3 f3(D3 v) { return {float(v.x), float(v.y), float(v.z)}; }

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Largest stroke density accepted after modulation [(particles/m)^(1/3)] (preset range).
constexpr float kMaxDensity = 200.0f;
/// Largest brush diameter after modulation [m] (preset range).
constexpr float kMaxSize = 1.0f;
/// Largest spray speed after modulation [m/s] (preset range).
constexpr float kMaxSpray = 20.0f;
/// Chords of the arc-length table used to place sphere centres uniformly along a segment.
constexpr int kArcSteps = 16;

}  // namespace

// [seed001 §4.2]: tangents for the cubic Hermite interpolation of the tip samples.
Vec3 hermite_tangent(std::span<const TipSample> s, std::size_t i) {
  FS_ASSERT(s.size() >= 2 && i < s.size(), "hermite_tangent needs 2 samples and a valid index");
  const std::size_t lo = i == 0 ? 0 : i - 1;
  const std::size_t hi = i + 1 == s.size() ? i : i + 1;
  const double dt = s[hi].time - s[lo].time;
  FS_ASSERT(dt > 0.0, "sample times must increase strictly");
  const D3 a = d3(s[lo].position);
  const D3 b = d3(s[hi].position);
  return f3({(b.x - a.x) / dt, (b.y - a.y) / dt, (b.z - a.z) / dt});
}

HermiteSegment hermite_segment(std::span<const TipSample> s, std::size_t i) {
  FS_ASSERT(i + 1 < s.size(), "hermite_segment needs samples i and i+1");
  HermiteSegment seg;
  seg.t0 = s[i].time;
  seg.t1 = s[i + 1].time;
  seg.p0 = s[i].position;
  seg.p1 = s[i + 1].position;
  seg.m0 = hermite_tangent(s, i);
  seg.m1 = hermite_tangent(s, i + 1);
  return seg;
}

Vec3 HermiteSegment::position(double t) const {
  const double h = t1 - t0;
  const double u = (t - t0) / h;
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1;
  const double h10 = u3 - 2 * u2 + u;
  const double h01 = -2 * u3 + 3 * u2;
  const double h11 = u3 - u2;
  const D3 a = d3(p0), b = d3(p1), ma = d3(m0), mb = d3(m1);
  return f3({h00 * a.x + h10 * h * ma.x + h01 * b.x + h11 * h * mb.x,
             h00 * a.y + h10 * h * ma.y + h01 * b.y + h11 * h * mb.y,
             h00 * a.z + h10 * h * ma.z + h01 * b.z + h11 * h * mb.z});
}

Vec3 HermiteSegment::velocity(double t) const {
  const double h = t1 - t0;
  const double u = (t - t0) / h;
  const double u2 = u * u;
  // d/du of the basis functions; dp/dt = dp/du / h.
  const double d00 = 6 * u2 - 6 * u;
  const double d10 = 3 * u2 - 4 * u + 1;
  const double d01 = -6 * u2 + 6 * u;
  const double d11 = 3 * u2 - 2 * u;
  const D3 a = d3(p0), b = d3(p1), ma = d3(m0), mb = d3(m1);
  return f3({(d00 * a.x + d01 * b.x) / h + d10 * ma.x + d11 * mb.x,
             (d00 * a.y + d01 * b.y) / h + d10 * ma.y + d11 * mb.y,
             (d00 * a.z + d01 * b.z) / h + d10 * ma.z + d11 * mb.z});
}

float HermiteSegment::chord() const { return core::length(p1 - p0); }

Brush::Brush(BrushSettings settings, std::uint64_t seed)
    : settings_(std::move(settings)), seed_(seed), rng_(seed) {}

std::size_t Brush::begin_stroke(const TipSample& first, std::vector<ParticleInit>& out) {
  const std::size_t n = end_stroke(out);
  if (!(std::isfinite(first.time) && finite(first.position) && finite(first.direction))) {
    ++ignored_;
    return n;
  }
  // Each stroke draws from its own stream: (seed, stroke number) mixed through SplitMix64.
  core::SplitMix64 mix(seed_ ^ (0xD1B54A32D192ED03ull * (strokes_ + 1)));
  rng_ = core::SplitMix64(mix.next());
  ++strokes_;
  carry_ = 0.0;
  window_[0] = first;
  count_ = 1;
  return n;
}

std::size_t Brush::add_sample(const TipSample& s, std::vector<ParticleInit>& out) {
  if (count_ == 0) {
    return begin_stroke(s, out);
  }
  if (!(std::isfinite(s.time) && finite(s.position) && finite(s.direction)) ||
      !(s.time > window_[count_ - 1].time)) {
    ++ignored_;
    return 0;
  }
  if (count_ == window_.size()) {
    std::shift_left(window_.begin(), window_.end(), 1);
    --count_;
  }
  window_[count_++] = s;
  // The segment ending at the previous sample now has both tangents.
  return count_ >= 3 ? emit_segment(count_ - 3, out) : 0;
}

std::size_t Brush::end_stroke(std::vector<ParticleInit>& out) {
  std::size_t n = 0;
  if (count_ >= 2) {
    n = emit_segment(count_ - 2, out);
  }
  count_ = 0;
  carry_ = 0.0;
  return n;
}

float Brush::tip_velocity() const {
  if (count_ < 2 || !(settings_.max_stroke_speed > 0.0f)) return 0.0f;
  const std::span<const TipSample> win(window_.data(), count_);
  return core::length(hermite_tangent(win, count_ - 1)) / settings_.max_stroke_speed;
}

SourceValues Brush::sources_at(const HermiteSegment& seg, const TipSample& a, const TipSample& b,
                               double t) const {
  const double u = std::clamp((t - seg.t0) / (seg.t1 - seg.t0), 0.0, 1.0);
  const auto lerp = [u](float x, float y) { return float(double(x) + (double(y) - x) * u); };
  SourceValues v;
  v.joystick_x = lerp(a.joystick_x, b.joystick_x);
  v.joystick_y = lerp(a.joystick_y, b.joystick_y);
  v.pressure = lerp(a.pressure, b.pressure);
  v.blow = lerp(a.blow, b.blow);
  for (std::size_t k = 0; k < v.audio.size(); ++k) v.audio[k] = lerp(a.audio[k], b.audio[k]);
  const float speed = core::length(seg.velocity(t));
  v.velocity = settings_.max_stroke_speed > 0.0f ? speed / settings_.max_stroke_speed : 0.0f;
  return v;
}

// [seed001 §4.2] (count, sphere, jitter, spray, per-particle attributes) with [seed001 §4.4] modulation.
std::size_t Brush::emit_segment(std::size_t i, std::vector<ParticleInit>& out) {
  const std::span<const TipSample> win(window_.data(), count_);
  const HermiteSegment seg = hermite_segment(win, i);
  const TipSample& a = win[i];
  const TipSample& b = win[i + 1];
  const BrushSettings& st = settings_;
  const std::span<const Modulation> mods(st.modulations);

  // n = f_density³ · ‖p1 − p0‖ ([seed001 §4.2]), f modulated by [seed001 eq.5] at the segment's middle; the
  // fractional part carries over so that a stroke's total follows the formula.
  const double t_mid = 0.5 * (seg.t0 + seg.t1);
  const float f =
      std::clamp(modulate(st.density, ModTarget::kDensity, mods, sources_at(seg, a, b, t_mid)),
                 0.0f, kMaxDensity);
  const double want = carry_ + double(f) * double(f) * double(f) * double(seg.chord());
  double whole = std::floor(want);
  carry_ = want - whole;
  if (whole > double(kMaxParticlesPerSegment)) {
    dropped_ += std::uint64_t(whole - double(kMaxParticlesPerSegment));
    whole = double(kMaxParticlesPerSegment);
  }
  const auto n = std::size_t(whole);
  if (n == 0) {
    return 0;
  }

  // Arc-length table, so that sphere centres are uniform along the curve, not in time.
  std::array<double, kArcSteps + 1> cum{};
  const double h = seg.t1 - seg.t0;
  Vec3 prev = seg.p0;
  for (int k = 1; k <= kArcSteps; ++k) {
    const Vec3 p = k == kArcSteps ? seg.p1 : seg.position(seg.t0 + h * k / kArcSteps);
    cum[k] = cum[k - 1] + double(core::length(p - prev));
    prev = p;
  }
  const double arc = cum[kArcSteps];

  const float damping = std::clamp(st.damping, 0.0f, 1.0f);
  out.reserve(out.size() + n);
  for (std::size_t k = 0; k < n; ++k) {
    double u = rng_.uniform_double();
    if (arc > 0.0) {
      const double s = u * arc;
      const auto it = std::upper_bound(cum.begin() + 1, cum.end(), s);
      const auto j = std::size_t(std::min<std::ptrdiff_t>(it - cum.begin(), kArcSteps)) - 1;
      const double len = cum[j + 1] - cum[j];
      const double frac = len > 0.0 ? (s - cum[j]) / len : 0.0;
      u = (double(j) + frac) / kArcSteps;
    }
    const double t = seg.t0 + h * u;
    const Vec3 centre = seg.position(t);
    const SourceValues src = sources_at(seg, a, b, t);

    // Uniform in the ball of diameter = (modulated) brush size, by rejection from the cube.
    const float size = std::clamp(modulate(st.size, ModTarget::kSize, mods, src), 0.0f, kMaxSize);
    const float r = 0.5f * size;
    Vec3 q;
    do {
      q = {2.0f * rng_.uniform() - 1.0f, 2.0f * rng_.uniform() - 1.0f,
           2.0f * rng_.uniform() - 1.0f};
    } while (core::dot(q, q) > 1.0f);

    ParticleInit p;
    p.position = centre + q * r;
    p.color = modulate_color(st.color, mods, src);
    p.damping = damping;
    const float spray = std::clamp(modulate(st.spray_speed, ModTarget::kSpray, mods, src), 0.0f, kMaxSpray);
    if (spray > 0.0f) {
      // Spray along the pointing direction ([seed001 §4.2], "aerosol spray can"), interpolated.
      Vec3 d = a.direction * float(1.0 - u) + b.direction * float(u);
      float len = core::length(d);
      if (!(len > 1e-12f)) {
        d = b.direction;
        len = core::length(d);
      }
      if (len > 1e-12f) {
        p.velocity = d * (spray / len);
      }
    }
    out.push_back(p);
  }
  emitted_ += n;
  return n;
}

}  // namespace flowsculpt::sketch3d
