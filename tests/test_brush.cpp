// The brush of seed 001 §4.2 and the source–target modulation of §4.4 (sketch3d/brush,
// sketch3d/modulation): the Hermite stroke path, the emission count n = f³·‖p1 − p0‖, the
// sphere of emission, spray, per-particle attributes, determinism, and eq. 5–7.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/hash.hpp"
#include "sketch3d/brush.hpp"
#include "sketch3d/modulation.hpp"
#include "support/sketch.hpp"

namespace {

using flowsculpt::core::Rgba8;
using flowsculpt::core::Vec3;
using namespace flowsculpt::sketch3d;
using flowsculpt::core::SplitMix64;
using flowsculpt::test::straight_stroke;

double dist(Vec3 a, Vec3 b) {
  const double dx = double(a.x) - b.x, dy = double(a.y) - b.y, dz = double(a.z) - b.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

/// A wavy 3D stroke with uneven sample spacing in time and space (like real tracking).
std::vector<TipSample> wavy_stroke(int n, std::uint64_t seed = 7) {
  SplitMix64 rng(seed);
  std::vector<TipSample> s;
  double t = 12.5;
  for (int i = 0; i < n; ++i) {
    TipSample k;
    k.time = t;
    const double a = 0.9 * t;
    k.position = {float(0.4 * std::cos(a) + 0.01 * rng.uniform()),
                  float(1.2 + 0.3 * std::sin(1.7 * a)), float(-0.5 + 0.2 * a)};
    k.direction = {0.0f, 0.2f, -1.0f};
    k.joystick_x = 2.0f * rng.uniform() - 1.0f;
    k.pressure = rng.uniform();
    s.push_back(k);
    t += (1.0 / 60.0) * (0.6 + 0.8 * rng.uniform_double());
  }
  return s;
}

/// Runs a whole stroke through `brush`; returns everything emitted and per-call counts.
std::vector<ParticleInit> draw(Brush& brush, const std::vector<TipSample>& s,
                               std::vector<std::size_t>* per_call = nullptr) {
  std::vector<ParticleInit> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t before = out.size();
    const std::size_t n = i == 0 ? brush.begin_stroke(s[i], out) : brush.add_sample(s[i], out);
    EXPECT_EQ(n, out.size() - before);
    if (per_call) per_call->push_back(n);
  }
  const std::size_t before = out.size();
  const std::size_t n = brush.end_stroke(out);
  EXPECT_EQ(n, out.size() - before);
  if (per_call) per_call->push_back(n);
  return out;
}

// ------------------------------------------------------------------------------------------
// The stroke path: cubic Hermite with Catmull-Rom tangents (§4.2).

TEST(BrushPath, InterpolatesEverySample) {
  const auto s = wavy_stroke(30);
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const HermiteSegment seg = hermite_segment(s, i);
    const Vec3 a = seg.position(s[i].time);
    const Vec3 b = seg.position(s[i + 1].time);
    EXPECT_LT(dist(a, s[i].position), 1e-6) << "segment " << i << " start";
    EXPECT_LT(dist(b, s[i + 1].position), 1e-6) << "segment " << i << " end";
  }
}

TEST(BrushPath, TangentsAreCatmullRomFiniteDifferences) {
  const auto s = wavy_stroke(10);
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    const Vec3 m = hermite_tangent(s, i);
    const double dt = s[i + 1].time - s[i - 1].time;
    EXPECT_NEAR(m.x, (double(s[i + 1].position.x) - s[i - 1].position.x) / dt, 1e-5);
    EXPECT_NEAR(m.y, (double(s[i + 1].position.y) - s[i - 1].position.y) / dt, 1e-5);
    EXPECT_NEAR(m.z, (double(s[i + 1].position.z) - s[i - 1].position.z) / dt, 1e-5);
  }
  // One-sided at both ends.
  const Vec3 m0 = hermite_tangent(s, 0);
  EXPECT_NEAR(m0.x, (double(s[1].position.x) - s[0].position.x) / (s[1].time - s[0].time), 1e-5);
  const std::size_t l = s.size() - 1;
  const Vec3 ml = hermite_tangent(s, l);
  EXPECT_NEAR(ml.z, (double(s[l].position.z) - s[l - 1].position.z) / (s[l].time - s[l - 1].time),
              1e-5);
}

