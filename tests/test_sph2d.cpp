// Physics of the 2D SPH liquid against analytic answers and experiment (seed 000 §4, eq. 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/parallel.hpp"
#include "core/polygon.hpp"
#include "core/simd.hpp"
#include "sph2d/analysis.hpp"
#include "sph2d/kernel.hpp"
#include "sph2d/solver.hpp"

using namespace flowsculpt;
using sph2d::Solver;

namespace {

using sph2d::PressureSolver;

sph2d::SceneDesc dam_break(float a, int per_a, PressureSolver solver = PressureSolver::kWcsph) {
  sph2d::SceneDesc s = sph2d::martin_moyce_scene(a, per_a);
  s.physics.solver = solver;
  return s;
}

sph2d::SceneDesc tank(float width, float depth, float dx,
                      PressureSolver solver = PressureSolver::kWcsph) {
  sph2d::SceneDesc s;
  s.name = "tank";
  s.container = {{0, 0}, {width, depth * 1.5f}};
  s.spacing = dx;
  s.blocks.push_back({{{0, 0}, {width, depth}}});
  s.physics.solver = solver;
  return s;
}

/// The physics tests run for every pressure solver: WCSPH (the paper's), DFSPH and IISPH (the
/// default).
class BothSolvers : public ::testing::TestWithParam<PressureSolver> {
 protected:
  /// The solver under test in a square box `size` m wide with one fluid `block` falling under
  /// gravity `g` [m/s²], at `spacing` [m].
  sph2d::SceneDesc falling_block(float size, float spacing, core::Box2 block, float g) const {
    sph2d::SceneDesc s;
    s.physics.solver = GetParam();
    s.container = {{0, 0}, {size, size}};
    s.spacing = spacing;
    s.blocks.push_back({block});
    s.physics.gravity = {0, -g};
    return s;
  }
};

std::string solver_name(const ::testing::TestParamInfo<PressureSolver>& info) {
  return sph2d::solver_name(info.param);
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Solver, BothSolvers,
                         ::testing::Values(PressureSolver::kWcsph, PressureSolver::kDfsph,
                                           PressureSolver::kIisph),
                         solver_name);

TEST(Kernel, IntegratesToOne) {
  const sph2d::CubicSpline2D k(0.01f);
  const double step = k.h / 200.0;
  double sum = 0;
  for (double x = -2 * k.h; x <= 2 * k.h; x += step)
    for (double y = -2 * k.h; y <= 2 * k.h; y += step) sum += k.W(float(std::hypot(x, y)));
  EXPECT_NEAR(sum * step * step, 1.0, 2e-3);
}

TEST(Kernel, GradientMatchesFiniteDifferenceAndIsAntisymmetric) {
  const sph2d::CubicSpline2D k(0.02f);
  for (float r = 0.001f; r < 0.04f; r += 0.0013f) {
    const float e = 1e-5f;
    const float fd = (k.W(r + e) - k.W(r - e)) / (2 * e);
    EXPECT_NEAR(k.dWdr(r), fd, 2e-2f * std::abs(k.dWdr(0.02f))) << "r=" << r;
  }
  // ∇W(r⃗) = dW/dr r⃗/|r⃗| is odd: the sum over a symmetric lattice vanishes.
  double gx = 0, gy = 0;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const float rx = i * 0.013f, ry = j * 0.013f, r = std::hypot(rx, ry);
      if (r == 0) continue;
      gx += k.dWdr(r) * rx / r;
      gy += k.dWdr(r) * ry / r;
    }
  EXPECT_NEAR(gx, 0.0, 1e-6);
  EXPECT_NEAR(gy, 0.0, 1e-6);
  EXPECT_EQ(k.W(2.0f * k.h), 0.0f);
  EXPECT_EQ(k.dWdr(2.0f * k.h), 0.0f);
}

