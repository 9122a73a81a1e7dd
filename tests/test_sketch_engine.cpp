// The 3D sketch engine of seed 001, tested by what a user sees: frozen sketches stay put until
// touched and waking spreads locally (§4.6), the eraser removes what lies in its sphere
// (§4.5.3), settling stops the diffusion by the diffusion time (§4.3), hands and blows push
// as eq. 2 and eq. 3 say, speeds stay bounded, the capacity limit refuses cleanly, and the
// state is bit-identical across thread counts and against the scalar reference update.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sketch3d/engine.hpp"
#include "support/text.hpp"

namespace {

using flowsculpt::core::Vec3;
using namespace flowsculpt::sketch3d;

constexpr float kDt = 1.0f / 60.0f;

SketchEngine make_engine(const EngineParams& params) {
  auto engine = SketchEngine::create(params);
  EXPECT_TRUE(engine.ok()) << engine.error().message;
  return std::move(engine).value();
}

/// Parameters without diffusion: only the tested influence moves particles.
EngineParams still_params() {
  EngineParams p;
  p.noise.speed = 0.0f;
  return p;
}

std::vector<ParticleInit> random_particles(std::size_t n, Vec3 lo, Vec3 hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<ParticleInit> out(n);
  for (ParticleInit& q : out) {
    q.position = {lo.x + (hi.x - lo.x) * u(rng), lo.y + (hi.y - lo.y) * u(rng),
                  lo.z + (hi.z - lo.z) * u(rng)};
    q.damping = 0.2f * u(rng);
  }
  return out;
}

/// Particles are reordered by grid cell every few steps, so tests name them by colour.
ParticleInit tagged(Vec3 position, std::uint32_t id, Vec3 velocity = {}) {
  return {position, velocity, flowsculpt::core::Rgba8::unpack(id), 0.0f};
}
std::size_t index_of(const Particles& p, std::uint32_t id) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.rgba[i] == id) return i;
  ADD_FAILURE() << "no particle " << id;
  return 0;
}

Vec3 position(const Particles& p, std::size_t i) { return {p.x[i], p.y[i], p.z[i]}; }
Vec3 velocity(const Particles& p, std::size_t i) { return {p.vx[i], p.vy[i], p.vz[i]}; }

/// A scripted session touching every feature: strokes, hand, blow, freeze, erase, unfreeze,
/// settling, particles leaving the volume, a new grid. Returns the state hash after every step.
template <class Step>
std::vector<std::uint64_t> scripted_session(Step step, SimdWidth width = SimdWidth::best) {
  EngineParams params;
  params.simd = width;
  params.volume = {{-1.0f, 0.0f, -1.0f}, {1.0f, 2.0f, 1.0f}};
  params.settling = true;
  params.diffusion_time = 0.4f;
  params.noise.speed = 0.3f;
  params.reorder_interval = 7;
  SketchEngine engine = make_engine(params);
  EXPECT_TRUE(engine.add(random_particles(3001, {-1, 0, -1}, {1, 2, 1}, 11)).ok());
  std::vector<std::uint64_t> hashes;
  for (int k = 0; k < 60; ++k) {
    const float t = float(k) * kDt;
    const HandSphere hand{
        {-0.5f + 2.0f * t, 1.0f, 0.0f}, {-0.5f + 2.0f * (t - kDt), 1.0f, 0.0f}, 0.3f, 1.5f};
    const BlowCone blow{{0.0f, 1.0f, 0.9f}, {0.0f, 0.0f, -1.0f}, 1.2f, 0.8f};
    const Influences in{{&hand, k % 3 == 0 ? 0u : 1u}, {&blow, k > 30 ? 1u : 0u}};
    if (k == 10) engine.freeze();
    if (k == 15) {
      auto fast = random_particles(200, {0.8f, 0.2f, -0.5f}, {0.99f, 1.8f, 0.5f}, 12);
      for (ParticleInit& q : fast) q.velocity = {4.0f, 0.0f, 0.0f};  // sprayed out of the box
      EXPECT_TRUE(engine.add(fast).ok());
    }
    if (k == 20) engine.erase({0.3f, 1.2f, 0.2f}, 0.35f);
    if (k == 35) engine.erase({0.1f, 1.0f, 0.0f}, 0.2f);  // where the hand woke particles
    if (k == 40) engine.unfreeze();
    if (k == 45) {
      params.cell_size = 0.13f;
      params.w_grid = 0.25f;
      EXPECT_TRUE(engine.set_params(params).ok());
    }
    EXPECT_TRUE(step(engine, in).ok());
    hashes.push_back(engine.state_hash());
  }
  return hashes;
}

