#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <system_error>

#include "commands.hpp"
#include "frame_sink.hpp"
#include "core/json_reader.hpp"
#include "core/parallel.hpp"
#include "io/command_stream.hpp"
#include "io/data_dir.hpp"
#include "io/png.hpp"
#include "io/scene_json.hpp"
#include "io/sketch_scene.hpp"
#include "progress.hpp"
#include "render/gl_context_egl.hpp"
#include "render/look_renderer.hpp"
#include "session/param_set.hpp"
#include "session/player.hpp"
#include "sph2d/shape.hpp"

namespace flowsculpt::cli {

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "flowsculpt render: %s\n", message.c_str());
  return 1;
}

/// Parses "WxH" with both sides in [16, 8192].
bool parse_size(const std::string& text, int& w, int& h) {
  const auto x = text.find('x');
  if (x == std::string::npos) return false;
  const char* b = text.data();
  const char* e = b + text.size();
  auto r1 = std::from_chars(b, b + x, w);
  auto r2 = std::from_chars(b + x + 1, e, h);
  return r1.ec == std::errc{} && r1.ptr == b + x && r2.ec == std::errc{} && r2.ptr == e &&
         w >= 16 && w <= 8192 && h >= 16 && h <= 8192;
}

}  // namespace

int run_render(const RenderArgs& given) {
  // A bare name that is not here is a shipped scene / stream: `render heart.json` anywhere.
  RenderArgs args = given;
  args.scene = io::find_shipped(args.scene, "scenes");
  args.commands = io::find_shipped(args.commands, "scenes");
  {
    // A file whose top level has a "sketch" object is a 3D sketch scene (io/sketch_scene.hpp).
    std::ifstream in(args.scene, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in && io::is_sketch_scene_text(text)) {
      int w = 0, h = 0;
      if (!args.size.empty() && !parse_size(args.size, w, h))
        return fail("--size: expected WxH with each side in 16..8192 pixels, got \"" +
                    args.size + "\"");
      if (args.show_controls) return fail("--show-controls: a 2D shape-design option");
      if (!args.look.empty()) return fail("--look: a 2D scene option (stripes, dye or water)");
      return run_render_sketch(args, w, h);
    }
  }
  if (!args.obj.empty() || !args.ply.empty())
    return fail("--obj/--ply: point export is for 3D sketch scenes");
  // --set: checked before anything is written (session/param_set.hpp).
  auto sets = session::parse_param_sets(args.sets);
  if (!sets) return fail(sets.error().message);
  auto set_commands = session::param_commands(sets.value(), session::Engine::kShape);
  if (!set_commands) return fail(set_commands.error().message);
  if (!args.style.empty()) return fail("--style: a 3D sketch scene option");
  if (args.exposure > 0.0f) return fail("--exposure: a 3D sketch scene option");
  auto loaded = io::load_scene(args.scene);
  if (!loaded) return fail(loaded.error().message);
  io::SceneFile file = std::move(loaded).value();
  std::vector<core::Command> commands;
  if (!args.commands.empty()) {
    auto stream = io::load_command_stream(args.commands);
    if (!stream) return fail(stream.error().message);
    commands = std::move(stream).value();
  }
  core::View2D view = file.view;
  if (!args.size.empty() && !parse_size(args.size, view.pixels_w, view.pixels_h))
    return fail("--size: expected WxH with each side in 16..8192 pixels, got \"" + args.size + "\"");
  std::shared_ptr<const io::Image> background_image = file.background_image;
  auto bg = background_override(args.alpha, args.background);
  if (!bg) return fail(bg.error().message);
  if (bg.value()) {
    view.background = bg.value()->color;
    view.backdrop = bg.value()->backdrop;
    background_image = bg.value()->image;
  }
  if (!args.look.empty() && !core::look_from_name(args.look, view.look))
    return fail("--look: unknown look \"" + core::json::printable(args.look, 40) + "\" (expected " +
                core::kLook2DList + ")");
  const int fps = int(std::lround(view.fps));
  const int frames =
      args.frames > 0 ? args.frames : std::max(1, int(std::lround(file.duration * view.fps)));

  auto sink =
      FrameSink::open(args.out_dir, args.video, view.pixels_w, view.pixels_h, fps, args.alpha);
  if (!sink) return fail(sink.error().message);
  core::set_thread_count(args.threads);

  auto ctx = render::OffscreenContext::create(view.pixels_w, view.pixels_h);
  if (!ctx) return fail(ctx.error().message);
  render::LookRenderer2D renderer;
  if (auto st = init_renderer(renderer, background_image); !st) return fail(st.error().message);

  sph2d::ShapeEngine engine(file.scene, {}, file.shape);  // settles the scene when it asks
  for (const core::Command& c : set_commands.value())
    if (auto st = engine.apply(c); !st) return fail("--set " + c.name + ": " + st.error().message);
  session::Player player(engine, std::move(commands),
                         std::filesystem::path(args.commands).filename().string());
  const sph2d::Solver& solver = engine.solver();
  std::size_t warned = 0;
  bool look_warned = false;

  std::vector<std::uint8_t> rgba;
  std::vector<std::uint32_t> overlay_rgba;
  Progress progress("rendering " + std::filesystem::path(args.scene).filename().string(), frames);
  for (int f = 0; f < frames; ++f) {
    player.advance_to(double(f) / view.fps);
    for (; warned < player.warnings().size(); ++warned)
      std::fprintf(stderr, "flowsculpt render: %s\n", player.warnings()[warned].c_str());
    ctx.value()->bind();
    if (auto st = renderer.draw(solver.view(), solver.solids(), view, view.pixels_w,
                                view.pixels_h);
        !st && !look_warned) {
      std::fprintf(stderr, "flowsculpt render: %s (drawing splats instead)\n",
                   st.error().message.c_str());
      look_warned = true;
    }
    if (args.show_controls) {
      // Control particles as small dots: translucent white, brighter where still uncovered.
      const sph2d::ControlView cv = engine.controls();
      overlay_rgba.resize(cv.x.size());
      for (std::size_t k = 0; k < cv.x.size(); ++k) {
        const auto a = std::uint8_t(90 + 165 * std::clamp(cv.alpha[k], 0.0f, 1.0f));
        overlay_rgba[k] = core::Rgba8{a, a, a, a}.packed();  // premultiplied white
      }
      const core::ParticleView2D pts{std::uint32_t(cv.x.size()), cv.x.data(), cv.y.data(),
                                     overlay_rgba.data(), 0.0f};
      renderer.draw_overlay(pts, view, view.pixels_w, view.pixels_h,
                            std::max(3.0f, float(view.pixels_w) / 240.0f));
    }
    ctx.value()->read_rgba(rgba);
    if (auto st = sink.value().add(f, rgba); !st) return fail(st.error().message);
    progress.update(f + 1);
  }
  progress.finish();
  if (auto st = sink.value().finish(); !st) return fail(st.error().message);
  std::printf("rendered %d frames of %s (%u particles, %.3f s simulated, %llu steps) on %s\n",
              frames, args.scene.c_str(), solver.count(), solver.time(),
              static_cast<unsigned long long>(solver.steps()), ctx.value()->renderer_name().c_str());
  return 0;
}

}  // namespace flowsculpt::cli