TEST(Kernel, EveryLaneWidthEvaluatesTheSameSpline) {
  // The solvers' passes evaluate kernel.hpp's spline_shape and SplineGrad::over_r on 8 lanes
  // (SIMD path) or on floats (scalar path, and CubicSpline2D::W and dWdr, tested above): lane
  // by lane they give the same bits, so the tests above check what every pass runs.
  const sph2d::CubicSpline2D k(0.013f);
  const sph2d::SplineGrad g = k.grad();
  for (int s = 0; s < 40; ++s) {
    core::simd::f8 r;
    for (int l = 0; l < 8; ++l) r[l] = k.support() * float(8 * s + l + 1) / 321.0f;  // (0, 2h)
    const core::simd::f8 q = r * g.inv_h, r2 = r * r;
    const core::simd::f8 shape = sph2d::spline_shape(q), over_r = g.over_r(r2);
    for (int l = 0; l < 8; ++l) {
      EXPECT_EQ(shape[l], sph2d::spline_shape(q[l])) << "r=" << r[l];
      EXPECT_EQ(over_r[l], g.over_r(r2[l])) << "r=" << r[l];
      EXPECT_EQ(k.dWdr(r[l]), over_r[l] * r[l]) << "r=" << r[l];
      EXPECT_NEAR(k.sigma * shape[l], k.W(r[l]), 1e-6f * k.sigma) << "r=" << r[l];
    }
  }
}

TEST(Solver, RestLatticeHasRestDensity) {
  Solver s(tank(0.2f, 0.1f, 0.005f));
  (void)s.step(1e-6);  // computes densities
  // An interior particle of the initial lattice has exactly ρ0 (mass calibration).
  const auto x = s.x(), y = s.y(), rho = s.density();
  int checked = 0;
  for (std::uint32_t i = 0; i < s.count(); ++i)
    if (x[i] > 0.05f && x[i] < 0.15f && y[i] > 0.03f && y[i] < 0.07f) {
      EXPECT_NEAR(rho[i], 1000.0f, 1.0f);
      ++checked;
    }
  EXPECT_GT(checked, 50);
}

