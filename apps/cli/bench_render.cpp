// `flowsculpt bench --scenario render`, the 2D rows: the splat look ("stripes") against the
// water look (and dye) on one frame of the dam break at each size, 960x960. Measures, never
// tests; the lead times it on the project's machine (docs/performance.md).
#include "bench_render.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/parallel.hpp"
#include "io/data_dir.hpp"
#include "io/scene_json.hpp"
#include "render/look_renderer.hpp"
#include "sph2d/solver.hpp"

namespace flowsculpt::cli {

double time_frames(render::OffscreenContext& ctx, int warmup, int frames,
                   const std::function<void()>& draw, std::vector<std::uint8_t>& readback) {
  for (int k = 0; k < warmup; ++k) {
    ctx.bind();
    draw();
    ctx.read_rgba(readback);
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < frames; ++k) {
    ctx.bind();
    draw();
    ctx.read_rgba(readback);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return 1e3 * s / double(std::max(frames, 1));
}

void print_render_header() {
  std::printf("%-26s %9s %10s %7s %10s %8s\n", "renderer", "particles", "size", "frames",
              "ms/frame", "x base");
}

void print_render_row(const RenderRow& r) {
  char size[32];
  std::snprintf(size, sizeof size, "%dx%d", r.width, r.height);
  std::printf("%-26s %9zu %10s %7d %10.2f", r.what.c_str(), r.particles, size, r.frames,
              r.ms_per_frame);
  if (r.baseline_ms > 0) std::printf(" %7.2fx", r.ms_per_frame / r.baseline_ms);
  std::printf("\n");
  std::fflush(stdout);
}

namespace {

constexpr int kSize = 960;
constexpr int kWarmup = 3;
constexpr int kFrames = 30;
constexpr double kSplashTime = 0.6;  // [s]: the front has hit the far wall and splashes

/// The dam break of scenes/dambreak.json at about n particles: a body, a running front, a
/// splash and spray in one frame once advanced to kSplashTime.
core::Result<sph2d::SceneDesc> splash_scene(const io::SceneFile& file, int n) {
  sph2d::SceneDesc desc = file.scene;
  float area = 0;
  for (const sph2d::FluidBlock& b : desc.blocks) area += b.box.width() * b.box.height();
  desc.spacing = std::sqrt(area / float(n));
  if (auto st = sph2d::validate(desc); !st) return st.error();
  return desc;
}

}  // namespace

int run_render_bench(const std::vector<int>& sizes) {
  auto scene_path = io::shipped("scenes/dambreak.json");
  auto file = scene_path ? io::load_scene(scene_path.value()) : core::Result<io::SceneFile>(scene_path.error());
  if (!file) {
    std::fprintf(stderr, "flowsculpt bench: %s\n", file.error().message.c_str());
    return 1;
  }
  auto ctx = render::OffscreenContext::create(kSize, kSize);
  if (!ctx) {
    std::fprintf(stderr, "flowsculpt bench: %s\n", ctx.error().message.c_str());
    return 1;
  }
  render::LookRenderer2D renderer;
  if (auto st = renderer.init(); !st) {
    std::fprintf(stderr, "flowsculpt bench: %s\n", st.error().message.c_str());
    return 1;
  }
  std::printf("flowsculpt bench: renderers, offscreen on %s, %d simulation threads\n",
              ctx.value()->renderer_name().c_str(), core::thread_count());
  std::printf(
      "2D: the dam break (scenes/dambreak.json) at t = %.1f s, one frame drawn %d times "
      "after %d warm-up frames,\nread back each time (glFinish included)\n\n",
      kSplashTime, kFrames, kWarmup);
  print_render_header();
  std::vector<std::uint8_t> readback;
  for (int n : sizes) {
    auto desc = splash_scene(file.value(), n);
    if (!desc) {
      std::fprintf(stderr, "flowsculpt bench: %d particles: %s\n", n, desc.error().message.c_str());
      return 1;
    }
    sph2d::Solver solver(desc.value());
    solver.advance_to(kSplashTime);
    core::View2D view = file.value().view;
    view.pixels_w = view.pixels_h = kSize;
    double splat_ms = 0;
    for (core::Look2D look : {core::Look2D::kStripes, core::Look2D::kWater, core::Look2D::kDye}) {
      view.look = look;
      core::Status drawn;
      const double ms = time_frames(
          *ctx.value(), kWarmup, kFrames,
          [&] { drawn = renderer.draw(solver.view(), solver.solids(), view, kSize, kSize); },
          readback);
      if (!drawn) {
        std::fprintf(stderr, "flowsculpt bench: %s\n", drawn.error().message.c_str());
        return 1;
      }
      if (look == core::Look2D::kStripes) splat_ms = ms;
      const std::string what = std::string("2D ") + std::string(core::look_name(look)) +
                               (look == core::Look2D::kStripes ? " (splats)" : "");
      print_render_row({what, solver.count(), kSize, kSize, kFrames, ms,
                        look == core::Look2D::kStripes ? 0.0 : splat_ms});
    }
  }
  // The 3D rows go here: bench_render3d.cpp's rows (billboards additive vs lit at 1M
  // particles), printed with print_render_row into the same table.
  return 0;
}

}  // namespace flowsculpt::cli