TEST(BrushPath, IsC1AtEverySample) {
  const auto s = wavy_stroke(30);
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    const HermiteSegment left = hermite_segment(s, i - 1);
    const HermiteSegment right = hermite_segment(s, i);
    const double t = s[i].time;
    // Position continuity.
    EXPECT_LT(dist(left.position(t), right.position(t)), 1e-6) << "sample " << i;
    // Tangent continuity, and both equal the sample's tangent.
    const Vec3 vl = left.velocity(t), vr = right.velocity(t), m = hermite_tangent(s, i);
    EXPECT_LT(dist(vl, vr), 1e-5) << "sample " << i;
    EXPECT_LT(dist(vl, m), 1e-5) << "sample " << i;
    // The one-sided difference quotients across the sample agree (the curve has no kink):
    // this checks the evaluated positions, not only the analytic velocity.
    const double e = 1e-2 * std::min(s[i + 1].time - s[i].time, s[i].time - s[i - 1].time);
    const Vec3 pl = left.position(t - e), pr = right.position(t + e), pc = right.position(t);
    for (int k = 0; k < 3; ++k) {
      const auto c = [k](Vec3 v) {
        return k == 0 ? double(v.x) : k == 1 ? double(v.y) : double(v.z);
      };
      const double dl = (c(pc) - c(pl)) / e, dr = (c(pr) - c(pc)) / e;
      const double scale = std::max(1.0, std::fabs(c(m)));
      EXPECT_NEAR(dl, c(m), 2e-2 * scale) << "sample " << i << " axis " << k;
      EXPECT_NEAR(dr, c(m), 2e-2 * scale) << "sample " << i << " axis " << k;
    }
  }
}

TEST(BrushPath, VelocityIsTheDerivativeOfPosition) {
  const auto s = wavy_stroke(6);
  const HermiteSegment seg = hermite_segment(s, 2);
  for (double u : {0.1, 0.37, 0.5, 0.81}) {
    const double h = seg.t1 - seg.t0;
    const double t = seg.t0 + u * h;
    const double e = 1e-3 * h;
    const Vec3 a = seg.position(t - e), b = seg.position(t + e), v = seg.velocity(t);
    EXPECT_NEAR(v.x, (double(b.x) - a.x) / (2 * e), 1e-2 * std::max(1.0, std::fabs(double(v.x))));
    EXPECT_NEAR(v.y, (double(b.y) - a.y) / (2 * e), 1e-2 * std::max(1.0, std::fabs(double(v.y))));
    EXPECT_NEAR(v.z, (double(b.z) - a.z) / (2 * e), 1e-2 * std::max(1.0, std::fabs(double(v.z))));
  }
}

// ------------------------------------------------------------------------------------------
// Emission count n = f_density³ · ‖p1 − p0‖ with the fractional remainder carried (§4.2).

TEST(BrushEmission, CountFollowsTheFormulaPerSegmentAndOverAStroke) {
  BrushSettings st;
  st.density = 17.0f;
  Brush brush(st, 3);
  const auto s = wavy_stroke(80);
  std::vector<std::size_t> per_call;
  const auto out = draw(brush, s, &per_call);

  // Segment i is emitted by the call that adds sample i+2 (its end tangent needs it); the last
  // one by end_stroke().
  double carry = 0.0;
  double total = 0.0;
  std::size_t sum = 0;
  ASSERT_EQ(per_call.size(), s.size() + 1);
  EXPECT_EQ(per_call[0], 0u);
  EXPECT_EQ(per_call[1], 0u);
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const double len = dist(s[i].position, s[i + 1].position);
    const double f3 = 17.0 * 17.0 * 17.0;
    const double want = carry + f3 * double(hermite_segment(s, i).chord());
    const double n = std::floor(want);
    carry = want - n;
    total += f3 * len;
    const std::size_t call = i + 2 < s.size() ? i + 2 : s.size();
    EXPECT_EQ(per_call[call], std::size_t(n)) << "segment " << i;
    sum += std::size_t(n);
  }
  EXPECT_EQ(out.size(), sum);
  // Over the stroke the total is the formula's sum, rounded down (to within float rounding
  // of the chord lengths).
  EXPECT_NEAR(double(out.size()), std::floor(total), 1.0);
  EXPECT_GT(out.size(), 1000u);
  EXPECT_EQ(brush.emitted(), out.size());
}