TEST_P(BothSolvers, HydrostaticTankPressureAndRest) {
  // WCSPH, the paper's method, meets the gates. DFSPH rebuilds its pressure every step
  // from a Jacobi solve (no warm start), so its particles jiggle by a fraction of a spacing:
  // its gates are the ones it meets, stated here and in docs/performance.md.
  const bool dfsph = GetParam() == PressureSolver::kDfsph;
  const float dx = 0.004f, depth = 0.1f, width = 0.2f;
  Solver s(tank(width, depth, dx, GetParam()));
  s.settle(2.0, 0.05);  // damped settling into hydrostatic equilibrium; then the clock starts
  const auto n = s.count();
  std::vector<float> x0(s.x().begin(), s.x().end()), y0(s.y().begin(), s.y().end());
  std::vector<std::uint32_t> id0(s.id().begin(), s.id().end());
  s.advance_to(4.5);
  // Pressure at depth, averaged over the last 0.5 s (a pressure probe), h measured from the
  // free surface (half a spacing above the top particle centres).
  const float fracs[3] = {0.25f, 0.5f, 0.75f};
  double p_sum[3] = {0, 0, 0}, surface_sum = 0;
  int samples = 0;
  for (double t = 4.51; t <= 5.0 + 1e-9; t += 0.01, ++samples) {
    s.advance_to(t);
    const float surface = *std::max_element(s.y().begin(), s.y().end()) + 0.5f * dx;
    surface_sum += surface;
    for (int k = 0; k < 3; ++k)
      p_sum[k] += sph2d::mean_pressure_at(s, surface - fracs[k] * depth, 0.25f * width,
                                          0.75f * width);
  }

  // Drift over 5 s of free (undamped) evolution. The bulk stays put: the mean displacement is
  // under 0.1 spacing and 95% of particles move less than half a spacing. (Free-surface
  // particles carry no pressure and may creep along the surface by up to ~1 spacing.)
  std::vector<float> px(n), py(n);
  for (std::uint32_t i = 0; i < n; ++i) px[id0[i]] = x0[i], py[id0[i]] = y0[i];
  std::vector<float> d(n);
  double mean = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t k = s.id()[i];
    d[i] = std::hypot(s.x()[i] - px[k], s.y()[i] - py[k]) / dx;
    mean += d[i] / n;
  }
  std::sort(d.begin(), d.end());
  // IISPH: the slow creep of a resting lattice is chaotic in its solve's iteration budget — the
  // mean drift measured 0.10–0.27 spacings for budgets of 6–20 extra iterations, while the
  // speed and pressure gates below held for each (docs/performance.md).
  const bool iisph = GetParam() == PressureSolver::kIisph;
  EXPECT_LT(mean, dfsph ? 0.25 : iisph ? 0.35 : 0.1) << "mean drift in spacings";
  EXPECT_LT(d[n * 95 / 100], dfsph ? 0.75f : iisph ? 1.25f : 0.5f)
      << "95th percentile drift in spacings";
  EXPECT_LT(d[n - 1], dfsph || iisph ? 3.0f : 1.5f) << "largest drift in spacings";
  // DFSPH: 20 kg of water with under 2 mJ, an rms speed under 1.5 cm/s.
  const double rest_energy = GetParam() == PressureSolver::kWcsph ? 1e-6 : dfsph ? 2e-3 : 1e-2;
  EXPECT_LT(sph2d::kinetic_energy(s), rest_energy) << "the tank comes to rest";
  if (GetParam() == PressureSolver::kIisph) {
    // The gates: no particle compressed more than 1%, the largest speed after settling
    // at most 1% of √(gH) (measured: 0.03%, docs/performance.md).
    float vmax = 0;
    for (std::uint32_t i = 0; i < n; ++i) vmax = std::max(vmax, std::hypot(s.vx()[i], s.vy()[i]));
    EXPECT_LE(vmax, 0.01f * std::sqrt(9.81f * depth));
    EXPECT_LE(sph2d::compression(s).largest, 0.01f);
  }

  for (int k = 0; k < 3; ++k) {
    const double p = p_sum[k] / samples;
    const double expected = 1000.0 * 9.81 * fracs[k] * depth;
    // DFSPH reads 3-4% high: its pressure also holds the jiggle.
    EXPECT_NEAR(p, expected, (dfsph ? 0.05 : 0.03) * expected) << "depth " << fracs[k];
  }
  EXPECT_EQ(sph2d::count_escaped_or_invalid(s), 0u);
}

TEST_P(BothSolvers, ConservesParticlesAndMass) {
  Solver s(dam_break(0.1f, 20, GetParam()));
  const auto n = s.count();
  const double mass = n * double(s.particle_mass());
  s.advance_to(0.3);
  ASSERT_EQ(s.count(), n);
  EXPECT_EQ(s.count() * double(s.particle_mass()), mass);
  std::set<std::uint32_t> ids(s.id().begin(), s.id().end());
  EXPECT_EQ(ids.size(), n);  // every particle once: the reordering is a permutation
  EXPECT_EQ(*ids.rbegin(), n - 1);
}

TEST_P(BothSolvers, DamBreakMatchesMartinMoyce) {
  const float a = 0.25f;
  Solver s(dam_break(a, 40, GetParam()));
  const float scale = std::sqrt(2.0f * 9.81f / a);  // T = t √(2g/a)
  std::vector<float> T, Z;
  for (int f = 1; f <= 100; ++f) {
    const double t = f * (3.0 / scale) / 100;
    s.advance_to(t);
    T.push_back(float(t * scale));
    Z.push_back(sph2d::front_x(s) / a);
  }
  const auto e = sph2d::martin_moyce_error(T, Z);
  EXPECT_LE(e.rms_relative, 0.08f) << "shift " << e.shift;
  EXPECT_LE(e.shift, 0.2f);
  EXPECT_GT(Z.back(), 3.0f);  // the front really travelled
  EXPECT_EQ(sph2d::count_escaped_or_invalid(s), 0u);
}