TEST(SketchEngine, FastPathMatchesTheScalarReferenceBitForBit) {
  const auto reference = scripted_session(
      [](SketchEngine& e, const Influences& in) { return e.step_reference(kDt, in); });
  std::vector<SimdWidth> widths{SimdWidth::x8};
  if (simd_width_available(SimdWidth::x16)) widths.push_back(SimdWidth::x16);
  for (const SimdWidth width : widths) {
    const auto fast = scripted_session(
        [](SketchEngine& e, const Influences& in) { return e.step(kDt, in); }, width);
    ASSERT_EQ(fast.size(), reference.size());
    for (std::size_t k = 0; k < fast.size(); ++k)
      ASSERT_EQ(fast[k], reference[k]) << "step " << k << ", width " << int(width);
  }
}

TEST(SketchEngine, OneAndTwoThreadsGiveTheSameState) {
  const int saved = omp_get_max_threads();
  const auto run = [](int threads) {
    omp_set_num_threads(threads);
    return scripted_session([](SketchEngine& e, const Influences& in) { return e.step(kDt, in); });
  };
  const auto one = run(1), two = run(2), three = run(3);
  omp_set_num_threads(saved);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
}

TEST(SketchEngine, FrozenParticlesStayUntilTouchedAndWakingSpreadsToNeighbours) {
  EngineParams params;
  params.noise.speed = 0.05f;
  SketchEngine engine = make_engine(params);
  // A row of particles along x, 2 cm apart; id = index.
  constexpr std::uint32_t kRow = 101, kStroke = 1000;
  for (std::uint32_t i = 0; i < kRow; ++i)
    ASSERT_TRUE(engine.add(tagged({float(i) * 0.02f, 1.5f, 0.0f}, i)).ok());
  for (int k = 0; k < 30; ++k) ASSERT_TRUE(engine.step(kDt).ok());  // let it diffuse a little
  engine.freeze();
  std::vector<Vec3> frozen_at(kRow);
  for (std::uint32_t i = 0; i < kRow; ++i)
    frozen_at[i] = position(engine.particles(), index_of(engine.particles(), i));
  for (int k = 0; k < 120; ++k) ASSERT_TRUE(engine.step(kDt).ok());
  const Particles& p = engine.particles();
  for (std::uint32_t id = 0; id < kRow; ++id) {
    const std::size_t i = index_of(p, id);
    ASSERT_EQ(position(p, i), frozen_at[id]) << "frozen particle " << id << " moved";
    ASSERT_EQ(velocity(p, i), (Vec3{}));
    ASSERT_TRUE(p.flags[i] & kFrozen);
  }
  // A new stroke near the row is not frozen and diffuses.
  const Vec3 stroke_at{0.0f, 0.8f, 0.5f};
  ASSERT_TRUE(engine.add(tagged(stroke_at, kStroke)).ok());
  // A hand sweeps along +x at 2 m/s through the start of the row, from x = 0 to x = 0.33.
  const float hand_radius = 0.15f;
  float max_touched_x = -1.0f;
  for (int k = 0; k < 10; ++k) {
    const Vec3 at{2.0f * float(k + 1) * kDt, 1.5f, 0.0f}, was{2.0f * float(k) * kDt, 1.5f, 0.0f};
    const HandSphere hand{at, was, hand_radius, 1.0f};
    max_touched_x = at.x + hand_radius;
    ASSERT_TRUE(engine.step(kDt, {{&hand, 1}, {}}).ok());
  }
  for (int k = 0; k < 60; ++k) ASSERT_TRUE(engine.step(kDt).ok());
  const Particles& q = engine.particles();
  const std::size_t stroke = index_of(q, kStroke);
  EXPECT_FALSE(q.flags[stroke] & kFrozen);
  EXPECT_NE(position(q, stroke), stroke_at);
  int woken_beyond_hand = 0, far_frozen = 0, far = 0;
  for (std::uint32_t id = 0; id < kRow; ++id) {
    const std::size_t i = index_of(q, id);
    const float x0 = frozen_at[id].x;
    if (x0 < 0.25f) {
      EXPECT_FALSE(q.flags[i] & kFrozen) << "touched particle at x = " << x0;
    }
    if (x0 > max_touched_x + 0.02f && !(q.flags[i] & kFrozen)) ++woken_beyond_hand;
    if (x0 > 1.2f) {
      ++far;
      if ((q.flags[i] & kFrozen) && position(q, i) == frozen_at[id]) ++far_frozen;
    }
  }
  EXPECT_GT(woken_beyond_hand, 0) << "waking must spread beyond the hand's reach";
  EXPECT_EQ(far_frozen, far) << "waking must stay local";
}