TEST(BrushEmission, StraightSegmentGivesExactlyDensityCubedTimesLength) {
  BrushSettings st;
  st.density = 20.0f;  // 8000 particles per metre
  Brush brush(st, 1);
  std::vector<ParticleInit> out;
  TipSample a, b;
  a.time = 0.0;
  a.position = {0, 0, 0};
  b.time = 0.5;
  b.position = {0.25f, 0, 0};
  (void)brush.begin_stroke(a, out);
  EXPECT_EQ(brush.add_sample(b, out), 0u);  // waits for the next sample or the end
  EXPECT_EQ(brush.end_stroke(out), 2000u);
  EXPECT_EQ(out.size(), 2000u);
}

TEST(BrushEmission, CarryMakesShortSegmentsAddUp) {
  // 100 segments of 1 mm at density 10 (1000/m): 1 particle each — none if the 1.0 per
  // segment were not accumulated exactly, or carried fractions were dropped.
  BrushSettings st;
  st.density = 10.0f;
  Brush brush(st, 1);
  std::vector<TipSample> s;
  for (int i = 0; i <= 300; ++i) {
    TipSample k;
    k.time = i / 60.0;
    k.position = {0.00025f * float(i), 0, 0};  // 0.25 particles per segment
    s.push_back(k);
  }
  const auto out = draw(brush, s);
  EXPECT_NEAR(double(out.size()), 1000.0 * 0.00025 * 300, 1.0);
  EXPECT_GE(out.size(), 74u);
}

TEST(BrushEmission, DensityModulationUsesEq5AtTheSegmentMiddle) {
  BrushSettings st;
  st.density = 15.0f;
  st.modulations.push_back({ModSource::kJoystickX, ModTarget::kDensity, 0.5f, 10.0f, {}});
  Brush brush(st, 5);
  const auto s = wavy_stroke(40);
  std::vector<std::size_t> per_call;
  (void)draw(brush, s, &per_call);
  double carry = 0.0;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const float jx =
        float(double(s[i].joystick_x) + (double(s[i + 1].joystick_x) - s[i].joystick_x) * 0.5);
    const float f = 15.0f + jx * 0.5f * 10.0f;  // eq. 5
    const double want = carry + double(f) * f * f * double(hermite_segment(s, i).chord());
    const double n = std::floor(want);
    carry = want - n;
    const std::size_t call = i + 2 < s.size() ? i + 2 : s.size();
    EXPECT_EQ(per_call[call], std::size_t(n)) << "segment " << i;
  }
}

TEST(BrushEmission, ZeroDensityOrStillTipEmitsNothing) {
  BrushSettings st;
  st.density = 0.0f;
  Brush brush(st, 1);
  EXPECT_TRUE(draw(brush, wavy_stroke(20)).empty());
  st.density = 40.0f;
  brush.set_settings(st);
  std::vector<TipSample> still;
  for (int i = 0; i < 10; ++i) {
    TipSample k;
    k.time = i / 60.0;
    k.position = {1, 1, 1};
    still.push_back(k);
  }
  EXPECT_TRUE(draw(brush, still).empty());
}

TEST(BrushEmission, HugeJumpIsCappedAndCounted) {
  BrushSettings st;
  st.density = 200.0f;  // 8e6 particles per metre
  Brush brush(st, 1);
  const std::vector<ParticleInit> out = straight_stroke(brush, 1.0 / 60.0, {1.0f, 0, 0});
  EXPECT_EQ(out.size(), kMaxParticlesPerSegment);
  EXPECT_EQ(brush.dropped(), 8000000u - kMaxParticlesPerSegment);
}

TEST(BrushEmission, BadSamplesAreIgnored) {
  Brush brush({}, 1);
  std::vector<ParticleInit> out;
  TipSample a;
  a.time = 1.0;
  (void)brush.begin_stroke(a, out);
  TipSample same = a;
  same.position = {1, 0, 0};
  EXPECT_EQ(brush.add_sample(same, out), 0u);  // time not after the previous one
  TipSample nan = a;
  nan.time = 2.0;
  nan.position.x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(brush.add_sample(nan, out), 0u);
  EXPECT_EQ(brush.ignored_samples(), 2u);
  (void)brush.end_stroke(out);
  EXPECT_TRUE(out.empty());  // only one valid sample: no segment
}