TEST_P(BothSolvers, BitIdenticalForOneAndTwoThreads) {
  // 300 steps on the 8-lane path (the default), 60 on the 1-lane scalar path.
  for (const auto& [path, steps] : {std::pair{sph2d::KernelPath::kSimd, 300},
                                    std::pair{sph2d::KernelPath::kScalar, 60}}) {
    SCOPED_TRACE(path == sph2d::KernelPath::kSimd ? "8 lanes" : "1 lane");
    auto run = [&](int threads) {
      core::set_thread_count(threads);
      sph2d::SolverOptions options;
      options.path = path;
      Solver s(dam_break(0.1f, 25, GetParam()), options);
      for (int k = 0; k < steps; ++k) (void)s.step(1.0);
      core::set_thread_count(0);
      return s.state_hash();
    };
    const auto h1 = run(1), h2 = run(2);
    EXPECT_EQ(h1, h2);
    EXPECT_EQ(run(1), h1);  // and repeatable
  }
}

TEST(Solver, ScalarPathAgreesWithSimdPath) {
  // Every neighbour pass is one template over the lane count: the scalar path (1 lane) runs
  // the arithmetic of the SIMD path (8 lanes), summed in another order. After 40 steps of a
  // small dam break the states agree to rounding (grown through DFSPH's and IISPH's iterated
  // solves), for every solver and for DFSPH with and without neighbour lists.
  struct Case {
    PressureSolver solver;
    bool lists;
    float position;  // largest position difference allowed, in spacings
    float density;   // largest density difference allowed [kg/m³, of 1000]
  };
  // IISPH's free-surface test (a particle lacking more than 5% of ρ0 gets p = 0) is a switch:
  // rounding flips a particle at the threshold now and then, and the paths part by a few
  // thousandths of a spacing (0.3% in density) over 40 steps — still far below what a wrong
  // term in either path gives.
  for (const Case k : {Case{PressureSolver::kWcsph, true, 1e-4f, 0.05f},
                       Case{PressureSolver::kDfsph, true, 5e-4f, 0.05f},
                       Case{PressureSolver::kDfsph, false, 5e-4f, 0.05f},
                       Case{PressureSolver::kIisph, true, 1e-2f, 10.0f}}) {
    SCOPED_TRACE(std::string(sph2d::solver_name(k.solver)) + (k.lists ? " lists" : " scan"));
    const sph2d::SceneDesc scene = dam_break(0.1f, 20, k.solver);
    sph2d::SolverOptions simd_options, scalar_options;
    simd_options.dfsph_neighbour_lists = scalar_options.dfsph_neighbour_lists = k.lists;
    // IISPH stops its CG on a tolerance; a fixed count keeps both paths on the same iterations
    // (otherwise one can stop an iteration earlier on a step where the error sits at it).
    if (k.solver == PressureSolver::kIisph)
      for (sph2d::SolverOptions* o : {&simd_options, &scalar_options})
        o->iisph_min_iterations = o->iisph_max_iterations = 6, o->iisph_cold_iteration_factor = 1;
    scalar_options.path = sph2d::KernelPath::kScalar;
    Solver simd(scene, simd_options), scalar(scene, scalar_options);
    // dt = 1/ceil(1/dt_CFL): IISPH's flow-speed dt can land one piece apart between the
    // paths (its CG carries rounding into v_max), so IISPH steps at a fixed 1 ms (below its
    // CFL and force limits here).
    const double max_dt = k.solver == PressureSolver::kIisph ? 1e-3 : 1.0;
    for (int step = 0; step < 40; ++step) {
      const double dt = simd.step(max_dt);
      EXPECT_NEAR(scalar.step(max_dt), dt, 1e-6 * dt);
    }
    EXPECT_NE(simd.state_hash(), scalar.state_hash());  // two paths really ran
    float worst = 0, worst_rho = 0;
    // Matched by id: a particle on a cell boundary may sort differently in the two runs.
    ASSERT_EQ(simd.count(), scalar.count());
    std::vector<std::uint32_t> at(scalar.count());
    for (std::uint32_t i = 0; i < scalar.count(); ++i) at[scalar.id()[i]] = i;
    for (std::uint32_t i = 0; i < simd.count(); ++i) {
      const std::uint32_t k = at[simd.id()[i]];
      worst = std::max(worst, std::hypot(simd.x()[i] - scalar.x()[k], simd.y()[i] - scalar.y()[k]));
      worst_rho = std::max(worst_rho, std::abs(simd.density()[i] - scalar.density()[k]));
    }
    EXPECT_LT(worst, k.position * scene.spacing);
    EXPECT_LT(worst_rho, k.density);
  }
}

