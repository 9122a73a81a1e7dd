// Visual tooltips: the offscreen pictures and the two modes' previews (tip_preview.hpp).
#include "tip_preview.hpp"

#include <epoxy/gl.h>
#include <imgui.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

#include "core/atomic_file.hpp"
#include "core/json_reader.hpp"
#include "render/gl_program.hpp"
#include "render/orbit_camera.hpp"

namespace flowsculpt::studio {

namespace {
/// Simulated time each UI frame adds to an open preview [s]: two sketch steps (a stroke and
/// its drift in a couple of seconds) or one liquid tick (the 2D solver's substeps are dearer).
constexpr double kSketchSecondsPerFrame = 2.0 / 60.0;
constexpr double kLiquidSecondsPerFrame = 1.0 / 60.0;

/// "20 m/s^2", "off": a preview value as the panel shows it.
std::string caption(const core::ParamInfo& p, float v) {
  if (p.kind == core::ParamKind::kToggle) return v != 0.0f ? "on" : "off";
  char text[64];
  std::snprintf(text, sizeof text, core::slider_format(p).c_str(), double(v));
  return text;
}

/// What makes a run: the row, its two values and every value of the table the run starts from.
template <class Row, class Value>
std::string run_key(std::string_view name, PreviewPair pair, std::span<const Row> rows, Value value) {
  std::string key(name);
  key += ' ' + core::json::fmt(pair.low) + ' ' + core::json::fmt(pair.high);
  for (const Row& r : rows) key += ' ' + core::json::fmt(value(r));
  return key;
}
}  // namespace

// ---- the pictures ---------------------------------------------------------------------------

TipPictures::TipPictures() {
  if (const char* path = std::getenv("FLOWSCULPT_STUDIO_TIP_REPORT")) report_path_ = path;
}

TipPictures::~TipPictures() {
  if (fbo_[0]) glDeleteFramebuffers(2, fbo_.data());
  if (tex_[0]) glDeleteTextures(2, tex_.data());
}

bool TipPictures::changed(const std::string& key) {
  const int frame = ImGui::GetFrameCount();
  const bool again = key != key_ || last_frame_ < frame - 1;
  key_ = key, last_frame_ = frame;
  return again;
}

bool TipPictures::ready(const std::function<core::Status()>& init_renderer) {
  if (tried_) {
    if (!error_.empty()) ImGui::TextDisabled("no preview: %s", error_.c_str());
    return error_.empty();
  }
  tried_ = true;
  GLint texture = 0, draw = 0, read = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &texture);
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  glGenTextures(2, tex_.data());
  glGenFramebuffers(2, fbo_.data());
  for (std::size_t k = 0; k < 2; ++k)
    if (!render::attach_color_texture(fbo_[k], tex_[k], kTipW, kTipH, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE,
                                      GL_LINEAR))
      error_ = "the preview's framebuffer is incomplete";
  glBindTexture(GL_TEXTURE_2D, GLuint(texture));
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(draw));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(read));
  if (error_.empty())
    if (auto st = init_renderer(); !st) error_ = st.error().message;
  return ready(init_renderer);
}

void TipPictures::render(int k, const std::function<void(int w, int h)>& draw) {
  GLint draw_fb = 0, read_fb = 0, viewport[4] = {};
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fb);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fb);
  glGetIntegerv(GL_VIEWPORT, viewport);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_[std::size_t(k)]);
  draw(kTipW, kTipH);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(draw_fb));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(read_fb));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
}

void TipPictures::show(int n, const std::array<std::string, 2>& captions, const std::string& name,
                       double seconds) {
  // As big on screen as the menus are (their content scale: the 13 px font's multiple).
  const float s = ImGui::GetFontSize() / 13.0f;
  const ImVec2 size(float(kTipW) * s, float(kTipH) * s);
  ImGui::BeginGroup();
  for (int k = 0; k < n; ++k) {
    if (k) ImGui::SameLine();
    ImGui::BeginGroup();
    // The texture's first row is the frame's bottom: flipped.
    ImGui::Image(reinterpret_cast<ImTextureID>(std::intptr_t(tex_[std::size_t(k)])), size, ImVec2(0, 1), ImVec2(1, 0));
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    rects_[std::size_t(4 * k)] = lo.x, rects_[std::size_t(4 * k + 1)] = lo.y;
    rects_[std::size_t(4 * k + 2)] = hi.x, rects_[std::size_t(4 * k + 3)] = hi.y;
    ImGui::TextDisabled("%s", captions[std::size_t(k)].c_str());
    ImGui::EndGroup();
  }
  ImGui::EndGroup();
  if (!report_path_.empty()) report(n, name, seconds);
}

void TipPictures::report(int n, const std::string& name, double seconds) {
  const ImVec2 f = ImGui::GetIO().DisplayFramebufferScale;
  const ImVec2 wlo = ImGui::GetWindowPos(), wsize = ImGui::GetWindowSize();
  std::string line = name + ' ' + std::to_string(n);
  char num[32];
  auto add = [&](float v, float scale) {
    std::snprintf(num, sizeof num, " %.0f", double(v * scale));
    line += num;
  };
  for (int k = 0; k < 4 * n; ++k) add(rects_[std::size_t(k)], k % 2 ? f.y : f.x);
  line += " tip";
  add(wlo.x, f.x), add(wlo.y, f.y), add(wlo.x + wsize.x, f.x), add(wlo.y + wsize.y, f.y);
  std::snprintf(num, sizeof num, " t %.3f\n", seconds);
  line += num;
  if (auto st = core::write_file_atomic(report_path_, std::span<const char>(line.data(), line.size())); !st)
    std::fprintf(stderr, "flowsculpt-studio: FLOWSCULPT_STUDIO_TIP_REPORT: %s\n", st.error().message.c_str());
}