// ------------------------------------------------------------------------------------------
// Where particles go: a sphere of diameter = brush size around a point of the curve.

/// Distance from p to segment i's curve, by dense sampling (error ≪ 1 µm for these strokes).
double distance_to_curve(const HermiteSegment& seg, Vec3 p) {
  double best = std::numeric_limits<double>::max();
  const int steps = 400;
  Vec3 prev = seg.position(seg.t0);
  for (int k = 1; k <= steps; ++k) {
    const Vec3 cur = seg.position(seg.t0 + (seg.t1 - seg.t0) * k / steps);
    // distance to the chord prev–cur
    const double ax = double(cur.x) - prev.x, ay = double(cur.y) - prev.y,
                 az = double(cur.z) - prev.z;
    const double bx = double(p.x) - prev.x, by = double(p.y) - prev.y, bz = double(p.z) - prev.z;
    const double aa = ax * ax + ay * ay + az * az;
    double u = aa > 0 ? (ax * bx + ay * by + az * bz) / aa : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    const double dx = bx - u * ax, dy = by - u * ay, dz = bz - u * az;
    best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
    prev = cur;
  }
  return best;
}

TEST(BrushEmission, EveryParticleLiesWithinTheBrushRadiusOfItsSegment) {
  BrushSettings st;
  st.size = 0.04f;
  st.density = 12.0f;
  Brush brush(st, 11);
  const auto s = wavy_stroke(25);
  std::vector<ParticleInit> out;
  std::vector<std::size_t> seg_of;  // which segment emitted each particle
  (void)brush.begin_stroke(s[0], out);
  for (std::size_t i = 1; i < s.size(); ++i) {
    const std::size_t n = brush.add_sample(s[i], out);
    seg_of.insert(seg_of.end(), n, i - 2);
  }
  const std::size_t n = brush.end_stroke(out);
  seg_of.insert(seg_of.end(), n, s.size() - 2);
  ASSERT_EQ(seg_of.size(), out.size());
  ASSERT_GT(out.size(), 200u);
  double max_d = 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double d = distance_to_curve(hermite_segment(s, seg_of[k]), out[k].position);
    EXPECT_LE(d, 0.02 + 1e-6) << "particle " << k << " of segment " << seg_of[k];
    max_d = std::max(max_d, d);
  }
  EXPECT_GT(max_d, 0.018);  // the sphere is filled out to its surface, not a thinner tube
}

TEST(BrushEmission, UniformInTheSphereAndAlongTheSegment) {
  // A straight 2-sample stroke along x: the curve is the chord, so the distance to the x axis
  // and the x coordinate show the two distributions of §4.2.
  BrushSettings st;
  st.size = 0.05f;
  st.density = 30.0f;  // 27000 per metre
  Brush brush(st, 2);
  const std::vector<ParticleInit> out = straight_stroke(brush, 0.2, {1.0f, 0, 0});
  ASSERT_EQ(out.size(), 27000u);
  const double r = 0.025;
  std::size_t inner = 0;
  std::array<std::size_t, 4> quarter{};
  for (const ParticleInit& p : out) {
    const double rho = std::hypot(double(p.position.y), double(p.position.z));
    ASSERT_LE(rho, r + 1e-7);
    ASSERT_GE(p.position.x, -r - 1e-7);
    ASSERT_LE(p.position.x, 1.0 + r + 1e-7);
    inner += rho < 0.5 * r;
    quarter[std::size_t(std::clamp(p.position.x * 4.0f, 0.0f, 3.999f))]++;
  }
  // Uniform ball: the volume fraction within half the radius of an axis is 1 − (3/4)^(3/2).
  const double expected = 1.0 - std::pow(0.75, 1.5);
  EXPECT_NEAR(double(inner) / double(out.size()), expected, 0.015);
  // Centres uniform along the segment: each quarter holds a quarter (±2%).
  for (std::size_t q = 0; q < 4; ++q) {
    EXPECT_NEAR(double(quarter[q]) / double(out.size()), 0.25, 0.02) << "quarter " << q;
  }
}