TEST(SketchEngine, EraserRemovesExactlyWhatLiesInItsSphere) {
  EngineParams params = still_params();
  params.reorder_interval = 4;
  SketchEngine engine = make_engine(params);
  std::vector<ParticleInit> lattice;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 20; ++k)
        lattice.push_back(
            {{-0.5f + 0.05f * float(i), 1.0f + 0.05f * float(j), -0.5f + 0.05f * float(k)},
             {},
             {},
             0.0f});
  ASSERT_TRUE(engine.add(lattice).ok());
  engine.set_paused(true);  // the eraser works while paused
  const Vec3 center{0.01f, 1.47f, 0.02f};
  const double radius = 0.2337;
  std::size_t inside = 0;
  std::vector<bool> expect_erased;
  for (const ParticleInit& q : lattice) {
    const double dx = q.position.x - center.x, dy = q.position.y - center.y,
                 dz = q.position.z - center.z;
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    ASSERT_GT(std::abs(d - radius), 1e-4) << "no particle on the boundary";
    expect_erased.push_back(d <= radius);
    inside += d <= radius;
  }
  ASSERT_GT(inside, 100u);
  EXPECT_EQ(engine.erase(center, float(radius)), inside);
  const Particles& p = engine.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    ASSERT_EQ(!(p.flags[i] & kActive), expect_erased[i]) << "particle " << i;
  EXPECT_EQ(engine.active_count(), lattice.size() - inside);
  // Erased particles are dropped at the next reorder, the others kept in full.
  engine.set_paused(false);
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(engine.step(kDt).ok());
  EXPECT_EQ(engine.particles().size(), lattice.size() - inside);
  EXPECT_EQ(engine.active_count(), lattice.size() - inside);
}

double mean_speed(const Particles& p) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    sum += length(velocity(p, i));
    ++n;
  }
  return n ? sum / double(n) : 0.0;
}

TEST(SketchEngine, SettledParticlesStopByTheDiffusionTimeAndATouchRestartsThem) {
  EngineParams params;
  params.noise.speed = 0.2f;
  params.settling = true;
  params.diffusion_time = 1.0f;
  SketchEngine engine = make_engine(params);
  auto init = random_particles(2000, {-1, 0.5f, -1}, {1, 2.5f, 1}, 3);
  for (ParticleInit& q : init) q.damping = 0.0f;
  ASSERT_TRUE(engine.add(init).ok());
  double early = 0.0, late = 0.0;
  for (int k = 1; k <= 90; ++k) {  // 1.5 s
    ASSERT_TRUE(engine.step(kDt).ok());
    if (k == 15) early = mean_speed(engine.particles());
    if (k == 57) late = mean_speed(engine.particles());  // 0.95 of the diffusion time
  }
  EXPECT_GT(early, 0.05);
  EXPECT_LT(late, 0.15 * early) << "diffusion fades toward the diffusion time";
  const Particles& p = engine.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    ASSERT_TRUE(p.flags[i] & kSettled);
    ASSERT_EQ(velocity(p, i), (Vec3{})) << "particle " << i << " still moves";
  }
  // A hand moving through the middle restarts the particles it touches.
  const HandSphere hand{{0.0f, 1.5f, 0.0f}, {0.0f, 1.5f - 1.0f * kDt, 0.0f}, 0.3f, 1.0f};
  ASSERT_TRUE(engine.step(kDt, {{&hand, 1}, {}}).ok());
  int restarted = 0, settled = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.flags[i] & kActive)) continue;
    const bool touched = length(position(p, i) - hand.position) < 0.29f;
    if (touched) {
      EXPECT_FALSE(p.flags[i] & kSettled);
      restarted += p.age[i] < 0.1f && p.vy[i] > 0.0f;
    } else {
      settled += (p.flags[i] & kSettled) != 0;
    }
  }
  EXPECT_GT(restarted, 10);
  EXPECT_GT(settled, 1000);
}