TEST(Solver, DfsphNeighbourListsAgreeWithTheGridScan) {
  // The pressure solves read per-step neighbour lists; the reference scans the grid in every
  // pass. Same physics, different summation order: the states agree to rounding.
  const sph2d::SceneDesc scene = dam_break(0.1f, 20, PressureSolver::kDfsph);
  for (std::uint32_t cap : {0u, 8u}) {  // 8: most particles overflow and scan the grid
    SCOPED_TRACE(cap);
    sph2d::SolverOptions list_options;
    list_options.dfsph_neighbour_cap = cap;
    Solver lists(scene, list_options);
    sph2d::SolverOptions scan_options;
    scan_options.dfsph_neighbour_lists = false;
    Solver scan(scene, scan_options);
    for (int k = 0; k < 40; ++k) {
      const double dt = lists.step(1.0);
      EXPECT_NEAR(scan.step(1.0), dt, 1e-6 * dt);
    }
    float worst = 0, worst_rho = 0;
    for (std::uint32_t i = 0; i < lists.count(); ++i) {
      ASSERT_EQ(lists.id()[i], scan.id()[i]);
      worst = std::max(worst, std::hypot(lists.x()[i] - scan.x()[i], lists.y()[i] - scan.y()[i]));
      worst_rho = std::max(worst_rho, std::abs(lists.density()[i] - scan.density()[i]));
    }
    EXPECT_LT(worst, 1e-3f * scene.spacing);  // rounding, grown over 40 steps of iterated solves
    EXPECT_LT(worst_rho, 0.05f);  // kg/m³, of 1000
    EXPECT_GT(lists.bytes_per_particle(), scan.bytes_per_particle());
  }
}

TEST_P(BothSolvers, ACopyContinuesBitIdentically) {
  // Undo snapshots and reset copy the Solver; DFSPH's neighbour lists are not copied but
  // rebuilt from the same positions, so a copy steps exactly as the original.
  Solver a(dam_break(0.1f, 20, GetParam()));
  for (int k = 0; k < 30; ++k) (void)a.step(1.0);
  Solver b = a;
  Solver c(dam_break(0.1f, 20, GetParam()));
  c = a;
  for (int k = 0; k < 30; ++k) {
    (void)a.step(1.0);
    (void)b.step(1.0);
    (void)c.step(1.0);
  }
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(a.state_hash(), c.state_hash());
}

TEST_P(BothSolvers, ViolentSceneStaysFiniteAndContained) {
  // A tall column dropped into a small box: 10,000 steps, no NaN, nothing escapes.
  const sph2d::SceneDesc s = falling_block(0.3f, 0.006f, {{0.0f, 0.15f}, {0.12f, 0.3f}}, 30.0f);
  Solver sol(s);
  for (int k = 0; k < 10000; ++k) {
    (void)sol.step(1.0);
    if (k % 500 == 0) {
      ASSERT_EQ(sph2d::count_escaped_or_invalid(sol), 0u) << "step " << k;
    }
  }
  EXPECT_EQ(sph2d::count_escaped_or_invalid(sol), 0u);
}