TEST(BrushEmission, SprayDampingAndColourAreFixedAtEmission) {
  BrushSettings st;
  st.damping = 0.85f;
  st.spray_speed = 1.5f;
  st.color = {10, 20, 30, 200};
  Brush brush(st, 4);
  auto s = wavy_stroke(12);
  for (auto& k : s) k.direction = {0.0f, 0.0f, -2.0f};
  const auto out = draw(brush, s);
  ASSERT_FALSE(out.empty());
  for (const ParticleInit& p : out) {
    EXPECT_EQ(p.damping, 0.85f);
    EXPECT_EQ(p.color, (Rgba8{10, 20, 30, 200}));
    EXPECT_FLOAT_EQ(p.velocity.x, 0.0f);
    EXPECT_FLOAT_EQ(p.velocity.y, 0.0f);
    EXPECT_FLOAT_EQ(p.velocity.z, -1.5f);
  }
  st.spray_speed = 0.0f;
  brush.set_settings(st);
  for (const ParticleInit& p : draw(brush, s)) {
    EXPECT_EQ(p.velocity, (Vec3{}));
  }
}

TEST(BrushEmission, SizeAndColourFollowTheSourcesAlongTheStroke) {
  BrushSettings st;
  st.size = 0.02f;
  st.density = 25.0f;
  st.color = {0, 0, 0, 255};
  // Joystick X fully right: size + 0.02 m (eq. 5) and colour fully the target (eq. 6–7).
  st.modulations.push_back({ModSource::kJoystickX, ModTarget::kSize, 1.0f, 0.02f, {}});
  st.modulations.push_back(
      {ModSource::kJoystickX, ModTarget::kColor, 1.0f, 0.0f, {250, 100, 50, 255}});
  Brush brush(st, 9);
  std::vector<TipSample> s(2);
  s[1].time = 0.1;
  s[1].position = {0.5f, 0, 0};
  for (auto& k : s) k.joystick_x = 1.0f;
  auto out = draw(brush, s);
  ASSERT_FALSE(out.empty());
  double max_rho = 0.0;
  for (const ParticleInit& p : out) {
    EXPECT_EQ(p.color, (Rgba8{250, 100, 50, 255}));
    max_rho = std::max(max_rho, std::hypot(double(p.position.y), double(p.position.z)));
  }
  EXPECT_LE(max_rho, 0.02 + 1e-7);
  EXPECT_GT(max_rho, 0.018);  // bigger than the unmodulated radius 0.01

  // Joystick from −1 to +1 along the stroke: colour alternates through |s| (eq. 6), so the
  // middle (s ≈ 0) is the base colour and both ends the target colour.
  s[0].joystick_x = -1.0f;
  st.modulations.erase(st.modulations.begin());
  brush.set_settings(st);
  out = draw(brush, s);
  for (const ParticleInit& p : out) {
    const float u = p.position.x / 0.5f;  // ≈ the time fraction (straight, constant speed)
    const float expect_r = 250.0f * std::fabs(2.0f * u - 1.0f);
    EXPECT_NEAR(float(p.color.r), expect_r, 250.0f * 0.02f / 0.5f * 2.0f + 1.0f);
  }
}

TEST(BrushEmission, DeterministicForASeed) {
  BrushSettings st;
  st.spray_speed = 0.3f;
  st.modulations.push_back({ModSource::kVelocity, ModTarget::kColor, 0.7f, 0.0f, {255, 0, 0, 255}});
  st.modulations.push_back({ModSource::kPressure, ModTarget::kSize, 0.5f, 0.01f, {}});
  const auto s = wavy_stroke(50);
  const auto hash = [&](std::uint64_t seed) {
    Brush brush(st, seed);
    const auto a = draw(brush, s);
    const auto b = draw(brush, s);  // a second stroke
    flowsculpt::core::Hasher h;
    for (const auto* v : {&a, &b}) {
      for (const ParticleInit& p : *v) {
        h.value(p.position);
        h.value(p.velocity);
        h.value(p.color.packed());
        h.value(p.damping);
      }
    }
    return h.digest();
  };
  EXPECT_EQ(hash(42), hash(42));
  EXPECT_NE(hash(42), hash(43));

  // Stroke k is reproducible by itself: the same samples in stroke 2 differ from stroke 1 but
  // do not depend on what stroke 1 emitted.
  Brush b1(st, 42), b2(st, 42);
  const auto first = draw(b1, s);
  (void)draw(b2, wavy_stroke(5, 99));  // a different first stroke
  const auto second1 = draw(b1, s);
  const auto second2 = draw(b2, s);
  ASSERT_EQ(second1.size(), second2.size());
  for (std::size_t k = 0; k < second1.size(); ++k) {
    ASSERT_EQ(second1[k].position, second2[k].position) << k;
  }
  ASSERT_EQ(first.size(), second1.size());
  EXPECT_NE(first[0].position, second1[0].position);
}