TEST(SketchEngine, ParticlesOutsideTheVolumeAreInactive) {
  SketchEngine engine = make_engine(still_params());
  const float wall = engine.params().volume.hi.x;
  ASSERT_TRUE(engine.add(tagged({wall - 0.05f, 1.0f, 0.0f}, 1, {6.0f, 0.0f, 0.0f})).ok());
  ASSERT_TRUE(engine.add(tagged({0.0f, 1.0f, 0.0f}, 2)).ok());
  ASSERT_TRUE(engine.add(tagged({0.0f, -0.5f, 0.0f}, 3)).ok());  // below the floor
  EXPECT_FALSE(engine.particles().flags[2] & kActive);
  EXPECT_EQ(engine.active_count(), 2u);
  ASSERT_TRUE(engine.step(kDt).ok());  // step 0 reorders: the inactive one is dropped
  EXPECT_EQ(engine.particles().size(), 2u);
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(engine.step(kDt).ok());
  const Particles& p = engine.particles();
  ASSERT_EQ(p.size(), 2u);  // the next compaction waits for the next reorder
  const std::size_t out = index_of(p, 1);
  EXPECT_FALSE(p.flags[out] & kActive);
  EXPECT_GT(p.x[out], wall);
  EXPECT_TRUE(p.flags[index_of(p, 2)] & kActive);
  const Vec3 left = position(p, out);
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(engine.step(kDt).ok());
  EXPECT_EQ(position(p, out), left) << "inactive particles are not simulated";
  for (int k = 0; k < 7; ++k) ASSERT_TRUE(engine.step(kDt).ok());  // the 17th step reorders
  ASSERT_EQ(engine.particles().size(), 1u);
  EXPECT_EQ(engine.particles().rgba[0], 2u);
}

TEST(SketchEngine, CapacityLimitRefusesWithAMessageAndKeepsTheState) {
  EngineParams params;
  params.capacity = 100;
  SketchEngine engine = make_engine(params);
  ASSERT_TRUE(engine.add(random_particles(80, {-1, 0, -1}, {1, 2, 1}, 5)).ok());
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(engine.step(kDt).ok());
  const std::uint64_t before = engine.state_hash();
  const auto refused = engine.add(random_particles(30, {-1, 0, -1}, {1, 2, 1}, 6));
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("capacity"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("100"), std::string::npos) << refused.error().message;
  EXPECT_EQ(engine.state_hash(), before);
  ASSERT_TRUE(engine.add(random_particles(20, {-1, 0, -1}, {1, 2, 1}, 7)).ok());
  EXPECT_FALSE(engine.add({{0, 1, 0}, {}, {}, 0.0f}).ok());
  EXPECT_EQ(engine.particles().size(), 100u);
  // Erasing makes room at once.
  const std::size_t erased = engine.erase({0.0f, 1.0f, 0.0f}, 0.6f);
  ASSERT_GT(erased, 0u);
  EXPECT_TRUE(engine.add(random_particles(erased, {-1, 0, -1}, {1, 2, 1}, 8)).ok());
  EXPECT_FALSE(engine.add({{0, 1, 0}, {}, {}, 0.0f}).ok());
  // A bad particle refuses the whole batch.
  engine.erase({0.0f, 1.0f, 0.0f}, 5.0f);
  std::vector<ParticleInit> batch(3);
  batch[1].position.y = std::nanf("");
  const std::uint64_t kept = engine.state_hash();
  EXPECT_FALSE(engine.add(batch).ok());
  EXPECT_EQ(engine.state_hash(), kept);
}

