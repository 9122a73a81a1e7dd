// The implicit viscosity solve (sph2d/viscosity.cpp; Weiler et al. 2018) against analytic
// answers, its cost where the explicit limit dt ≤ h²/8ν would bind, and its determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/parallel.hpp"
#include "io/scene_json.hpp"
#include "sph2d/analysis.hpp"
#include "sph2d/shape.hpp"
#include "sph2d/solver.hpp"

using namespace flowsculpt;
using sph2d::PressureSolver;
using sph2d::Solver;

namespace {

class EverySolver : public ::testing::TestWithParam<PressureSolver> {};

std::string solver_name(const ::testing::TestParamInfo<PressureSolver>& info) {
  return sph2d::solver_name(info.param);
}

constexpr float kPi = 3.14159265f;

/// A closed box [0, L]² full of liquid at rest, weightless, free-slip walls and no artificial
/// viscosity: the Taylor–Green vortex u = U sin(kx) cos(ky), v = −U cos(kx) sin(ky), k = π/L,
/// is an exact solution of the Navier–Stokes equations there (no flow through the walls, no
/// shear stress on them) whose velocity decays as exp(−2νk²t) (Taylor & Green 1937).
/// h = 1.5 dx: at h = dx the operator's lattice sums are anisotropic (docs/performance.md,
/// "Soak": this mode decays 1.3× too fast there, an axis-aligned shear wave 0.66× too slow).
struct VortexBox {
  float length = 0.5f, dx = 0.01f, nu = 0.1f, u = 0.3f;
  float k() const { return kPi / length; }
  sph2d::SceneDesc scene(PressureSolver solver) const {
    sph2d::SceneDesc s;
    s.name = "taylor-green";
    s.container = {{0, 0}, {length, length}};
    s.spacing = dx;
    s.blocks.push_back({{{0, 0}, {length, length}}});
    s.physics.solver = solver;
    s.physics.gravity = {0, 0};
    s.physics.viscosity = nu;
    s.physics.artificial_viscosity = 0;
    s.physics.wall_friction = 0;
    return s;
  }
  /// The pressure solves run to 0.01% (not 0.1-0.3%): at their defaults the rounding of one
  /// run against another moves a 9-step decay by 2-3% (DFSPH's stopping decisions differ).
  static sph2d::SolverOptions options(sph2d::ViscosityMode mode) {
    sph2d::SolverOptions o;
    o.smoothing_ratio = 1.5f;
    o.viscosity = mode;
    o.dfsph_density_tolerance = o.dfsph_peak_density_tolerance = 1e-4f;
    o.dfsph_divergence_tolerance = 1e-4f;
    o.iisph_density_tolerance = o.iisph_peak_tolerance = 1e-4f;
    return o;
  }
  sph2d::Vec2 mode(sph2d::Vec2 p, float a) const {
    return {a * std::sin(k() * p.x) * std::cos(k() * p.y),
            -a * std::cos(k() * p.x) * std::sin(k() * p.y)};
  }
  /// The explicit limit h²/8ν [s].
  double explicit_limit() const { return 0.125 * (1.5 * dx) * (1.5 * dx) / nu; }
  /// The vortex's amplitude in the particles' velocities: least squares over the particles at
  /// least L/5 from every wall (where the walls' kernel truncation has not diffused in yet),
  /// the mode evaluated where the particles are now.
  double amplitude(const Solver& s) const {
    double num = 0, den = 0;
    for (std::uint32_t i = 0; i < s.count(); ++i) {
      const sph2d::Vec2 p{s.x()[i], s.y()[i]};
      if (std::min({p.x, p.y, length - p.x, length - p.y}) < 0.2f * length) continue;
      const sph2d::Vec2 m = mode(p, 1.0f);
      num += double(s.vx()[i]) * m.x + double(s.vy()[i]) * m.y;
      den += double(m.x) * m.x + double(m.y) * m.y;
    }
    return num / den;
  }
  /// Starts the vortex and steps `steps` times at dt; returns the amplitude's decay rate [1/s],
  /// the least-squares slope of −ln(amplitude) over the steps (the pressure solves' stopping
  /// decisions make single samples jitter by a percent or two).
  double decay_rate(Solver& s, double dt, int steps) const {
    s.set_velocities([&](sph2d::Vec2 p) { return mode(p, u); });
    EXPECT_NEAR(amplitude(s), u, 1e-3 * u);
    double st = 0, sl = 0, stt = 0, stl = 0;
    for (int n = 0; n <= steps; ++n) {
      if (n > 0) {
        EXPECT_EQ(s.step(dt), dt);
      }
      const double t = s.time(), l = -std::log(amplitude(s) / u);
      st += t, sl += l, stt += t * t, stl += t * l;
    }
    const double m = steps + 1;
    return (m * stl - st * sl) / (m * stt - st * st);
  }
};

}  // namespace

