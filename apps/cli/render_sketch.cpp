// `flowsculpt render scenes/sketch-*.json`: a 3D sketch of seed 001 played from its Command
// stream and drawn as additive billboards ([seed001 §4.7]) around an orbit camera, to PNG and/or MP4.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/parallel.hpp"
#include "io/command_stream.hpp"
#include "io/png.hpp"
#include "io/point_export.hpp"
#include "io/preset_json.hpp"
#include "io/sketch_scene.hpp"
#include "io/video.hpp"
#include "progress.hpp"
#include "render/billboard_renderer.hpp"
#include "render/gl_context_egl.hpp"
#include "session/player.hpp"
#include "sketch3d/sketch.hpp"

namespace flowsculpt::cli {

namespace {

namespace fs = std::filesystem;

int fail(const std::string& message) {
  std::fprintf(stderr, "flowsculpt render: %s\n", message.c_str());
  return 1;
}

constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;

}  // namespace

sketch3d::PresetLoader preset_loader(const std::string& scene_path) {
  const fs::path near = fs::path(scene_path).parent_path().parent_path() / "presets";
  return [near](const std::string& name) -> core::Result<sketch3d::Preset> {
    for (const fs::path& dir : {near, fs::path(FLOWSCULPT_PRESETS_DIR)}) {
      const fs::path p = dir / (name + ".json");
      std::error_code ec;
      if (fs::exists(p, ec)) return io::load_preset(p.string());
    }
    return core::Error{"no preset \"" + name + "\" in " + near.string() + " or " +
                       FLOWSCULPT_PRESETS_DIR};
  };
}

int run_render_sketch(const RenderArgs& args, int width, int height) {
  auto loaded = io::load_sketch_scene(args.scene);
  if (!loaded) return fail(loaded.error().message);
  const io::SketchSceneFile file = std::move(loaded).value();
  const core::View3D& view = file.view;
  if (width <= 0) width = view.pixels_w, height = view.pixels_h;
  if (!args.video.empty() && (width % 2 || height % 2))
    return fail("--size: H.264 video needs an even width and height, got " +
                std::to_string(width) + "x" + std::to_string(height));

  // The stream: --commands, else the one the scene names (relative to the scene's folder).
  std::string stream_path = args.commands;
  if (stream_path.empty() && !file.commands.empty())
    stream_path = (fs::path(args.scene).parent_path() / file.commands).string();
  std::vector<core::Command> commands;
  if (!stream_path.empty()) {
    auto stream = io::load_command_stream(stream_path);
    if (!stream) return fail(stream.error().message);
    commands = std::move(stream).value();
  }

  const sketch3d::PresetLoader loader = preset_loader(args.scene);
  sketch3d::Preset preset;
  if (!file.preset.empty()) {
    auto p = loader(file.preset);
    if (!p) return fail(args.scene + ": preset: " + p.error().message);
    preset = std::move(p).value();
  }
  sketch3d::EngineParams engine;
  engine.volume = file.volume;
  engine.cell_size = file.cell_size;
  engine.capacity = file.capacity;
  auto created = sketch3d::Sketch::create(engine, preset, file.seed);
  if (!created) return fail(args.scene + ": " + created.error().message);
  sketch3d::Sketch sketch = std::move(created).value();
  sketch.set_preset_loader(loader);
  session::Player player(sketch, std::move(commands), fs::path(stream_path).filename().string());

  const int fps = int(std::lround(view.fps));
  const int frames =
      args.frames > 0 ? args.frames : std::max(1, int(std::lround(file.duration * view.fps)));
  if (!args.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(args.out_dir, ec);
    if (ec) return fail(args.out_dir + ": cannot create directory: " + ec.message());
  }
  core::set_thread_count(args.threads);
  auto ctx = render::OffscreenContext::create(width, height);
  if (!ctx) return fail(ctx.error().message);
  render::BillboardRenderer renderer;
  if (auto st = renderer.init(); !st) return fail(st.error().message);
  std::unique_ptr<io::Mp4Writer> video;
  if (!args.video.empty()) {
    auto v = io::Mp4Writer::open(args.video, width, height, fps);
    if (!v) return fail(v.error().message);
    video = std::move(v).value();
  }

  render::OrbitCamera camera;
  camera.target = view.target;
  camera.pitch = view.pitch_deg * kDeg;
  camera.distance = view.distance;
  camera.fov_y = view.fov_deg * kDeg;
  render::BillboardStyle style;
  style.diameter = view.diameter;
  style.exposure = view.exposure;
  style.compositing = view.paint ? render::Compositing::kPaint : render::Compositing::kAdditive;

  std::size_t warned = 0;
  std::vector<std::uint8_t> rgba;
  Progress progress("rendering " + fs::path(args.scene).filename().string(), frames);
  for (int f = 0; f < frames; ++f) {
    const double t = double(f) / view.fps;
    player.advance_to(t);
    for (; warned < player.warnings().size(); ++warned)
      std::fprintf(stderr, "flowsculpt render: %s\n", player.warnings()[warned].c_str());
    camera.yaw = (view.yaw_deg + view.orbit_deg_per_s * float(t)) * kDeg;
    // [seed001 §4.6]: pause mode shows a dark gray background.
    style.background = sketch.engine().paused() ? render::BillboardStyle::kBackgroundPaused
                                                : view.background;
    ctx.value()->bind();
    if (auto st = renderer.draw(sketch.view(), camera, style, width, height); !st)
      return fail(st.error().message);
    const sketch3d::ToolState tools = sketch.tools();
    std::vector<render::ToolSphere> spheres;
    std::vector<render::ToolCone> cones;
    if (tools.hand) spheres.push_back({tools.hand_at, tools.hand_radius, render::ToolSphere::kHandColor});
    if (tools.eraser)
      spheres.push_back({tools.eraser_at, tools.eraser_radius, render::ToolSphere::kEraserColor});
    if (tools.blow > 0.0f) {
      render::ToolCone cone;
      cone.apex = tools.blow_apex, cone.axis = tools.blow_axis, cone.height = tools.blow_range;
      cones.push_back(cone);
    }
    if (!spheres.empty() || !cones.empty()) renderer.draw_tools(spheres, cones, camera, width, height);
    ctx.value()->read_rgba(rgba);
    if (!args.out_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", f);
      if (auto st = io::write_png((fs::path(args.out_dir) / name).string(), width, height, rgba);
          !st)
        return fail(st.error().message);
    }
    if (video)
      if (auto st = video->add_frame(rgba); !st) return fail(st.error().message);
    progress.update(f + 1);
  }
  progress.finish();
  if (video)
    if (auto st = video->finish(); !st) return fail(st.error().message);
  // Export the sketch as it is at the last frame ([seed001 §4.6]; docs/export.md).
  if (!args.obj.empty())
    if (auto st = io::export_obj(args.obj, sketch.engine().particles()); !st)
      return fail(st.error().message);
  if (!args.ply.empty())
    if (auto st = io::export_ply(args.ply, sketch.engine().particles()); !st)
      return fail(st.error().message);
  std::printf("rendered %d frames of %s (%zu particles, %.3f s simulated) on %s\n", frames,
              args.scene.c_str(), sketch.engine().active_count(), sketch.time(),
              ctx.value()->renderer_name().c_str());
  return 0;
}

}  // namespace flowsculpt::cli