TEST(SketchEngine, HandPushesParticlesAlongItsMotionWithLinearFallOff) {
  const EngineParams params = still_params();
  SketchEngine engine = make_engine(params);
  const Vec3 center{0.0f, 1.5f, 0.0f};
  const float radius = 0.2f, speed = 1.5f, strength = 2.0f;
  std::vector<float> distance;
  for (int i = 0; i <= 12; ++i) {
    distance.push_back(0.025f * float(i));
    ASSERT_TRUE(engine.add({{center.x + distance.back(), center.y, center.z}, {}, {}, 0.0f}).ok());
  }
  const HandSphere hand{center, {center.x, center.y, center.z - speed * kDt}, radius, strength};
  ASSERT_TRUE(engine.step(kDt, {{&hand, 1}, {}}).ok());
  const Particles& p = engine.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = p.x[i] - center.x;
    // v = w_ext·v_sphere (eq. 2 in the v_sum of §3.2; k_d = 0, nothing else moves yet).
    const double expect =
        d < radius ? params.w_external * speed * (1.0 - d / radius) * strength : 0.0;
    EXPECT_NEAR(p.vz[i], expect, 1e-5 * speed) << "distance " << d;
    EXPECT_EQ(p.vx[i], 0.0f);
    EXPECT_EQ(p.vy[i], 0.0f);
    if (d < radius) {
      EXPECT_GT(p.z[i], center.z) << "moved along the hand's motion";
    }
  }
}

TEST(SketchEngine, ConePushesAwayFromTheApexInside60DegreesOnly) {
  const EngineParams params = still_params();
  SketchEngine engine = make_engine(params);
  const Vec3 apex{-1.0f, 1.5f, 0.0f};
  const float range = 1.0f, strength = 0.8f, r = 0.5f;
  std::vector<Vec3> start;
  for (const double deg : {0, 10, 20, 29, 31, 45, 90, 180}) {
    const double a = deg * std::numbers::pi / 180.0;
    start.push_back({apex.x + r * float(std::cos(a)), apex.y + r * float(std::sin(a)), apex.z});
  }
  start.push_back({apex.x + 1.1f, apex.y, apex.z});  // on the axis, beyond the range
  for (std::uint32_t id = 0; id < start.size(); ++id)
    ASSERT_TRUE(engine.add(tagged(start[id], id)).ok());
  const BlowCone blow{apex, {2.0f, 0.0f, 0.0f}, range, strength};
  ASSERT_TRUE(engine.step(kDt, {{}, {&blow, 1}}).ok());
  const Particles& p = engine.particles();
  const double alpha = 30.0 * std::numbers::pi / 180.0;
  int inside = 0;
  for (std::uint32_t id = 0; id < start.size(); ++id) {
    const Vec3 d = start[id] - apex, v = velocity(p, index_of(p, id));
    const double dist = length(d), theta = std::acos(std::min(1.0, double(d.x) / dist));
    if (theta < alpha && dist < range) {
      ++inside;
      // v = w_ext·v_cone, eq. 3, along the ray from the apex.
      const double expect =
          params.w_external * (1.0 - dist / range) * (1.0 - theta / alpha) * strength;
      EXPECT_NEAR(length(v), expect, 1e-6) << "angle " << theta * 180.0 / std::numbers::pi;
      EXPECT_GT(dot(v, d), 0.0f) << "pushed away from the apex";
      EXPECT_NEAR(dot(v, d) / (length(v) * dist), 1.0, 1e-5) << "along the ray";
    } else {
      EXPECT_EQ(v, (Vec3{})) << "outside the cone, angle " << theta * 180.0 / std::numbers::pi;
    }
  }
  EXPECT_EQ(inside, 4);
}

