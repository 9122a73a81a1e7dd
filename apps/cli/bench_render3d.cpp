// `flowsculpt bench --scenario render3d`: the 3D sketch renderer (docs/rendering.md, "3D
// styles") at 960 x 960 on the offscreen context: milliseconds per frame for each style and
// depth cue, each frame drawn, finished and read back as a batch render does. Measures, never
// tests. run_render3d_bench() is the one entry point (the lead's `--scenario render` may call
// it beside the 2D renderer's).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/frame_view.hpp"
#include "core/random.hpp"
#include "core/view.hpp"
#include "render/billboard_renderer.hpp"
#include "render/gl_context_egl.hpp"

namespace flowsculpt::cli {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kFramePx = 960;
constexpr int kWarmupFrames = 2;
constexpr int kTimedFrames = 10;

/// A sketch-like cloud of n particles: strokes (tubes 3 cm thick along random smooth paths) in
/// the volume of scenes/sketch-swirl.json, each stroke one colour; seeded, so every run draws
/// the same frame.
struct Cloud {
  std::vector<float> x, y, z;
  std::vector<std::uint32_t> rgba;
  std::vector<std::uint8_t> flags;
  explicit Cloud(std::size_t n) {
    core::SplitMix64 rng(42);
    constexpr std::size_t kPerStroke = 20000;
    float px = 0, py = 1.1f, pz = 0, dx = 1, dy = 0, dz = 0;
    core::Rgba8 color{};
    for (std::size_t i = 0; i < n; ++i) {
      if (i % kPerStroke == 0) {  // a new stroke: a new start, direction and colour
        px = rng.uniform(-0.8f, 0.8f), py = rng.uniform(0.4f, 1.8f), pz = rng.uniform(-0.8f, 0.8f);
        color = {std::uint8_t(rng.below(256)), std::uint8_t(rng.below(256)),
                 std::uint8_t(rng.below(256)), 255};
      }
      // Turn a little and step 1.5 m per stroke.
      dx += rng.uniform(-0.02f, 0.02f), dy += rng.uniform(-0.02f, 0.02f),
          dz += rng.uniform(-0.02f, 0.02f);
      const float len = std::max(1e-3f, std::sqrt(dx * dx + dy * dy + dz * dz));
      dx /= len, dy /= len, dz /= len;
      px = std::clamp(px + dx * 1.5f / kPerStroke, -1.4f, 1.4f);
      py = std::clamp(py + dy * 1.5f / kPerStroke, 0.05f, 2.4f);
      pz = std::clamp(pz + dz * 1.5f / kPerStroke, -1.4f, 1.4f);
      x.push_back(px + rng.uniform(-0.015f, 0.015f));
      y.push_back(py + rng.uniform(-0.015f, 0.015f));
      z.push_back(pz + rng.uniform(-0.015f, 0.015f));
      rgba.push_back(color.packed());
      flags.push_back(1);
    }
  }
  core::ParticleView3D view() const {
    return {std::uint32_t(x.size()), x.data(), y.data(), z.data(), rgba.data(), flags.data(), 1};
  }
};

struct Config {
  const char* name;
  core::SketchStyle style;
  bool fog, floor;
};

constexpr Config kConfigs[] = {
    {"glow", core::SketchStyle::kGlow, false, false},
    {"paint", core::SketchStyle::kPaint, false, false},
    {"lit", core::SketchStyle::kLit, false, false},
    {"glow+fog", core::SketchStyle::kGlow, true, false},
    {"glow+floor", core::SketchStyle::kGlow, false, true},
    {"lit+fog+floor", core::SketchStyle::kLit, true, true},
};

struct Timing {
  double mean_ms = 0, median_ms = 0;
};

Timing time_config(render::OffscreenContext& ctx, render::BillboardRenderer& renderer,
                   const core::ParticleView3D& particles, const Config& c,
                   std::vector<std::uint8_t>& rgba) {
  // The swirl scene's camera and look.
  core::View3D view;
  view.target = {0.0f, 1.1f, 0.0f}, view.yaw_deg = 20.0f, view.pitch_deg = 18.0f;
  view.distance = 3.0f, view.fov_deg = 45.0f, view.diameter = 0.012f, view.exposure = 0.35f;
  view.background = {30, 32, 38, 255};
  view.style = c.style;
  if (c.fog) view.fog.density = 0.6f;
  view.ground.on = c.floor;
  const core::Box3 volume{{-1.5f, 0.0f, -1.5f}, {1.5f, 2.5f, 1.5f}};
  const render::OrbitCamera camera = render::camera_for(view);
  const render::BillboardStyle style = render::style_for(view, volume);
  std::vector<double> ms;
  for (int f = 0; f < kWarmupFrames + kTimedFrames; ++f) {
    const auto t0 = Clock::now();
    ctx.bind();
    (void)renderer.draw(particles, camera, style, kFramePx, kFramePx);
    ctx.read_rgba(rgba);  // waits for the frame: draw, resolve and readback are all counted
    if (f >= kWarmupFrames)
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  Timing t;
  for (double v : ms) t.mean_ms += v / double(ms.size());
  std::sort(ms.begin(), ms.end());
  t.median_ms = ms[ms.size() / 2];
  return t;
}

}  // namespace

int run_render3d_bench(const std::vector<int>& sizes, const std::string& json_path) {
  auto ctx = render::OffscreenContext::create(kFramePx, kFramePx);
  if (!ctx) {
    std::fprintf(stderr, "flowsculpt bench: %s\n", ctx.error().message.c_str());
    return 1;
  }
  render::BillboardRenderer renderer;
  if (auto st = renderer.init(); !st) {
    std::fprintf(stderr, "flowsculpt bench: %s\n", st.error().message.c_str());
    return 1;
  }
  std::printf(
      "flowsculpt bench: 3D sketch renderer, %d x %d, %d timed frames after %d (draw + "
      "finish + readback) on %s\n\n",
      kFramePx, kFramePx, kTimedFrames, kWarmupFrames, ctx.value()->renderer_name().c_str());
  std::printf("%9s %-14s %10s %10s %9s\n", "particles", "look", "mean [ms]", "median", "/ glow");
  std::string json = "{\n  \"renderer\": \"" + ctx.value()->renderer_name() + "\",\n  \"runs\": [";
  std::vector<std::uint8_t> rgba;
  bool first = true;
  for (const int n : sizes) {
    const Cloud cloud{std::size_t(n)};
    double glow_ms = 0;
    for (const Config& c : kConfigs) {
      const Timing t = time_config(*ctx.value(), renderer, cloud.view(), c, rgba);
      if (c.style == core::SketchStyle::kGlow && !c.fog && !c.floor) glow_ms = t.median_ms;
      std::printf("%9d %-14s %10.2f %10.2f %8.2fx\n", n, c.name, t.mean_ms, t.median_ms,
                  t.median_ms / glow_ms);
      std::fflush(stdout);
      char line[256];
      std::snprintf(
          line, sizeof line,
          "%s\n    {\"particles\": %d, \"look\": \"%s\", \"mean_ms\": %.3f, \"median_ms\": "
          "%.3f, \"over_glow\": %.3f}",
          first ? "" : ",", n, c.name, t.mean_ms, t.median_ms, t.median_ms / glow_ms);
      json += line;
      first = false;
    }
  }
  json += "\n  ]\n}\n";
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!(out << json)) {
      std::fprintf(stderr, "flowsculpt bench: %s: cannot write\n", json_path.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace flowsculpt::cli