TEST(BrushRng, SplitMix64MatchesTheReferenceSequence) {
  // First outputs of Vigna's splitmix64.c for seed 1234567.
  SplitMix64 r(1234567);
  EXPECT_EQ(r.next(), 6457827717110365317ull);
  EXPECT_EQ(r.next(), 3203168211198807973ull);
  EXPECT_EQ(r.next(), 9817491932198370423ull);
  SplitMix64 u(5);
  for (int i = 0; i < 1000; ++i) {
    const float x = u.uniform();
    ASSERT_GE(x, 0.0f);
    ASSERT_LT(x, 1.0f);
  }
}

// ------------------------------------------------------------------------------------------
// Source–target modulation (§4.4).

TEST(Modulation, SourcesAreClampedToTheirRanges) {
  SourceValues v{3.0f, -2.0f, 1.5f, -0.5f};
  EXPECT_EQ(source_value(ModSource::kJoystickX, v), 1.0f);
  EXPECT_EQ(source_value(ModSource::kJoystickY, v), -1.0f);
  EXPECT_EQ(source_value(ModSource::kVelocity, v), 1.0f);
  EXPECT_EQ(source_value(ModSource::kPressure, v), 0.0f);
  v.joystick_x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(source_value(ModSource::kJoystickX, v), 0.0f);
  v.joystick_y = -0.25f;
  EXPECT_EQ(source_value(ModSource::kJoystickY, v), -0.25f);
}

TEST(Modulation, ScalarTargetsAreEq5Offsets) {
  // A = A_base + Σ s_m w_m A_m over the modulations of that target (dyadic values: exact).
  const std::vector<Modulation> mods = {
      {ModSource::kJoystickX, ModTarget::kSize, 0.5f, 0.25f, {}},
      {ModSource::kVelocity, ModTarget::kSize, 0.25f, 0.5f, {}},
      {ModSource::kJoystickY, ModTarget::kDensity, 1.0f, 8.0f, {}},
      {ModSource::kPressure, ModTarget::kBlowStrength, 0.75f, 2.0f, {}},
      {ModSource::kJoystickX, ModTarget::kColor, 1.0f, 0.0f, {255, 0, 0, 255}},
  };
  const SourceValues v{-0.5f, 0.75f, 1.0f, 0.5f};
  EXPECT_EQ(modulate(1.0f, ModTarget::kSize, mods, v),
            1.0f + (-0.5f * 0.5f * 0.25f) + (1.0f * 0.25f * 0.5f));
  EXPECT_EQ(modulate(1.0f, ModTarget::kSize, mods, v), 1.0625f);
  EXPECT_EQ(modulate(20.0f, ModTarget::kDensity, mods, v), 26.0f);
  EXPECT_EQ(modulate(1.0f, ModTarget::kBlowStrength, mods, v), 1.75f);
  // No modulation of a target: the base value.
  EXPECT_EQ(modulate(0.03f, ModTarget::kSize, {}, v), 0.03f);
  // Non-dyadic values: the same sum, in list order.
  const std::vector<Modulation> odd = {
      {ModSource::kJoystickX, ModTarget::kSize, 0.3f, 0.02f, {}},
      {ModSource::kPressure, ModTarget::kSize, 0.7f, -0.01f, {}},
  };
  const SourceValues w{0.6f, 0.0f, 0.0f, 0.9f};
  EXPECT_EQ(modulate(0.03f, ModTarget::kSize, odd, w),
            0.03f + 0.6f * 0.3f * 0.02f + 0.9f * 0.7f * -0.01f);
}