TEST(SketchEngine, SpeedStaysBoundedOverAThousandSteps) {
  EngineParams params;
  params.noise.speed = 0.3f;
  SketchEngine engine = make_engine(params);
  auto init = random_particles(4000, {-1, 0.5f, -1}, {1, 2.5f, 1}, 9);
  for (ParticleInit& q : init) q.damping = 0.0f;  // water: the least damped
  ASSERT_TRUE(engine.add(init).ok());
  const float hand_speed = 3.0f, hand_strength = 2.0f, blow_strength = 2.0f;
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    // A hand circling through the particles and a blow that never stops.
    const float a = float(k) * kDt * hand_speed / 0.8f, b = float(k - 1) * kDt * hand_speed / 0.8f;
    const HandSphere hand{{0.8f * std::cos(a), 1.5f, 0.8f * std::sin(a)},
                          {0.8f * std::cos(b), 1.5f, 0.8f * std::sin(b)},
                          0.4f,
                          hand_strength};
    const BlowCone blow{{0.0f, 1.5f, 2.0f}, {0.0f, 0.0f, -1.0f}, 2.5f, blow_strength};
    ASSERT_TRUE(engine.step(kDt, {{&hand, 1}, {&blow, 1}}).ok());
    const Particles& p = engine.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.flags[i] & kActive) worst = std::max(worst, double(length(velocity(p, i))));
  }
  // The contraction bound (engine.hpp): (w_ext·max|v_ext| + w_noise·max|v_noise|)/(1 − 0.9),
  // with |v_noise| < 8·speed (8 RMS) and |v_ext| at most both influences at full strength.
  const double external = hand_speed * hand_strength + blow_strength;
  const double bound = (params.w_external * external + params.w_noise * 8.0 * params.noise.speed) /
                       (1.0 - params.w_prev - params.w_grid);
  EXPECT_GT(worst, 0.5);
  EXPECT_LT(worst, bound);
  // Weights that could grow without bound are refused.
  params.w_prev = 0.7f;
  params.w_grid = 0.3f;
  EXPECT_FALSE(validate(params).ok());
}

TEST(SketchEngine, PauseStopsMotionWhileAddAndEraseWork) {
  SketchEngine engine = make_engine(EngineParams{});
  ASSERT_TRUE(engine.add(random_particles(500, {-1, 0.5f, -1}, {1, 2.5f, 1}, 10)).ok());
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(engine.step(kDt).ok());
  engine.set_paused(true);
  const Particles before = engine.particles();
  const HandSphere hand{{0.0f, 1.5f, 0.0f}, {0.0f, 1.4f, 0.0f}, 0.5f, 1.0f};
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(engine.step(kDt, {{&hand, 1}, {}}).ok());
  const Particles& p = engine.particles();
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(position(p, i), position(before, i));
  ASSERT_TRUE(engine.add({{0.1f, 1.0f, 0.1f}, {}, {}, 0.0f}).ok());
  EXPECT_EQ(engine.particles().size(), 501u);
  EXPECT_GT(engine.erase({0.0f, 1.5f, 0.0f}, 0.3f), 0u);
  engine.set_paused(false);
  ASSERT_TRUE(engine.step(kDt).ok());
  EXPECT_NE(position(engine.particles(), 0), position(before, 0));
}

TEST(SketchEngine, MemoryPerParticleIsItsArraysAndScratch) {
  // bytes_per_particle() counts the particle arrays (x, y, z, vx, vy, vz, rgba, k_d, age: 36 B,
  // flags 1 B) and the per-particle scratch of the update, per slot of capacity; the grid is
  // counted apart. (docs/performance.md reports it from `flowsculpt bench --scenario sketch`.)
  EngineParams params;
  params.capacity = 3000;
  SketchEngine engine;
  ASSERT_TRUE(engine.set_params(params).ok());
  std::vector<ParticleInit> init(3000);
  for (std::size_t i = 0; i < init.size(); ++i)
    init[i].position = {-1.0f + 0.0006f * float(i), 1.0f + 0.0002f * float(i), 0.5f};
  ASSERT_TRUE(engine.add(init).ok());
  ASSERT_TRUE(engine.step(kDt).ok());
  EXPECT_GE(engine.bytes_per_particle(), 37.0) << "the particle arrays alone";
  EXPECT_LE(engine.bytes_per_particle(), 64.0) << "the issue's memory budget";
  EXPECT_GT(engine.grid_bytes(), 0u);
}