TEST_P(BothSolvers, NothingLeaksThroughAThinObstacle) {
  // Fast fluid (strong gravity) falls onto a sliver of a wedge; no particle may ever be inside.
  sph2d::SceneDesc s = falling_block(0.4f, 0.005f, {{0.1f, 0.25f}, {0.3f, 0.4f}}, 50.0f);
  s.obstacles.push_back({{{0.05f, 0.12f}, {0.35f, 0.10f}, {0.35f, 0.102f}}});
  Solver sol(s);
  const auto& poly = s.obstacles[0].points;
  for (int k = 0; k < 3000; ++k) {
    (void)sol.step(1.0);
    for (std::uint32_t i = 0; i < sol.count(); ++i)
      ASSERT_FALSE(core::inside(poly, {sol.x()[i], sol.y()[i]})) << "step " << k;
  }
  EXPECT_EQ(sph2d::count_escaped_or_invalid(sol), 0u);
}

TEST_P(BothSolvers, HandsPutDownOnLiquidPackedByHundredfoldGravity) {
  // The soak's 60-minute failure (docs/performance.md, "Soak"), made deterministic: liquid
  // resting on the floor, gravity turned to its −1000 m/s² limit, then hand outlines (touch:
  // a moving obstacle) put down over the packed liquid, into corners and onto the walls. Before
  // the fix, particles pushed out of a hand or through a corner were placed on one spot
  // (clamped into the corner, projected onto the same surface point), piles of coincident
  // particles formed that no pressure separates (∇W = 0 at r = 0), the pressure solves hit
  // their iteration limits in every step at the speed cap, and the piles ended in NaN; WCSPH
  // kept the sound speed of g = 9.81 and compressed the liquid into piles at once.
  sph2d::SceneDesc scene;
  scene.physics.solver = GetParam();
  scene.container = {{0, 0}, {1, 1}};
  scene.spacing = 0.01f;
  scene.blocks.push_back({{{0, 0}, {1, 0.2f}}});
  scene.physics.viscosity = 1e-4f;
  scene.physics.expected_speed = 0.5f;
  scene.physics.gravity = {0, 0};
  Solver s(scene);
  s.physics().gravity = {0, -1000.0f};
  struct Hand {
    sph2d::Vec2 centre;
    float radius;
  };
  const Hand hands[] = {{{0.97f, 0.02f}, 0.05f}, {{0.3f, 0.05f}, 0.08f}, {{0.0f, 0.0f}, 0.1f},
                        {{1.0f, 0.1f}, 0.1f},    {{0.6f, 0.0f}, 0.04f}, {{0.5f, 0.1f}, 0.1f},
                        {{0.03f, 0.03f}, 0.06f}};
  const double frame = 1.0 / 30;
  for (int f = 0; f < 18; ++f) {
    if (f >= 4 && f % 2 == 0) {
      const Hand& h = hands[(f - 4) / 2];
      std::vector<sph2d::Vec2> octagon;
      for (int k = 0; k < 8; ++k)
        octagon.push_back({h.centre.x + h.radius * std::cos(0.785398f * k),
                           h.centre.y + h.radius * std::sin(0.785398f * k)});
      s.set_moving_obstacle(octagon, {0, 0});
    }
    const std::uint64_t before = s.steps();
    s.advance_to((f + 1) * frame);
    // A frame takes at most ceil(frame / min_dt) substeps: the CFL step at the speed cap
    // (667 here for DFSPH and IISPH, 3,334 for WCSPH at its sound speed for g = 1000).
    ASSERT_LE(s.steps() - before, std::uint64_t(std::ceil(frame / s.min_dt())) + 1)
        << "frame " << f;
    ASSERT_EQ(sph2d::count_escaped_or_invalid(s), 0u) << "frame " << f;
    std::vector<std::pair<float, float>> at;
    for (std::uint32_t i = 0; i < s.count(); ++i) at.emplace_back(s.x()[i], s.y()[i]);
    std::sort(at.begin(), at.end());
    ASSERT_EQ(std::adjacent_find(at.begin(), at.end()), at.end())
        << "frame " << f << ": two particles on one spot";
  }
  EXPECT_GT(s.max_speed(), 1.0f);  // the hands really moved the liquid
}