// ---- Sketch ---------------------------------------------------------------------------------

void SketchTipPreview::setting(const sketch3d::FloatParam& p, const sketch3d::Preset& settings,
                               const render::BillboardStyle& style) {
  const PreviewPair pair = preview_values(p, p.get(settings));
  const std::string key = run_key(p.name, pair, sketch3d::float_params(),
                                  [&](const sketch3d::FloatParam& r) { return r.get(settings); }) +
                          ' ' + std::to_string(settings.brush.color.packed()) + ' ' +
                          std::to_string(settings.brush.modulations.size());
  if (pictures_.changed(key)) {
    const float values[2] = {pair.low, pair.high};
    for (int k = 0; k < 2; ++k) {
      sketch3d::Preset at = settings;
      p.set(at, values[k]);
      auto run = SketchTipRun::create(std::move(at), p.name);
      runs_[std::size_t(k)] = run ? std::move(run).value() : nullptr;
      captions_[std::size_t(k)] = run ? caption(p, values[k]) : run.error().message;
    }
  }
  draw(2, style, std::string(p.name));
}

std::string SketchTipPreview::preset(const std::string& name, const sketch3d::PresetLoader& loader,
                                     const render::BillboardStyle& style) {
  if (pictures_.changed("preset:" + name)) {
    runs_[1] = nullptr;
    runs_[0] = nullptr;
    if (auto loaded = loader(name); !loaded) {
      preset_text_ = loaded.error().message;
    } else if (auto run = SketchTipRun::create(loaded.value(), ""); !run) {
      preset_text_ = run.error().message;
    } else {
      runs_[0] = std::move(run).value();
      preset_text_ = loaded.value().description;
    }
    captions_[0] = name;
  }
  draw(1, style, "preset:" + name);
  return preset_text_;
}

void SketchTipPreview::draw(int n, const render::BillboardStyle& style, const std::string& name) {
  if (!pictures_.ready([this] { return renderer_.init(); })) return;
  // The mode's look, on its plain background colour, without the floor (the volume is another).
  render::BillboardStyle look = style;
  look.backdrop = {};
  look.ground.on = false;
  const render::OrbitCamera camera = render::camera_for(SketchTipRun::camera());
  for (int k = 0; k < n; ++k) {
    SketchTipRun* run = runs_[std::size_t(k)].get();
    if (run) run->advance(kSketchSecondsPerFrame);
    pictures_.render(k, [&](int w, int h) {
      const core::ParticleView3D v = run ? run->view() : core::ParticleView3D{};
      (void)renderer_.draw(v, camera, look, w, h);
    });
  }
  pictures_.show(n, captions_, name, runs_[0] ? runs_[0]->elapsed() : 0.0);
}

// ---- Shape ----------------------------------------------------------------------------------

void LiquidTipPreview::setting(const sph2d::ShapeParam& p, const sph2d::ShapeParams& params,
                               const sph2d::Physics& physics) {
  const PreviewPair pair = preview_values(p, sph2d::param_value(p, params, physics));
  const std::string key = run_key(p.name, pair, sph2d::shape_params(), [&](const sph2d::ShapeParam& r) {
    return sph2d::param_value(r, params, physics);
  });
  if (pictures_.changed(key)) {
    const float values[2] = {pair.low, pair.high};
    for (int k = 0; k < 2; ++k) {
      sph2d::ShapeParams at = params;
      sph2d::Physics ph = physics;
      const core::Status set = sph2d::set_param(at, ph, std::string(p.name), values[k]);
      runs_[std::size_t(k)] = set ? LiquidTipRun::create(at, ph, p.name) : nullptr;
      captions_[std::size_t(k)] = set ? caption(p, values[k]) : set.error().message;
    }
  }
  if (!pictures_.ready([this] { return renderer_.init(); })) return;
  const core::View2D view = LiquidTipRun::view();
  for (int k = 0; k < 2; ++k) {
    LiquidTipRun* run = runs_[std::size_t(k)].get();
    if (run) run->advance(kLiquidSecondsPerFrame);
    pictures_.render(k, [&](int w, int h) {
      if (!run) return renderer_.draw({}, {}, view, w, h);
      const sph2d::Solver& s = run->engine().solver();
      renderer_.draw(s.view(), s.solids(), view, w, h);
      // The control stroke as the mode draws it: orange dots.
      const sph2d::ControlView c = run->engine().controls();
      cx_.assign(c.x.begin(), c.x.end()), cy_.assign(c.y.begin(), c.y.end());
      crgba_.assign(cx_.size(), core::Rgba8{240, 120, 0, 255}.packed());
      renderer_.draw_overlay({std::uint32_t(cx_.size()), cx_.data(), cy_.data(), crgba_.data()}, view, w, h, 3.0f);
    });
  }
  pictures_.show(2, captions_, std::string(p.name), runs_[0] ? runs_[0]->elapsed() : 0.0);
}

}  // namespace flowsculpt::studio