TEST(SketchEngine, ParametersAreValidatedWithTheFieldNamed) {
  using flowsculpt::test::fails_naming;
  EngineParams params;
  params.cell_size = 0.001f;
  EXPECT_TRUE(fails_naming(validate(params), "cell_size"));
  params = {};
  params.diffusion_time = 0.0f;
  EXPECT_TRUE(fails_naming(validate(params), "diffusion_time"));
  params = {};
  params.noise.octaves = 12;
  EXPECT_TRUE(fails_naming(validate(params), "octaves"));
  SketchEngine engine;
  EXPECT_FALSE(engine.step(0.0f).ok());
  const HandSphere bad_hand{{0, 1, 0}, {0, 1, 0}, -1.0f, 1.0f};
  EXPECT_FALSE(engine.step(kDt, {{&bad_hand, 1}, {}}).ok());
}

}  // namespace

TEST(SketchEngine, BlowWakesTheFrozenAndSettledParticlesItReachesOnly) {
  // §4.6: frozen parts wake when blown on; §4.3: settled particles are reactivated by blowing.
  for (const bool settle : {false, true}) {
    EngineParams params;
    params.noise.speed = 0.05f;
    params.settling = settle;
    params.diffusion_time = 0.2f;
    params.volume = {{-0.5f, 1.0f, -1.5f}, {0.5f, 2.0f, 1.5f}};  // small: a fast test
    params.capacity = 1000;
    SketchEngine engine = make_engine(params);
    // A row along +z from z = 0.1 to 1.1 in front of the mouth at z = 0 (ids 0..49), and one
    // behind it (ids 100..149): the cone points along +z.
    for (std::uint32_t i = 0; i < 50; ++i) {
      ASSERT_TRUE(engine.add(tagged({0.0f, 1.5f, 0.1f + 0.02f * float(i)}, i)).ok());
      ASSERT_TRUE(engine.add(tagged({0.0f, 1.5f, -0.3f - 0.02f * float(i)}, 100 + i)).ok());
    }
    for (int k = 0; k < 30; ++k) ASSERT_TRUE(engine.step(kDt).ok());  // 0.5 s: settled if on
    if (!settle) engine.freeze();
    const Particles& p = engine.particles();
    const std::uint8_t stopped = settle ? kSettled : kFrozen;
    for (std::size_t i = 0; i < p.size(); ++i) ASSERT_TRUE(p.flags[i] & stopped);
    std::vector<Vec3> before(150);
    for (std::uint32_t id : {0u, 10u, 20u, 100u, 120u})
      before[id] = position(p, index_of(p, id));
    const BlowCone blow{{0.0f, 1.5f, 0.0f}, {0.0f, 0.0f, 1.0f}, 0.8f, 1.0f};
    for (int k = 0; k < 10; ++k) ASSERT_TRUE(engine.step(kDt, {{}, {&blow, 1}}).ok());
    for (std::uint32_t id : {0u, 10u, 20u}) {  // 0.1–0.5 m in front: inside the 0.8 m range
      const std::size_t i = index_of(p, id);
      EXPECT_FALSE(p.flags[i] & kFrozen) << "blown particle " << id << " still frozen";
      EXPECT_GT(p.z[i], before[id].z) << "blown particle " << id << " not pushed away";
    }
    for (std::uint32_t id : {100u, 120u}) {  // behind the mouth
      const std::size_t i = index_of(p, id);
      EXPECT_TRUE(p.flags[i] & stopped) << "particle " << id << " behind the mouth woke";
      EXPECT_EQ(position(p, i), before[id]);
    }
  }
}