TEST_P(BothSolvers, HugeAccelerationsTakeBoundedSubsteps) {
  // A hook pushing every particle at 10⁸ m/s² (each its own way): the force condition alone
  // would ask for dt = 0.1 √(h/a) = 7 ns, 5 million substeps per frame. The step never goes
  // below the CFL step at the speed cap (Solver::min_dt: 134 substeps for this tenth of a
  // frame), and the state stays finite.
  Solver s(tank(0.1f, 0.05f, 0.005f, GetParam()));
  s.add_external_force([](const sph2d::ForceContext& c) {
    for (std::uint32_t i = 0; i < c.count; ++i) c.ax[i] += c.id[i] % 2 ? 1e8f : -1e8f;
  });
  const double span = 0.1 / 30;  // a tenth of a frame
  s.advance_to(span);
  EXPECT_LE(s.steps(), std::uint64_t(std::ceil(span / s.min_dt())) + 1);
  EXPECT_LE(s.max_speed(), 1.0001f * s.speed_cap());
  EXPECT_EQ(sph2d::count_escaped_or_invalid(s), 0u);
}

TEST_P(BothSolvers, ViscosityIsLiveAndDampsMotion) {
  auto energy_after = [this](float nu) {
    Solver s(dam_break(0.1f, 20, GetParam()));
    s.advance_to(0.1);
    s.physics().viscosity = nu;  // the viscosity command changes it mid-run
    s.advance_to(0.4);
    return sph2d::kinetic_energy(s);
  };
  const double low = energy_after(1e-6f), high = energy_after(0.05f);
  EXPECT_LT(high, 0.7 * low);
}

TEST_P(BothSolvers, ExternalForceHookPushesFluid) {
  sph2d::SceneDesc scene = tank(0.2f, 0.05f, 0.005f, GetParam());
  scene.physics.gravity = {0, 0};
  Solver s(scene);
  s.add_external_force([](const sph2d::ForceContext& c) {
    for (std::uint32_t i = 0; i < c.count; ++i) c.ax[i] += 2.0f;  // 2 m/s² to the right
  });
  s.advance_to(0.05);
  double mean_vx = 0;
  for (float v : s.vx()) mean_vx += v;
  mean_vx /= s.count();
  EXPECT_GT(mean_vx, 0.05);  // ≈ a t = 0.1 m/s less wall effects
}

TEST(Solver, StripesColourByHeight) {
  sph2d::SceneDesc scene = tank(0.2f, 0.1f, 0.005f);
  scene.stripes = {true, 0.02f, {{255, 0, 0, 255}, {0, 0, 255, 255}}};
  Solver s(scene);
  for (std::uint32_t i = 0; i < s.count(); ++i) {
    const int band = int(s.y()[i] / 0.02f) % 2;
    EXPECT_EQ(s.rgba()[i], scene.stripes.colors[band].packed());
  }
}

TEST(Solver, InviscidTankConservesEnergy) {
  // Without viscosity or wall friction the scheme is conservative: kinetic + potential +
  // internal (Tait) energy stays constant while the freshly placed lattice compresses and
  // rings. Walls must do no work (a non-conservative boundary term fails this by far).
  sph2d::SceneDesc scene = tank(0.2f, 0.1f, 0.005f);
  scene.physics.viscosity = 0;
  scene.physics.artificial_viscosity = 0;
  scene.physics.wall_friction = 0;
  Solver s(scene);
  auto energy = [&] {
    const double m = s.particle_mass(), rho0 = 1000.0;
    const double b = rho0 * double(s.sound_speed()) * s.sound_speed() / 7.0;
    double e = sph2d::kinetic_energy(s);
    for (std::uint32_t i = 0; i < s.count(); ++i) {
      e += m * 9.81 * s.y()[i];
      const double r = s.density()[i] / rho0;
      if (r > 1) e += m * b / rho0 * (std::pow(r, 6) / 6 + 1 / r - 7.0 / 6);
    }
    return e;
  };
  (void)s.step(1e-9);
  const double e0 = energy();
  double kinetic_peak = 0;
  for (double t = 0.05; t <= 0.5; t += 0.05) {
    s.advance_to(t);
    kinetic_peak = std::max(kinetic_peak, sph2d::kinetic_energy(s));
    EXPECT_NEAR(energy(), e0, 1e-3 * e0) << "t = " << t;
  }
  EXPECT_GT(kinetic_peak, 1e-4 * e0);  // something really moved
}