TEST(Modulation, ColourIsTheEq6And7ConvexCombination) {
  const Rgba8 base{64, 32, 16, 255};
  const std::vector<Modulation> mods = {
      {ModSource::kJoystickX, ModTarget::kColor, 1.0f, 0.0f, {255, 0, 0, 255}},
      {ModSource::kPressure, ModTarget::kColor, 0.5f, 0.0f, {0, 128, 0, 0}},
      {ModSource::kJoystickY, ModTarget::kColor, 0.0f, 0.0f, {0, 0, 255, 255}},  // w = 0: inactive
      {ModSource::kJoystickX, ModTarget::kSize, 1.0f, 0.5f, {}},                 // other target
  };
  // N = 2 active colour modulations. s: joystick x = −1 (|s| = 1), pressure = 0.5.
  // α1 = 1·1/2 = 0.5, α2 = 0.5·0.5/2 = 0.125, α_b = 1 − 0.625 = 0.375.
  const SourceValues v{-1.0f, 0.9f, 0.0f, 0.5f};
  const ColorF c = modulate_color_f(base, mods, v);
  EXPECT_EQ(c[0], 0.375f * 64 + 0.5f * 255 + 0.125f * 0);   // 151.5
  EXPECT_EQ(c[1], 0.375f * 32 + 0.5f * 0 + 0.125f * 128);   // 28
  EXPECT_EQ(c[2], 0.375f * 16 + 0.5f * 0 + 0.125f * 0);     // 6
  EXPECT_EQ(c[3], 0.375f * 255 + 0.5f * 255 + 0.125f * 0);  // 223.125
  EXPECT_EQ(c[0], 151.5f);
  EXPECT_EQ(modulate_color(base, mods, v), (Rgba8{152, 28, 6, 223}));
  // No active colour modulation: the base colour.
  EXPECT_EQ(modulate_color(base, {}, v), base);
  const SourceValues zero{};
  EXPECT_EQ(modulate_color(base, mods, zero), base);  // all |s| = 0
}

TEST(Modulation, ColourStaysInTheConvexHull) {
  SplitMix64 rng(77);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<Modulation> mods;
    const Rgba8 base{std::uint8_t(rng.next()), std::uint8_t(rng.next()), std::uint8_t(rng.next()),
                     std::uint8_t(rng.next())};
    const int n = int(rng.next() % 6);
    int lo = base.r, hi = base.r;
    for (int k = 0; k < n; ++k) {
      Modulation m;
      m.source = kAllModSources[rng.next() % 4];
      m.target = ModTarget::kColor;
      m.weight = rng.uniform();
      m.color = {std::uint8_t(rng.next()), 0, 0, 255};
      lo = std::min<int>(lo, m.color.r);
      hi = std::max<int>(hi, m.color.r);
      mods.push_back(m);
    }
    const SourceValues v{2 * rng.uniform() - 1, 2 * rng.uniform() - 1, rng.uniform(),
                         rng.uniform()};
    const ColorF c = modulate_color_f(base, mods, v);
    ASSERT_GE(c[0], float(lo) - 1e-3f) << trial;
    ASSERT_LE(c[0], float(hi) + 1e-3f) << trial;
  }
}

TEST(Modulation, NamesAreStable) {
  EXPECT_EQ(to_string(ModSource::kJoystickX), "joystick_x");
  EXPECT_EQ(to_string(ModSource::kJoystickY), "joystick_y");
  EXPECT_EQ(to_string(ModSource::kVelocity), "velocity");
  EXPECT_EQ(to_string(ModSource::kPressure), "pressure");
  EXPECT_EQ(to_string(ModTarget::kSize), "size");
  EXPECT_EQ(to_string(ModTarget::kDensity), "density");
  EXPECT_EQ(to_string(ModTarget::kColor), "color");
  EXPECT_EQ(to_string(ModTarget::kBlowStrength), "blow_strength");
}

TEST(Modulation, VelocitySourceIsNormalizedStrokeSpeed) {
  BrushSettings st;
  st.max_stroke_speed = 2.0f;
  const Brush brush(st, 1);
  std::vector<TipSample> s(2);
  s[1].time = 0.5;
  s[1].position = {0.5f, 0, 0};  // 1 m/s, straight: p' = 1 m/s everywhere
  const HermiteSegment seg = hermite_segment(s, 0);
  EXPECT_FLOAT_EQ(brush.sources_at(seg, s[0], s[1], 0.25).velocity, 0.5f);
  s[0].joystick_x = -1.0f;
  s[1].joystick_x = 1.0f;
  s[1].pressure = 0.8f;
  EXPECT_FLOAT_EQ(brush.sources_at(seg, s[0], s[1], 0.125).joystick_x, -0.5f);
  EXPECT_FLOAT_EQ(brush.sources_at(seg, s[0], s[1], 0.375).pressure, 0.6f);
}

}  // namespace
