// `flowsculpt render scenes/sketch-*.json`: a 3D sketch of seed 001 played from its Command
// stream and drawn as billboards ([seed001 §4.7]: additive glow; or paint, or lit) around an
// orbit camera, to PNG and/or MP4.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "commands.hpp"
#include "frame_sink.hpp"
#include "core/parallel.hpp"
#include "io/command_stream.hpp"
#include "io/data_dir.hpp"
#include "io/png.hpp"
#include "io/point_export.hpp"
#include "io/preset_json.hpp"
#include "io/sketch_scene.hpp"
#include "progress.hpp"
#include "render/billboard_renderer.hpp"
#include "render/gl_context_egl.hpp"
#include "session/param_set.hpp"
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
  // The scene's project (presets/ beside its scenes/ folder), then the shipped presets.
  const fs::path near = fs::path(scene_path).parent_path().parent_path() / "presets";
  std::vector<std::string> dirs{near.string()};
  if (auto presets = io::shipped("presets")) dirs.push_back(presets.value());
  return io::preset_loader(dirs);
}

int run_render_sketch(const RenderArgs& args, int width, int height) {
  auto loaded = io::load_sketch_scene(args.scene);
  if (!loaded) return fail(loaded.error().message);
  // --set: checked before anything is written (session/param_set.hpp).
  auto sets = session::parse_param_sets(args.sets);
  if (!sets) return fail(sets.error().message);
  auto set_commands = session::param_commands(sets.value(), session::Engine::kSketch);
  if (!set_commands) return fail(set_commands.error().message);
  io::SketchSceneFile file = std::move(loaded).value();
  // --style and --exposure (checked by the option parser) override the scene's.
  if (!args.style.empty()) (void)core::style_from_name(args.style, file.view.style);
  if (args.exposure > 0.0f) file.view.exposure = args.exposure;
  const core::View3D& view = file.view;
  if (width <= 0) width = view.pixels_w, height = view.pixels_h;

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

  auto created = io::create_sketch(file, preset_loader(args.scene));
  if (!created) return fail(args.scene + ": " + created.error().message);
  sketch3d::Sketch sketch = std::move(created).value();
  for (const core::Command& c : set_commands.value())
    if (auto st = sketch.apply(c); !st) return fail(st.error().message);
  session::Player player(sketch, std::move(commands), fs::path(stream_path).filename().string());

  const int fps = int(std::lround(view.fps));
  const int frames =
      args.frames > 0 ? args.frames : std::max(1, int(std::lround(file.duration * view.fps)));
  // --alpha: a transparent background (alpha 0); --background: a colour, a gradient or an
  // image for the scene's (as for 2D scenes).
  core::Rgba8 background = view.background;
  core::Backdrop backdrop = view.backdrop;
  std::shared_ptr<const io::Image> background_image = file.background_image;
  auto bg = background_override(args.alpha, args.background);
  if (!bg) return fail(bg.error().message);
  if (bg.value()) {
    background = bg.value()->color;
    backdrop = bg.value()->backdrop;
    background_image = bg.value()->image;
  }
  auto sink = FrameSink::open(args.out_dir, args.video, width, height, fps, args.alpha);
  if (!sink) return fail(sink.error().message);
  core::set_thread_count(args.threads);
  auto ctx = render::OffscreenContext::create(width, height);
  if (!ctx) return fail(ctx.error().message);
  render::BillboardRenderer renderer;
  if (auto st = init_renderer(renderer, background_image); !st) return fail(st.error().message);

  render::OrbitCamera camera = render::camera_for(view);
  render::BillboardStyle style = render::style_for(view, file.volume);

  std::size_t warned = 0;
  std::vector<std::uint8_t> rgba;
  Progress progress("rendering " + fs::path(args.scene).filename().string(), frames);
  for (int f = 0; f < frames; ++f) {
    const double t = double(f) / view.fps;
    player.advance_to(t);
    for (; warned < player.warnings().size(); ++warned)
      std::fprintf(stderr, "flowsculpt render: %s\n", player.warnings()[warned].c_str());
    camera.yaw = (view.yaw_deg + view.orbit_deg_per_s * float(t)) * kDeg;
    // [seed001 §4.6]: pause mode shows a dark gray background, a colour even over a gradient
    // or an image (a transparent one stays so).
    const bool paused_grey = sketch.engine().paused() && !args.alpha;
    style.background = paused_grey ? render::BillboardStyle::kBackgroundPaused : background;
    style.backdrop = paused_grey ? core::Backdrop{} : backdrop;
    ctx.value()->bind();
    if (auto st = renderer.draw(sketch.view(), camera, style, width, height); !st)
      return fail(st.error().message);
    const sketch3d::ToolState tools = sketch.tools();
    std::vector<render::ToolSphere> spheres;
    std::vector<render::ToolCone> cones;
    for (std::size_t i = 0; i < tools.hand.size(); ++i)
      if (tools.hand[i])
        spheres.push_back({tools.hand_at[i], tools.hand_radius, render::ToolSphere::kHandColor});
    if (tools.eraser)
      spheres.push_back({tools.eraser_at, tools.eraser_radius, render::ToolSphere::kEraserColor});
    if (tools.blow > 0.0f) {
      render::ToolCone cone;
      cone.apex = tools.blow_apex, cone.axis = tools.blow_axis, cone.height = tools.blow_range;
      cones.push_back(cone);
    }
    if (!spheres.empty() || !cones.empty()) renderer.draw_tools(spheres, cones, camera, width, height);
    ctx.value()->read_rgba(rgba);
    if (auto st = sink.value().add(f, rgba); !st) return fail(st.error().message);
    progress.update(f + 1);
  }
  progress.finish();
  if (auto st = sink.value().finish(); !st) return fail(st.error().message);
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