INSTANTIATE_TEST_SUITE_P(Viscosity, EverySolver,
                         ::testing::Values(PressureSolver::kWcsph, PressureSolver::kDfsph,
                                           PressureSolver::kIisph),
                         solver_name);

TEST(Viscosity, TaylorGreenVortexDecaysAtTheViscousRate) {
  // ν = 0.1 m²/s, U = 0.3 m/s, 50 × 50 particles: the explicit limit h²/8ν is 0.28 ms, the
  // flow's CFL step 0.5 dx/U = 17 ms (59×). The implicit solve steps at 10× the explicit
  // limit, 9 steps (to 82% of the start); backward Euler at 2νk²dt = 0.022 slows the decay by
  // 1.1%. The incompressible solvers: the vortex is their exact solution (WCSPH's p ≥ 0 gives
  // it 8% less decay with either viscosity mode; it is compared with its explicit run below).
  const VortexBox box;
  for (PressureSolver solver : {PressureSolver::kDfsph, PressureSolver::kIisph}) {
    SCOPED_TRACE(sph2d::solver_name(solver));
    Solver s(box.scene(solver), VortexBox::options(sph2d::ViscosityMode::kAuto));
    ASSERT_TRUE(s.viscosity_is_implicit());
    const double rate = box.decay_rate(s, 10 * box.explicit_limit(), 9);
    EXPECT_EQ(s.iterations().viscous_steps, 9u);  // every step ran the solve
    const double expected = 2.0 * box.nu * box.k() * box.k();
    EXPECT_NEAR(rate, expected, 0.03 * expected);
    EXPECT_EQ(sph2d::count_escaped_or_invalid(s), 0u);
  }
}

TEST_P(EverySolver, ImplicitAgreesWithExplicitAtTheExplicitStep) {
  // The same vortex stepped at an eighth of the explicit limit in both modes (360 steps, half
  // the time of the test above), where both are accurate (at the limit itself the explicit
  // step flips the particle-scale noise every step; at a quarter of it the stiff wall-friction
  // rows still part backward and forward Euler by 0.6%): the implicit solve applies the
  // explicit passes' operator, wall friction included (no-slip walls here).
  VortexBox box;
  auto rate = [&](sph2d::ViscosityMode mode) {
    sph2d::SceneDesc scene = box.scene(GetParam());
    scene.physics.wall_friction = 1;
    Solver s(scene, VortexBox::options(mode));
    const double r = box.decay_rate(s, 0.125 * box.explicit_limit(), 360);
    EXPECT_EQ(s.iterations().viscous_steps, mode == sph2d::ViscosityMode::kImplicit ? 360u : 0u);
    return r;
  };
  const double implicit = rate(sph2d::ViscosityMode::kImplicit);
  const double explicit_ = rate(sph2d::ViscosityMode::kExplicit);
  // Measured: WCSPH 0.15%, IISPH 0.06%. DFSPH's one-sided solves make this decay depend on
  // rounding: its explicit run with neighbour lists and with grid scans part by 1.2%, its
  // implicit runs by 4.6% (a missing wall term would part them by 50%).
  const double tolerance = GetParam() == PressureSolver::kDfsph ? 0.05 : 0.01;
  EXPECT_NEAR(implicit, explicit_, tolerance * explicit_);
}