// ---------------------------------------------------------------------------------------------
// IISPH (the default solver): the gates, measured.

TEST(Iisph, DamBreakKeepsItsVolumeAndSpeedBound) {
  // Confined fluid neither compresses nor expands: the interior particles' mean density stays
  // within ±0.5% of ρ0 at every sample, and no particle is faster than 1.5 √(2g·2a).
  const float a = 0.25f;
  Solver s(dam_break(a, 40, PressureSolver::kIisph));
  const float scale = std::sqrt(2.0f * 9.81f / a), bound = 1.5f * std::sqrt(2 * 9.81f * 2 * a);
  float lo = 1, hi = -1, fastest = 0, compressed = 0;
  for (int f = 1; f <= 30; ++f) {
    s.advance_to(f * (3.0 / scale) / 30);
    const sph2d::InteriorDensity d = sph2d::interior_density(s);
    ASSERT_GT(d.count, s.count() / 4);
    lo = std::min(lo, d.mean), hi = std::max(hi, d.mean);
    fastest = std::max(fastest, s.max_speed());
    compressed = std::max(compressed, sph2d::compression(s).largest);
  }
  EXPECT_GE(lo, -0.005f);
  EXPECT_LE(hi, 0.005f);
  EXPECT_LE(fastest, bound);
  EXPECT_LE(compressed, 0.02f);  // the measured largest is in docs/performance.md
  EXPECT_EQ(sph2d::count_escaped_or_invalid(s), 0u);
}

TEST(Iisph, MemoryPerParticleWithTheNeighbourTable) {
  Solver s(dam_break(0.1f, 30, PressureSolver::kIisph));
  for (int k = 0; k < 50; ++k) (void)s.step(1.0);
  EXPECT_LE(s.bytes_per_particle(), 256u);  // the bound, neighbour table included
  EXPECT_GT(s.bytes_per_particle(), 100u);  // and it is counted
}

TEST(Iisph, AddedParticlesJoinTheFluid) {
  sph2d::SceneDesc scene = tank(0.2f, 0.05f, 0.005f, PressureSolver::kIisph);
  Solver s(scene);
  const std::uint32_t n = s.count();
  std::vector<sph2d::Vec2> row;
  for (int k = 0; k < 10; ++k) row.push_back({0.05f + k * 0.005f, 0.065f});
  row.push_back({-1.0f, 0.1f});   // outside the container: skipped
  row.push_back({0.1f, 0.5f});    // outside too
  EXPECT_EQ(s.add_particles(row, {0.0f, -1.0f}, 0xff0000ffu, n + 8), 8u);  // capped
  ASSERT_EQ(s.count(), n + 8);
  std::set<std::uint32_t> ids(s.id().begin(), s.id().end());
  EXPECT_EQ(ids.size(), n + 8);
  EXPECT_EQ(*ids.rbegin(), n + 7);
  s.advance_to(0.3);
  EXPECT_EQ(sph2d::count_escaped_or_invalid(s), 0u);
  for (std::uint32_t i = 0; i < s.count(); ++i) {
    if (s.id()[i] >= n) {
      EXPECT_LT(s.y()[i], 0.07f) << "the drop fell into the tank";
    }
  }
}

