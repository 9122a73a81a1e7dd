// `flowsculpt bench`: the Martin & Moyce dam break at several resolutions, the heart demo, and
// the 3D sketch particle update. Measures, never tests.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "io/command_stream.hpp"
#include "io/data_dir.hpp"
#include "io/scene_json.hpp"
#include "session/commands.hpp"
#include "session/player.hpp"
#include "sketch3d/engine.hpp"
#include "sph2d/analysis.hpp"
#include "sph2d/shape_metrics.hpp"
#include "sph2d/shape.hpp"
#include "sph2d/solver.hpp"

namespace flowsculpt::cli {

namespace {

using Clock = std::chrono::steady_clock;

constexpr float kColumn = 0.25f;  // column width a [m]; height 2a; tank 5a x 3a

sph2d::SceneDesc dam_break(int particles, sph2d::PressureSolver solver) {
  const int per_a = std::max(4, int(std::lround(std::sqrt(particles / 2.0))));
  sph2d::SceneDesc scene = sph2d::martin_moyce_scene(kColumn, per_a);
  scene.physics.solver = solver;
  return scene;
}

using sph2d::solver_name;

struct Run {
  sph2d::PressureSolver solver = sph2d::PressureSolver::kWcsph;
  std::uint32_t particles = 0;
  std::uint64_t steps = 0;
  double wall = 0;       // stepping only [s]
  double simulated = 0;  // [s]
  std::size_t bytes_per_particle = 0;
  sph2d::FrontError front;
  sph2d::PhaseTimes phases;
  sph2d::SolverIterations iterations;
  // Sampled with the front (outside the timing): the largest compression of any particle, the
  // range of the interior particles' mean density error, the fastest particle over the
  // issue's bound 1.5 √(2g·2a).
  float compression = 0, interior_lo = 0, interior_hi = 0, speed_ratio = 0;
  double psteps_per_s() const { return double(steps) * particles / wall; }
};

/// Runs the dam break to T = t_end_T (T = t √(2g/a)), measuring the front at 100 instants.
Run run_dam_break(int particles, sph2d::PressureSolver solver, float t_end_T,
                  sph2d::SolverOptions opt, bool measure_front) {
  sph2d::Solver s(dam_break(particles, solver), opt);
  const float scale = std::sqrt(2.0f * 9.81f / kColumn);
  std::vector<float> T, Z;
  Run r;
  r.solver = solver;
  r.particles = s.count();
  const int samples = 100;
  for (int k = 1; k <= samples; ++k) {
    const double t = k * (t_end_T / scale) / samples;
    const auto t0 = Clock::now();
    s.advance_to(t);
    r.wall += std::chrono::duration<double>(Clock::now() - t0).count();
    if (measure_front) {
      T.push_back(float(t * scale));
      Z.push_back(sph2d::front_x(s) / kColumn);
      r.compression = std::max(r.compression, sph2d::compression(s).largest);
      const float interior = sph2d::interior_density(s).mean;
      r.interior_lo = k == 1 ? interior : std::min(r.interior_lo, interior);
      r.interior_hi = k == 1 ? interior : std::max(r.interior_hi, interior);
      r.speed_ratio = std::max(r.speed_ratio, s.max_speed() / (1.5f * std::sqrt(2 * 9.81f * 2 * kColumn)));
    }
  }
  r.steps = s.steps();
  r.simulated = s.time();
  r.bytes_per_particle = s.bytes_per_particle();
  r.phases = s.phase_times();
  r.iterations = s.iterations();
  if (measure_front) r.front = sph2d::martin_moyce_error(T, Z);
  return r;
}

void print_shape(const char* phase, const sph2d::ShapeMetrics& m) {
  std::printf("%9s %-22s inside %5.1f%%  IoU %.3f  outline mean/p95/max %.1f/%.1f/%.1f%%", "", phase,
              100 * m.inside, m.iou, 100 * m.outline_mean, 100 * m.outline_p95, 100 * m.outline_max);
  if (m.notch >= 0) std::printf("  notch %3.0f%%", 100 * m.notch);
  std::printf("  tip %.1f%%  disc IoU %.3f", 100 * m.tip_error, m.disc_iou);
  if (m.hole_empty >= 0) std::printf("  hole empty %.1f%%", 100 * m.hole_empty);
  std::printf("\n");
}

/// The heart demo (scenes/heart.json + a stream, seed 000 fig. 9) at n particles: simulated
/// seconds per wall second, and the shape as drawn per phase of fig. 9: the drawn shape formed
/// (just before the first scale command), the ball (where the scaling is narrowest) and the last
/// frame, against the stream's control strokes (even-odd). SI units: 1 m canvas, water density,
/// the scene's solver, gravity as the scene has it (none: the canvas is seen from above).
int run_heart_bench(const std::vector<int>& sizes, const std::string& solver,
                    const std::string& stream_arg, bool reference) {
  auto dir = io::shipped("scenes");  // the shipped heart
  auto scene = dir ? io::load_scene(dir.value() + "/heart.json") : core::Result<io::SceneFile>(dir.error());
  const std::string stream = stream_arg.empty() && dir ? dir.value() + "/heart.jsonl" : stream_arg;
  if (!scene) {
    std::fprintf(stderr, "flowsculpt bench: %s\n", scene.error().message.c_str());
    return 1;
  }
  auto cmds = io::load_command_stream(stream);
  if (!cmds) {
    std::fprintf(stderr, "flowsculpt bench: %s\n", cmds.error().message.c_str());
    return 1;
  }
  // --solver picks the pressure solver; none (or "scene") keeps the scene's own.
  if (!solver.empty() && solver != "scene" &&
      !sph2d::solver_from_name(solver, scene.value().scene.physics.solver)) {
    std::fprintf(stderr, "flowsculpt bench: --solver: \"%s\" is not %s or scene\n",
                 solver.c_str(), sph2d::kSolverNames);
    return 2;
  }
  const std::vector<std::vector<core::Vec2>> target_shape =
      session::strokes(cmds.value(), core::CommandTarget::kControl);
  if (target_shape.empty()) {
    std::fprintf(stderr, "flowsculpt bench: %s: no control stroke drawn (nothing to measure)\n",
                 stream.c_str());
    return 1;
  }
  double t_shape = -1;  // the drawn shape has formed: just before the first scale command
  for (const core::Command& c : cmds.value())
    if (c.kind == core::CommandKind::kScale && c.on) {
      t_shape = c.t;
      break;
    }
  std::printf("flowsculpt bench: heart scene, stream %s, %.1f s simulated, %s\n", stream.c_str(),
              scene.value().duration, solver_name(scene.value().scene.physics.solver));
  std::printf("threads: %d of %d cores\n\n", core::thread_count(), omp_get_num_procs());
  std::printf("%9s %7s %9s %14s %12s %17s %14s\n", "particles", "steps", "wall [s]",
              "sim-s/wall-s", "Mpart-step/s", "compr. max/mean", "area over run");
  const float base_n = 20000.0f;  // the shipped scene's particle count
  const bool dfsph = scene.value().scene.physics.solver == sph2d::PressureSolver::kDfsph;
  // One run at n particles; prints its rows and returns its wall time [s].
  auto run = [&](int n, const sph2d::SolverOptions& options) {
    sph2d::SceneDesc desc = scene.value().scene;
    desc.spacing *= std::sqrt(base_n / float(n));
    sph2d::ShapeEngine e(desc, options);
    session::Player p(e, cmds.value(), stream);
    // Compression (ρ − ρ0)/ρ0 and the shape sampled every 0.25 s of simulated time (outside
    // the timing): the largest compression of any particle and the mean over the particles.
    const sph2d::Solver& s = e.solver();
    // The liquid as drawn (sph2d/shape_metrics.hpp): the render's pixel and splat radius.
    const core::View2D& view = scene.value().view;
    const float pixel = view.width / float(view.pixels_w);
    const float splat = 0.5f * view.splat_scale * s.spacing();
    const sph2d::Raster target =
        sph2d::outline_raster(target_shape, sph2d::liquid_raster(s, pixel, splat));
    auto measure = [&] { return sph2d::shape_metrics(sph2d::liquid_raster(s, pixel, splat), target); };
    const float area0 = measure().area;
    double wall = 0.0, compr_max = 0.0, compr_mean = 0.0;
    float area_lo = 1, area_hi = 1, narrowest = 2;
    sph2d::ShapeMetrics shaped, ball;
    int samples = 0;
    for (double t = 0.25; t < scene.value().duration + 0.25; t += 0.25) {
      const auto t0 = Clock::now();
      p.advance_to(std::min(t, double(scene.value().duration)));
      wall += std::chrono::duration<double>(Clock::now() - t0).count();
      const sph2d::Compression c = sph2d::compression(s);
      compr_max = std::max(compr_max, double(c.largest));
      compr_mean += c.mean;
      const sph2d::ShapeMetrics m = measure();
      area_lo = std::min(area_lo, m.area / area0), area_hi = std::max(area_hi, m.area / area0);
      if (t <= t_shape) shaped = m;
      if (e.scale() < narrowest) narrowest = e.scale(), ball = m;
      ++samples;
    }
    compr_mean /= std::max(samples, 1);
    std::printf("%9u %7llu %9.2f %14.3f %12.2f %8.2f%%/%.3f%% %6.3f..%.3f\n", s.count(),
                static_cast<unsigned long long>(s.steps()), wall, s.time() / wall,
                double(s.steps()) * s.count() / wall / 1e6, 100 * compr_max, 100 * compr_mean,
                area_lo, area_hi);
    if (t_shape > 0) print_shape("(a) shaped, pre-scale:", shaped);
    if (narrowest < 1) {
      char label[32];
      std::snprintf(label, sizeof label, "(c) ball, scale %.2f:", narrowest);
      print_shape(label, ball);
    }
    print_shape("(d) last frame:", measure());
    const sph2d::PhaseTimes& ph = s.phase_times();
    std::printf("%9s phases [s]: forces+control %.2f  pressure %.2f  density %.2f  sort %.2f"
                "  integrate %.2f\n",
                "", ph.forces, ph.pressure, ph.density, ph.sort, ph.integrate);
    if (s.steps() > 0 && (dfsph || s.scene().physics.solver == sph2d::PressureSolver::kIisph)) {
      std::printf("%9s pressure updates per step: density %.2f  divergence %.2f\n", "",
                  double(s.iterations().density) / double(s.steps()),
                  double(s.iterations().divergence) / double(s.steps()));
    }
    std::fflush(stdout);
    return wall;
  };
  double first_wall = 0.0;
  for (int n : sizes) {
    const double wall = run(n, {});
    if (n == sizes.front()) first_wall = wall;
  }
  if (reference && dfsph && !sizes.empty()) {
    // The same run with the grid scanned in every pressure pass instead of the neighbour
    // lists, in the same process: the ratio is the lists' speed-up.
    std::printf("\nreference: %d particles, pressure passes scanning the grid (no neighbour lists)\n",
                sizes.front());
    sph2d::SolverOptions scan;
    scan.dfsph_neighbour_lists = false;
    const double ref_wall = run(sizes.front(), scan);
    std::printf("neighbour lists: %.2fx the scanning run's speed\n", ref_wall / first_wall);
  }
  return 0;
}

/// What bench_update measured (the 3D sketch's full particle update).
struct BenchResult {
  std::size_t particles = 0;
  int steps = 0;
  int threads = 0;
  bool reference = false;
  double seconds = 0.0;             ///< wall time of the timed steps
  double updates_per_second = 0.0;  ///< particles × steps / seconds
  double bytes_per_particle = 0.0;  ///< particle arrays + per-particle scratch
  std::size_t grid_bytes = 0;       ///< interaction grid (depends on volume and cell size)
};


/// Runs `steps` steps of n particles (uniform in the default volume, one moving hand, one
/// blow, settling on) and times them: the full update — noise, grid, influences, damping,
/// integration, periodic reorder. `reference` selects step_reference().
BenchResult bench_update(std::size_t n, int steps, bool reference) {
  using namespace sketch3d;
  EngineParams params;
  params.settling = true;
  params.diffusion_time = 1000.0f;  // the path runs, nobody settles during the benchmark
  params.capacity = std::max<std::size_t>(n, 1);
  SketchEngine engine;
  if (!engine.set_params(params).ok()) std::abort();  // the defaults are valid
  // Particles uniform in the volume (core::SplitMix64: the same population on every machine).
  std::vector<ParticleInit> init(n);
  core::SplitMix64 rng(0x9e3779b97f4a7c15ull);
  const auto uniform = [&rng] { return rng.uniform(); };
  const core::Box3& v = params.volume;
  for (ParticleInit& q : init) {
    q.position = {v.lo.x + (v.hi.x - v.lo.x) * uniform(), v.lo.y + (v.hi.y - v.lo.y) * uniform(),
                  v.lo.z + (v.hi.z - v.lo.z) * uniform()};
    q.damping = 0.3f * uniform();
  }
  if (!engine.add(init).ok()) std::abort();  // capacity is n
  init = {};
  const float dt = 1.0f / 60.0f;
  const BlowCone blow{{0.0f, 1.6f, 2.0f}, {0.0f, 0.0f, -1.0f}, 1.5f, 0.5f};
  const auto run = [&](int k) {
    // A hand sweeping through the middle of the volume at 1 m/s.
    const float t = float(k) * dt;
    const HandSphere hand{{-1.0f + t, 1.5f, 0.0f}, {-1.0f + t - dt, 1.5f, 0.0f}, 0.3f, 1.0f};
    const Influences in{{&hand, 1}, {&blow, 1}};
    const core::Status s = reference ? engine.step_reference(dt, in) : engine.step(dt, in);
    if (!s.ok()) std::abort();  // valid parameters, finite influences
  };
  constexpr int kWarmup = 2;
  for (int k = 0; k < kWarmup; ++k) run(k);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) run(kWarmup + k);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  BenchResult r;
  r.particles = n;
  r.steps = steps;
  r.threads = reference ? 1 : omp_get_max_threads();
  r.reference = reference;
  r.seconds = seconds;
  r.updates_per_second = seconds > 0.0 ? double(n) * double(steps) / seconds : 0.0;
  r.bytes_per_particle = engine.bytes_per_particle();
  r.grid_bytes = engine.grid_bytes();
  return r;
}

/// The full particle update of seed 001 (noise + grid + influences + damping + integrate) at
/// each size, beside the plain scalar reference update in the same run: the ratio is the figure.
int run_sketch_bench(const std::vector<int>& sizes, bool reference) {
  std::printf("flowsculpt bench: 3D sketch particle update (seed 001 §3), one hand + one blow,\n"
              "settling on; threads: %d of %d cores\n\n",
              core::thread_count(), omp_get_num_procs());
  std::printf("%9s %6s %10s %14s %8s %14s %8s\n", "particles", "steps", "wall [s]",
              "Mupdates/s", "B/part", "reference M/s", "ratio");
  for (int n : sizes) {
    // About 2 s of stepping per size; the reference gets a tenth of the steps.
    const int steps = std::clamp(int(60e6 / n), 5, 600);
    const BenchResult fast = bench_update(std::size_t(n), steps, false);
    std::printf("%9zu %6d %10.3f %14.2f %8.1f", fast.particles, fast.steps, fast.seconds,
                fast.updates_per_second / 1e6, fast.bytes_per_particle);
    if (reference) {
      const BenchResult ref =
          bench_update(std::size_t(n), std::max(2, steps / 10), true);
      std::printf(" %14.2f %7.1fx", ref.updates_per_second / 1e6,
                  fast.updates_per_second / ref.updates_per_second);
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

/// --sizes, or the scenario's default sizes: particle counts in 100..16000000; false (with
/// the message said) for a bad one.
static bool bench_sizes(const BenchArgs& args, std::vector<int>& sizes) {
  const std::string list = !args.sizes.empty()          ? args.sizes
                           : args.scenario == "heart"  ? "20000,50000,100000"
                           : args.scenario == "sketch" ? "100000,1000000,4000000"
                           : args.scenario == "render3d" ? "1000000"
                           : args.scenario == "render" ? "20000"
                                                       : "5000,20000,100000";
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (end == item.c_str() || *end != '\0' || v < 100 || v > 16000000) {
      std::fprintf(stderr, "flowsculpt bench: --sizes: \"%s\" is not a particle count in 100..16000000\n",
                   item.c_str());
      return false;
    }
    sizes.push_back(int(v));
  }
  return true;
}

int run_bench(const BenchArgs& args) {
  std::vector<int> sizes;
  if (!bench_sizes(args, sizes)) return 2;
  if (args.scenario == "render3d") return run_render3d_bench(sizes, args.json);
  if (args.scenario == "sketch") {
    core::set_thread_count(args.threads);
    return run_sketch_bench(sizes, args.reference);
  }
  if (args.scenario == "render") {
    core::set_thread_count(args.threads);
    return run_render_bench(sizes);
  }
  if (args.scenario == "heart") {
    core::set_thread_count(args.threads);
    return run_heart_bench(sizes, args.solver, args.stream, args.reference);
  }
  std::vector<sph2d::PressureSolver> solvers;
  {
    std::stringstream ss(args.solver.empty() ? "iisph,dfsph" : args.solver);
    std::string item;
    while (std::getline(ss, item, ',')) {
      sph2d::PressureSolver s;
      if (!sph2d::solver_from_name(item, s)) {
        std::fprintf(stderr, "flowsculpt bench: --solver: \"%s\" is not %s\n", item.c_str(),
                     sph2d::kSolverNames);
        return 2;
      }
      solvers.push_back(s);
    }
  }
  core::set_thread_count(args.threads);
  const int threads = core::thread_count();
  std::printf("flowsculpt bench: 2D SPH dam break (Martin & Moyce), a = %.2f m, to T = 3\n",
              kColumn);
  std::printf("threads: %d of %d cores\n\n", threads, omp_get_num_procs());
  std::printf("%6s %9s %7s %9s %12s %12s %8s %9s %7s %9s %7s %15s %7s   %s\n", "solver",
              "particles", "steps", "wall [s]", "Mpart-step/s", "wall/sim-s", "B/part",
              "front RMS", "shift", "iter/step", "compr.", "interior rho", "v/vmax",
              "phases sort/neighbours+density/forces/pressure/integrate [s]");
  std::vector<Run> runs;
  for (int n : sizes) {
    for (sph2d::PressureSolver solver : solvers) {
      const Run r = run_dam_break(n, solver, 3.0f, {}, true);
      runs.push_back(r);
      const double iters =
          double(r.iterations.density + r.iterations.divergence) / double(std::max<std::uint64_t>(1, r.steps));
      std::printf("%6s %9u %7llu %9.2f %12.2f %12.2f %8zu %8.1f%% %7.2f %9.2f %6.2f%% "
                  "%+6.2f..%+.2f%% %7.2f   %.2f/%.2f/%.2f/%.2f/%.2f\n",
                  solver_name(solver), r.particles, static_cast<unsigned long long>(r.steps),
                  r.wall, r.psteps_per_s() / 1e6, r.wall / r.simulated, r.bytes_per_particle,
                  100 * r.front.rms_relative, r.front.shift, iters, 100 * r.compression,
                  100 * r.interior_lo, 100 * r.interior_hi, r.speed_ratio, r.phases.sort,
                  r.phases.density, r.phases.forces, r.phases.pressure, r.phases.integrate);
      std::fflush(stdout);
    }
  }

  std::string reference_json;
  if (args.reference && !sizes.empty()) {
    // Same process, same scene, first T = 0.5 of the run: the SIMD path against the scalar
    // reference path, and all threads against one.
    const int n = sizes.size() > 1 ? sizes[1] : sizes[0];
    const auto wc = sph2d::PressureSolver::kWcsph;
    const Run simd = run_dam_break(n, wc, 0.5f, {}, false);
    const Run scalar = run_dam_break(n, wc, 0.5f, {sph2d::KernelPath::kScalar}, false);
    core::set_thread_count(1);
    const Run one = run_dam_break(n, wc, 0.5f, {}, false);
    core::set_thread_count(args.threads);
    const double simd_ratio = simd.psteps_per_s() / scalar.psteps_per_s();
    const double thread_ratio = simd.psteps_per_s() / one.psteps_per_s();
    std::printf("\nreference runs (WCSPH) at %u particles, T in [0, 0.5]:\n", simd.particles);
    std::printf("  SIMD path / scalar path   = %.2fx  (%.2f vs %.2f Mpart-step/s)\n", simd_ratio,
                simd.psteps_per_s() / 1e6, scalar.psteps_per_s() / 1e6);
    std::printf("  %d threads / 1 thread      = %.2fx  (%.2f vs %.2f Mpart-step/s)\n", threads,
                thread_ratio, simd.psteps_per_s() / 1e6, one.psteps_per_s() / 1e6);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  ",\n  \"reference\": {\"particles\": %u, \"simd_over_scalar\": %.3f, "
                  "\"threads_over_one\": %.3f}",
                  simd.particles, simd_ratio, thread_ratio);
    reference_json = buf;
  }

  if (!args.json.empty()) {
    std::ofstream out(args.json);
    if (!out) {
      std::fprintf(stderr, "flowsculpt bench: %s: cannot open for writing\n", args.json.c_str());
      return 1;
    }
    out << "{\n  \"threads\": " << threads << ",\n  \"runs\": [";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const Run& r = runs[k];
      out << (k ? ",\n" : "\n") << "    {\"solver\": \"" << solver_name(r.solver)
          << "\", \"particles\": " << r.particles
          << ", \"steps\": " << r.steps << ", \"wall_s\": " << r.wall
          << ", \"particle_steps_per_s\": " << r.psteps_per_s()
          << ", \"wall_per_sim_s\": " << r.wall / r.simulated
          << ", \"bytes_per_particle\": " << r.bytes_per_particle
          << ", \"pressure_iterations\": " << r.iterations.density + r.iterations.divergence
          << ", \"front_rms\": " << r.front.rms_relative << ", \"front_shift\": " << r.front.shift
          << "}";
    }
    out << "\n  ]" << reference_json << "\n}\n";
  }
  return 0;
}

}  // namespace flowsculpt::cli