TEST_P(EverySolver, BitIdenticalForOneAndTwoThreads) {
  // The solve's passes sum each particle's neighbours in one order and the blocks' partial
  // sums in block order: the state after 40 steps does not depend on the thread count.
  auto run = [&](int threads) {
    core::set_thread_count(threads);
    sph2d::SceneDesc scene = sph2d::martin_moyce_scene(0.1f, 20);
    scene.physics.solver = GetParam();
    scene.physics.viscosity = 0.5f;
    Solver s(scene);
    for (int k = 0; k < 40; ++k) (void)s.step(1.0);
    core::set_thread_count(0);
    EXPECT_EQ(s.iterations().viscous_steps, 40u);
    EXPECT_GT(s.iterations().viscosity, 40u);  // the solve iterated
    return s.state_hash();
  };
  const auto one = run(1);
  EXPECT_EQ(run(2), one);
}

TEST_P(EverySolver, ACopyContinuesBitIdentically) {
  // The warm start (the last solve's velocity change) is part of the copied state.
  sph2d::SceneDesc scene = sph2d::martin_moyce_scene(0.1f, 20);
  scene.physics.solver = GetParam();
  scene.physics.viscosity = 0.5f;
  Solver a(scene);
  for (int k = 0; k < 20; ++k) (void)a.step(1.0);
  Solver b = a;
  for (int k = 0; k < 20; ++k) (void)a.step(1.0), (void)b.step(1.0);
  EXPECT_EQ(a.state_hash(), b.state_hash());
}

TEST(Viscosity, HeartAtTheViscosityLimitTakesAboutTheStepsOfWater) {
  // The soak's liquid (scenes/heart.json at 4,000 particles), dropped under gravity for 0.2 s
  // at ν = 1e-4 and at the parameter's limit ν = 1 m²/s, with the scene's DFSPH and the
  // default IISPH. Explicitly, ν = 1 would take dt ≤ h²/8ν = 2.8 µs: 72,000 steps.
  // Implicitly it takes the flow's steps (measured: 110 in both cases, 11-22 CG iterations per
  // step at ν = 1; WCSPH's steps are acoustic whatever ν is).
  auto steps_at = [&](PressureSolver solver, float nu) {
    auto scene = io::load_scene(std::string(FLOWSCULPT_SOURCE_DIR) + "/scenes/heart.json");
    EXPECT_TRUE(scene.ok());
    if (!scene.ok()) return std::uint64_t(0);
    sph2d::SceneDesc desc = scene.value().scene;
    desc.spacing *= std::sqrt(20000.0f / 4000.0f);
    desc.physics.solver = solver;
    sph2d::ShapeEngine e(desc);
    for (const auto& [name, value] : {std::pair{"viscosity", nu}, std::pair{"gravity_y", -9.81f}}) {
      core::Command c;
      c.kind = core::CommandKind::kSetParam;
      c.name = name;
      c.value = value;
      EXPECT_TRUE(e.apply(c).ok());
    }
    e.advance_to(0.2);
    EXPECT_EQ(sph2d::count_escaped_or_invalid(e.solver()), 0u);
    if (nu == 1.0f) {
      EXPECT_EQ(e.solver().iterations().viscous_steps, e.solver().steps());
    }
    return e.solver().steps();
  };
  for (PressureSolver solver : {PressureSolver::kDfsph, PressureSolver::kIisph}) {
    SCOPED_TRACE(sph2d::solver_name(solver));
    const std::uint64_t water = steps_at(solver, 1e-4f), honey = steps_at(solver, 1.0f);
    EXPECT_GT(water, 20u);  // the drop really flowed
    EXPECT_LE(honey, 2 * water) << "water " << water << ", ν = 1: " << honey;
  }
}
