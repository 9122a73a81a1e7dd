#include "render/billboard_renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <string>
#include <string_view>

#include "render/billboard_shaders.hpp"
#include "render/gl_program.hpp"

namespace flowsculpt::render {

// Packed colours are uploaded byte-wise as R, G, B, A.
static_assert(std::endian::native == std::endian::little, "packed RGBA assumes little endian");

namespace {

/// Bytes per particle in the vertex buffer: x, y, z (float), rgba (u32), flags (u8).
constexpr std::size_t kBytesPerParticle = 3 * sizeof(float) + sizeof(std::uint32_t) + 1;
/// Particles per draw call on a software rasterizer (see draw()).
constexpr std::size_t kSoftwareChunk = 2048;
/// Sphere overlay mesh resolution.
constexpr int kSphereSlices = 48;
constexpr int kSphereStacks = 24;
/// Cone overlay resolution: segments of the base circle, generator lines.
constexpr int kConeSegments = 64;
constexpr int kConeGenerators = 12;
/// Texture units of the composite pass: the summed buffer is on 0.
constexpr int kShadowUnit = 1;
constexpr int kDepthUnit = 2;
constexpr int kBackdropUnit = 3;
/// kLit's depth halo: radius [px] per pixel of frame height (9.6 px at 960), its limits [px]
/// (the upper one inside the guard band), how much it darkens at most.
constexpr float kHaloRadiusPerPx = 1.0f / 100.0f;
constexpr float kHaloMinPx = 2.0f, kHaloMaxPx = 24.0f;
constexpr float kHaloStrength = 0.6f;

bool style_is_valid(const BillboardStyle& s) {
  return std::isfinite(s.diameter) && s.diameter > 0.0f && std::isfinite(s.exposure) &&
         s.exposure > 0.0f && std::isfinite(s.pixel_filter_px) && std::isfinite(s.whitening) &&
         std::isfinite(s.fog.density) && s.fog.density >= 0.0f && std::isfinite(s.fog.start);
}

bool floor_is_valid(const BillboardStyle& s) {
  const core::Box2& a = s.floor_area;
  return s.ground.on && std::isfinite(s.floor_y) && a.width() > 0.0f && a.height() > 0.0f &&
         std::isfinite(a.width()) && std::isfinite(a.height()) && std::isfinite(s.ground.shadow) &&
         (!s.ground.grid || (std::isfinite(s.ground.spacing) && s.ground.spacing > 0.0f));
}

core::Vec3 normalized(core::Vec3 v) { return v * (1.0f / core::length(v)); }

/// The linear colour of an sRGB one.
std::array<float, 3> linear(core::Rgba8 c) {
  return {srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b)};
}

}  // namespace

/// What every particle pass of one frame sets (see PointUniforms).
struct BillboardRenderer::PointFrame {
  Mat4 view, proj;  ///< proj includes the guard band's shrink
  float radius = 0, px_per_m = 0, filter_px2 = 0;
  unsigned active_mask = 0xff;
  float fog_density = 0, fog_start_depth = 0;
  std::array<float, 3> fog_color{};
  std::size_t count = 0;
};

BillboardRenderer::~BillboardRenderer() { release(); }

void BillboardRenderer::release() {
  for (GLuint p : {particle_program_, lit_depth_program_, lit_program_, composite_program_,
                   overlay_program_}) {
    if (p != 0) glDeleteProgram(p);
  }
  for (GLuint v : {particle_vao_, empty_vao_, sphere_vao_, line_vao_}) {
    if (v != 0) glDeleteVertexArrays(1, &v);
  }
  for (GLuint b : {particle_vbo_, sphere_vbo_, sphere_ibo_, line_vbo_}) {
    if (b != 0) glDeleteBuffers(1, &b);
  }
  if (hdr_fbo_ != 0) glDeleteFramebuffers(1, &hdr_fbo_);
  if (hdr_tex_ != 0) glDeleteTextures(1, &hdr_tex_);
  if (hdr_depth_ != 0) glDeleteTextures(1, &hdr_depth_);
  if (backdrop_fbo_ != 0) glDeleteFramebuffers(1, &backdrop_fbo_);
  if (backdrop_tex_ != 0) glDeleteTextures(1, &backdrop_tex_);
  backdrop_fbo_ = backdrop_tex_ = 0;
  backdrop_width_ = backdrop_height_ = 0;
  image_mean_ = {};
  particle_program_ = lit_depth_program_ = lit_program_ = composite_program_ = 0;
  overlay_program_ = 0;
  particle_vao_ = empty_vao_ = sphere_vao_ = line_vao_ = 0;
  particle_vbo_ = sphere_vbo_ = sphere_ibo_ = line_vbo_ = 0;
  hdr_fbo_ = hdr_tex_ = hdr_depth_ = 0;
  hdr_width_ = hdr_height_ = 0;
  capacity_ = 0;
  sphere_index_count_ = 0;
  ready_ = false;
}

void BillboardRenderer::PointUniforms::locate(unsigned program) {
  const auto at = [program](const char* name) { return glGetUniformLocation(program, name); };
  view = at("u_view"), proj = at("u_proj"), radius = at("u_radius"), px_per_m = at("u_px_per_m");
  filter_px2 = at("u_filter_px2"), max_size_px = at("u_max_size_px");
  active_mask = at("u_active_mask"), fog = at("u_fog"), fog_color = at("u_fog_color");
  paint = at("u_paint"), layer = at("u_layer"), light = at("u_light");
}

core::Status BillboardRenderer::link_programs() {
  constexpr const char* kOwner = "billboard renderer";
  struct Spec {
    unsigned* program;
    std::string vs, fs;
    const char* name;
  };
  const Spec specs[] = {
      {&particle_program_, shaders::glow_paint_vs(), shaders::kGlowPaintFs, "particle"},
      {&lit_depth_program_, shaders::lit_depth_vs(), shaders::kLitDepthFs, "lit depth"},
      {&lit_program_, shaders::lit_vs(), shaders::kLitFs, "lit"},
      {&composite_program_, kFullScreenTriangleVs, shaders::composite_fs(), "composite"},
      {&overlay_program_, shaders::kOverlayVs, shaders::kOverlayFs, "overlay"},
  };
  for (const Spec& s : specs) {
    auto linked = link_program(s.vs.c_str(), s.fs.c_str(), kOwner, s.name);
    if (!linked.ok()) return linked.error();
    *s.program = linked.value();
  }
  glow_u_.locate(particle_program_);
  lit_depth_u_.locate(lit_depth_program_);
  lit_u_.locate(lit_program_);
  ground_u_.locate(composite_program_);
  const auto c = [this](const char* name) {
    return glGetUniformLocation(composite_program_, name);
  };
  c_u_hdr_ = c("u_hdr"), c_u_guard_ = c("u_guard"), c_u_background_ = c("u_background");
  c_u_exposure_ = c("u_exposure"), c_u_whitening_ = c("u_whitening"), c_u_mode_ = c("u_mode");
  c_u_lit_coverage_ = c("u_lit_coverage"), c_u_fog_ = c("u_fog"), c_u_depth_ = c("u_depth");
  c_u_clip_ = c("u_clip"), c_u_halo_ = c("u_halo");
  c_u_backdrop_on_ = c("u_backdrop_on"), c_u_backdrop_ = c("u_backdrop");
  const auto o = [this](const char* name) { return glGetUniformLocation(overlay_program_, name); };
  o_u_view_proj_ = o("u_view_proj"), o_u_xform_ = o("u_xform"), o_u_color_ = o("u_color");
  o_u_eye_ = o("u_eye"), o_u_shaded_ = o("u_shaded");
  return {};
}

core::Status BillboardRenderer::init() {
  release();
  if (auto st = link_programs(); !st.ok()) {
    release();
    return st;
  }
  if (auto st = shadow_.init(); !st.ok()) {
    release();
    return st;
  }
  if (auto st = background_.init(); !st.ok()) {
    release();
    return st;
  }
  std::array<GLfloat, 2> point_range{1.0f, 1.0f};
  glGetFloatv(GL_POINT_SIZE_RANGE, point_range.data());
  max_point_size_ = std::max(point_range[1], 1.0f);
  const auto* gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string_view name = gl_renderer != nullptr ? gl_renderer : "";
  software_rasterizer_ = name.find("llvmpipe") != std::string_view::npos ||
                         name.find("softpipe") != std::string_view::npos ||
                         name.find("SwiftShader") != std::string_view::npos;

  // Particles: one vertex each; the attribute layout is set in upload().
  glGenVertexArrays(1, &particle_vao_);
  glGenBuffers(1, &particle_vbo_);

  glGenVertexArrays(1, &empty_vao_);

  // Unit sphere, counter-clockwise seen from outside.
  std::vector<float> verts;
  std::vector<std::uint32_t> idx;
  constexpr float kPi = std::numbers::pi_v<float>;
  for (int st = 0; st <= kSphereStacks; ++st) {
    const float theta = kPi * float(st) / float(kSphereStacks);  // from +y down
    for (int sl = 0; sl <= kSphereSlices; ++sl) {
      const float phi = 2.0f * kPi * float(sl) / float(kSphereSlices);
      verts.insert(verts.end(), {std::sin(theta) * std::sin(phi), std::cos(theta),
                                 std::sin(theta) * std::cos(phi)});
    }
  }
  const auto row = std::uint32_t(kSphereSlices + 1);
  for (std::uint32_t st = 0; st < std::uint32_t(kSphereStacks); ++st) {
    for (std::uint32_t sl = 0; sl < std::uint32_t(kSphereSlices); ++sl) {
      const std::uint32_t a = st * row + sl, b = a + row, c = b + 1, d = a + 1;
      idx.insert(idx.end(), {a, b, c, a, c, d});
    }
  }
  sphere_index_count_ = int(idx.size());
  glGenVertexArrays(1, &sphere_vao_);
  glGenBuffers(1, &sphere_vbo_);
  glGenBuffers(1, &sphere_ibo_);
  glBindVertexArray(sphere_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, sphere_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(verts.size() * sizeof(float)), verts.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sphere_ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(std::uint32_t)), idx.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);

  glGenVertexArrays(1, &line_vao_);
  glGenBuffers(1, &line_vbo_);
  glBindVertexArray(line_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  if (auto st = end_buffer_setup("billboard renderer"); !st.ok()) {
    release();
    return st;
  }
  ready_ = true;
  return {};
}

core::Status BillboardRenderer::ensure_hdr_target(int width, int height) {
  if (hdr_fbo_ != 0 && width == hdr_width_ && height == hdr_height_) {
    return {};
  }
  while (glGetError() != GL_NO_ERROR) {
  }
  if (hdr_tex_ == 0) glGenTextures(1, &hdr_tex_);
  if (hdr_depth_ == 0) glGenTextures(1, &hdr_depth_);
  if (hdr_fbo_ == 0) glGenFramebuffers(1, &hdr_fbo_);
  // The summed light (its completeness is checked with the depth attached); the caller's read
  // binding stays.
  (void)attach_color_texture(hdr_fbo_, hdr_tex_, width, height, GL_RGBA16F, GL_RGBA, GL_HALF_FLOAT,
                             GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, hdr_depth_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, width, height, 0, GL_DEPTH_COMPONENT,
               GL_UNSIGNED_INT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_NONE);
  glBindTexture(GL_TEXTURE_2D, 0);
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, hdr_depth_, 0);
  const GLenum status = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
  const GLenum err = glGetError();
  if (status != GL_FRAMEBUFFER_COMPLETE || err != GL_NO_ERROR) {
    hdr_width_ = hdr_height_ = 0;
    glDeleteFramebuffers(1, &hdr_fbo_);
    glDeleteTextures(1, &hdr_tex_);
    glDeleteTextures(1, &hdr_depth_);
    hdr_fbo_ = hdr_tex_ = hdr_depth_ = 0;
    return core::Error{"billboard renderer: cannot allocate a " + std::to_string(width) + "x" +
                       std::to_string(height) + " RGBA16F buffer (status 0x" +
                       std::to_string(status) + ", GL error " + std::to_string(err) + ")"};
  }
  hdr_width_ = width;
  hdr_height_ = height;
  return {};
}

core::Status BillboardRenderer::set_background_image(int w, int h,
                                                     std::span<const std::uint8_t> rgba) {
  FS_ASSERT(ready_, "BillboardRenderer::set_background_image before a successful init()");
  image_mean_ = {};
  core::Status st = background_.set_image(w, h, rgba);
  if (!st.ok() || !background_.has_image()) return st;
  // Fixed-order integer sums: the same mean on every run.
  std::array<std::uint64_t, 4> sum{};
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    const std::uint64_t a = rgba[i + 3];
    for (std::size_t k = 0; k < 3; ++k) sum[k] += rgba[i + k] * a;
    sum[3] += a;
  }
  const double n = double(rgba.size() / 4);
  for (std::size_t k = 0; k < 3; ++k) image_mean_[k] = float(double(sum[k]) / (n * 255.0 * 255.0));
  image_mean_[3] = float(double(sum[3]) / (n * 255.0));
  return st;
}

core::Rgba8 BillboardRenderer::backdrop_mean(const BillboardStyle& style) const {
  const core::Rgba8 c = style.background;
  const auto byte = [](float v) { return std::uint8_t(std::lround(std::clamp(v, 0.0f, 255.0f))); };
  switch (style.backdrop.kind) {
    case core::Backdrop::Kind::kGradient: {
      const core::Rgba8 b = style.backdrop.bottom;
      return {byte(0.5f * float(c.r + b.r)), byte(0.5f * float(c.g + b.g)),
              byte(0.5f * float(c.b + b.b)), byte(0.5f * float(c.a + b.a))};
    }
    case core::Backdrop::Kind::kImage: {
      if (!background_.has_image()) break;
      const float under = (1.0f - image_mean_[3]) * float(c.a) / 255.0f;  // colour's share
      const float a = image_mean_[3] + under;
      if (!(a > 0.0f)) return {0, 0, 0, 0};
      const auto mix = [&](int k, std::uint8_t v) {
        return byte(255.0f * (image_mean_[std::size_t(k)] + under * float(v) / 255.0f) / a);
      };
      return {mix(0, c.r), mix(1, c.g), mix(2, c.b), byte(255.0f * a)};
    }
    case core::Backdrop::Kind::kColor:
      break;
  }
  return c;
}

// A gradient or image background into the frame-sized RGBA8 texture (premultiplied sRGB
// values, as BackgroundPass draws), which the composite reads as its background.
core::Status BillboardRenderer::draw_backdrop(const BillboardStyle& style, int width, int height) {
  if (backdrop_fbo_ == 0 || width != backdrop_width_ || height != backdrop_height_) {
    while (glGetError() != GL_NO_ERROR) {
    }
    if (backdrop_tex_ == 0) glGenTextures(1, &backdrop_tex_);
    if (backdrop_fbo_ == 0) glGenFramebuffers(1, &backdrop_fbo_);
    glBindTexture(GL_TEXTURE_2D, backdrop_tex_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, backdrop_fbo_);
    glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                           backdrop_tex_, 0);
    const GLenum status = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE || glGetError() != GL_NO_ERROR) {
      backdrop_width_ = backdrop_height_ = 0;
      return core::Error{"billboard renderer: cannot allocate a " + std::to_string(width) + "x" +
                         std::to_string(height) + " background buffer (the colour is shown)"};
    }
    backdrop_width_ = width, backdrop_height_ = height;
  }
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, backdrop_fbo_);
  background_.draw(style.background, style.backdrop, width, height);
  glDisable(GL_BLEND);
  return {};
}

void BillboardRenderer::upload(const core::ParticleView3D& p) {
  const std::size_t n = p.count;
  glBindVertexArray(particle_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, particle_vbo_);
  if (n > capacity_) {
    // Grow geometrically (rounded to 4096) so that a growing sketch re-lays out rarely.
    capacity_ = std::max(n, capacity_ + capacity_ / 2);
    capacity_ = (capacity_ + 4095) & ~std::size_t(4095);
    const std::size_t c = capacity_;
    glVertexAttribPointer(0, 1, GL_FLOAT, GL_FALSE, 0, gl_offset(0));
    glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 0, gl_offset(c * 4));
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, 0, gl_offset(c * 8));
    glVertexAttribPointer(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, 0, gl_offset(c * 12));
    glVertexAttribIPointer(4, 1, GL_UNSIGNED_BYTE, 0, gl_offset(c * 16));
    for (GLuint loc = 0; loc < 4; ++loc) {
      glEnableVertexAttribArray(loc);
    }
  }
  const std::size_t c = capacity_;
  // Orphan last frame's storage (the GPU may still read it) and fill the new one.
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(c * kBytesPerParticle), nullptr, GL_STREAM_DRAW);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(n * 4), p.x);
  glBufferSubData(GL_ARRAY_BUFFER, GLintptr(c * 4), GLsizeiptr(n * 4), p.y);
  glBufferSubData(GL_ARRAY_BUFFER, GLintptr(c * 8), GLsizeiptr(n * 4), p.z);
  glBufferSubData(GL_ARRAY_BUFFER, GLintptr(c * 12), GLsizeiptr(n * 4), p.rgba);
  if (p.flags != nullptr) {
    glBufferSubData(GL_ARRAY_BUFFER, GLintptr(c * 16), GLsizeiptr(n), p.flags);
    glEnableVertexAttribArray(4);
  } else {
    // No flags: every particle active, through a constant attribute.
    glDisableVertexAttribArray(4);
    glVertexAttribI4ui(4, 0xffu, 0u, 0u, 0u);
  }
}

void BillboardRenderer::set_point_uniforms(const PointUniforms& u, const PointFrame& f) const {
  glUniformMatrix4fv(u.view, 1, GL_FALSE, f.view.data());
  glUniformMatrix4fv(u.proj, 1, GL_FALSE, f.proj.data());
  glUniform1f(u.radius, f.radius);
  glUniform1f(u.px_per_m, f.px_per_m);
  glUniform1f(u.filter_px2, f.filter_px2);
  glUniform1f(u.max_size_px, max_point_size_);
  glUniform1ui(u.active_mask, f.active_mask);
  glUniform2f(u.fog, f.fog_density, f.fog_start_depth);
  glUniform3f(u.fog_color, f.fog_color[0], f.fog_color[1], f.fog_color[2]);
}

// Into the summed buffer, which is bound and cleared (colour and depth).
void BillboardRenderer::draw_particles(const PointFrame& f, const BillboardStyle& style) {
  const std::size_t chunk = software_rasterizer_ ? kSoftwareChunk : 0;
  glBindVertexArray(particle_vao_);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_ONE, GL_ONE);
  if (style.look != core::SketchStyle::kLit) {
    glEnable(GL_BLEND);
    glUseProgram(particle_program_);
    set_point_uniforms(glow_u_, f);
    glUniform1i(glow_u_.paint, style.look == core::SketchStyle::kPaint ? 1 : 0);
    draw_points(f.count, chunk);
  } else {
    // 1. The nearest particle core of each pixel, pushed back by the blend layer.
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDisable(GL_BLEND);
    glUseProgram(lit_depth_program_);
    set_point_uniforms(lit_depth_u_, f);
    glUniform1f(lit_depth_u_.layer, kLitDepthLayer * style.diameter);
    draw_points(f.count, chunk);
    // 2. The shaded particles in front of that depth, summed.
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_BLEND);
    glUseProgram(lit_program_);
    set_point_uniforms(lit_u_, f);
    glUniform1f(lit_u_.light, style.exposure / 0.5f);
    draw_points(f.count, chunk);
    glDisable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
  }
  glDisable(GL_PROGRAM_POINT_SIZE);
  glDisable(GL_BLEND);
}

void BillboardRenderer::composite(const BillboardStyle& style, const OrbitCamera& camera,
                                  bool floor_on, bool backdrop_on, int fb_width, int fb_height) {
  const std::array<float, 3> bg = linear(style.background);
  glUseProgram(composite_program_);
  glActiveTexture(GL_TEXTURE0 + kBackdropUnit);
  glBindTexture(GL_TEXTURE_2D, backdrop_on ? backdrop_tex_ : 0);
  glActiveTexture(GL_TEXTURE0 + kDepthUnit);
  glBindTexture(GL_TEXTURE_2D, hdr_depth_);
  glActiveTexture(GL_TEXTURE0 + kShadowUnit);
  glBindTexture(GL_TEXTURE_2D, shadow_.texture());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, hdr_tex_);
  glUniform1i(c_u_hdr_, 0);
  glUniform1i(c_u_guard_, kGuardPx);
  glUniform4f(c_u_background_, bg[0], bg[1], bg[2], float(style.background.a) / 255.0f);
  glUniform1i(c_u_backdrop_on_, backdrop_on ? 1 : 0);
  glUniform1i(c_u_backdrop_, kBackdropUnit);
  const bool valid = style_is_valid(style);
  glUniform1f(c_u_exposure_, valid ? style.exposure : 1.0f);
  glUniform1f(c_u_whitening_, std::clamp(style.whitening, 0.0f, 1.0f));
  glUniform1i(c_u_mode_, int(style.look));
  glUniform1f(c_u_lit_coverage_, kLitCoverage);
  glUniform1i(c_u_depth_, kDepthUnit);
  glUniform2f(c_u_clip_, camera.near_clip, camera.far_clip);
  const float halo_px = std::clamp(kHaloRadiusPerPx * float(fb_height), kHaloMinPx, kHaloMaxPx);
  glUniform3f(c_u_halo_, 2.0f * kLitDepthLayer * style.diameter, halo_px, kHaloStrength);
  glUniform2f(c_u_fog_, valid ? style.fog.density : 0.0f, camera.distance + style.fog.start);
  const FloorParams floor{style.floor_y, style.floor_area, style.ground, style.diameter};
  ground_u_.set(floor_on, floor, camera, fb_width, fb_height, backdrop_mean(style), kShadowUnit);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  for (const int unit : {kBackdropUnit, kDepthUnit, kShadowUnit, 0}) {
    glActiveTexture(GLenum(GL_TEXTURE0 + unit));
    glBindTexture(GL_TEXTURE_2D, 0);
  }
}

core::Status BillboardRenderer::draw(const core::ParticleView3D& particles,
                                     const OrbitCamera& camera, const BillboardStyle& style,
                                     int fb_width, int fb_height) {
  FS_ASSERT(ready_, "BillboardRenderer::draw before a successful init()");
  FS_ASSERT(fb_width > 0 && fb_height > 0, "framebuffer size must be positive");
  GLint target = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);

  const bool valid = style_is_valid(style);
  const bool any = valid && particles.count > 0;
  const bool floor_on = valid && floor_is_valid(style) && floor_visible(camera, style.floor_y);
  const int gw = fb_width + 2 * kGuardPx, gh = fb_height + 2 * kGuardPx;
  core::Status st = ensure_hdr_target(gw, gh);
  if (any) {
    FS_ASSERT(particles.x != nullptr && particles.y != nullptr && particles.z != nullptr &&
                  particles.rgba != nullptr,
              "ParticleView3D with count > 0 needs x, y, z and rgba");
    upload(particles);
  }
  const unsigned mask = particles.flags != nullptr ? particles.active_mask : 0xffu;
  if (st.ok() && floor_on) {
    // The contact shadow, from the particles just uploaded (none: an empty map).
    glBindVertexArray(particle_vao_);
    const FloorParams floor{style.floor_y, style.floor_area, style.ground, style.diameter};
    shadow_.update(any ? particles.count : 0, mask, floor,
                   software_rasterizer_ ? kSoftwareChunk : 0);
  }

  // 1. The particles into the floating-point buffer, which has a guard band of kGuardPx
  // around the frame: points are clipped by their centre, so billboards whose centre lies
  // just outside the frame still reach into it instead of popping out.
  if (st.ok()) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, hdr_fbo_);
    glViewport(0, 0, gw, gh);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  if (st.ok() && any) {
    PointFrame f;
    f.view = camera.view();
    const Mat4 proj = camera.projection(float(fb_width) / float(fb_height));
    Mat4 guard;  // NDC of the frame → NDC of the larger guarded buffer
    guard.at(0, 0) = float(fb_width) / float(gw);
    guard.at(1, 1) = float(fb_height) / float(gh);
    f.proj = guard * proj;
    f.radius = 0.5f * style.diameter;
    f.px_per_m = proj.at(1, 1) * 0.5f * float(fb_height);
    const float filter = std::clamp(style.pixel_filter_px, kMinPixelFilterPx, kMaxPixelFilterPx);
    f.filter_px2 = filter * filter;
    f.active_mask = mask;
    f.fog_density = style.fog.density;
    f.fog_start_depth = camera.distance + style.fog.start;
    f.fog_color = linear(style.fog.has_color ? style.fog.color : backdrop_mean(style));
    f.count = particles.count;
    draw_particles(f, style);
  }

  // 2. Background, floor and the tone-mapped particles, into the caller's framebuffer; a
  // gradient or an image first into its own texture.
  const bool backdrop_wanted =
      style.backdrop.kind == core::Backdrop::Kind::kGradient ||
      (style.backdrop.kind == core::Backdrop::Kind::kImage && background_.has_image());
  core::Status backdrop_st;
  if (st.ok() && backdrop_wanted) backdrop_st = draw_backdrop(style, fb_width, fb_height);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(target));
  glViewport(0, 0, fb_width, fb_height);
  glDisable(GL_BLEND);
  if (st.ok()) {
    composite(style, camera, floor_on, backdrop_wanted && backdrop_st.ok(), fb_width, fb_height);
  } else {
    background_.draw(style.background, style.backdrop, fb_width, fb_height);
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
  return st.ok() ? backdrop_st : st;
}

void BillboardRenderer::draw_tools(std::span<const ToolSphere> spheres,
                                   std::span<const ToolCone> cones, const OrbitCamera& camera,
                                   int fb_width, int fb_height) {
  FS_ASSERT(ready_, "BillboardRenderer::draw_tools before a successful init()");
  FS_ASSERT(fb_width > 0 && fb_height > 0, "framebuffer size must be positive");
  if (spheres.empty() && cones.empty()) {
    return;
  }
  glViewport(0, 0, fb_width, fb_height);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied alpha
  const Mat4 vp = camera.view_projection(float(fb_width) / float(fb_height));
  const core::Vec3 eye = camera.eye();
  glUseProgram(overlay_program_);
  glUniformMatrix4fv(o_u_view_proj_, 1, GL_FALSE, vp.data());
  glUniform3f(o_u_eye_, eye.x, eye.y, eye.z);
  auto set_color = [&](core::Rgba8 c) {
    glUniform4f(o_u_color_, float(c.r) / 255.0f, float(c.g) / 255.0f, float(c.b) / 255.0f,
                float(c.a) / 255.0f);
  };

  // Spheres: only the half facing the eye (the inside when the eye is within the sphere), so
  // each pixel is blended once.
  glEnable(GL_CULL_FACE);
  glFrontFace(GL_CCW);
  glUniform1i(o_u_shaded_, 1);
  glBindVertexArray(sphere_vao_);
  for (const ToolSphere& s : spheres) {
    if (!(s.radius > 0.0f) || !std::isfinite(s.radius)) {
      continue;
    }
    const bool inside = core::length(eye - s.center) < s.radius;
    glCullFace(inside ? GL_FRONT : GL_BACK);
    glUniform4f(o_u_xform_, s.center.x, s.center.y, s.center.z, s.radius);
    glUniform1i(o_u_shaded_, s.look == ToolSphere::Look::kSolid ? 2 : 1);
    set_color(s.color);
    glDrawElements(GL_TRIANGLES, sphere_index_count_, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_CULL_FACE);

  // Cones: wireframe in world space.
  glUniform1i(o_u_shaded_, 0);
  glUniform4f(o_u_xform_, 0.0f, 0.0f, 0.0f, 1.0f);
  glBindVertexArray(line_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  for (const ToolCone& c : cones) {
    const float axis_len = core::length(c.axis);
    if (!(axis_len > 0.0f) || !(c.height > 0.0f) || !(c.half_angle > 0.0f) ||
        !(c.half_angle < 0.5f * std::numbers::pi_v<float>)) {
      continue;
    }
    const core::Vec3 a = c.axis * (1.0f / axis_len);
    // Any unit vector orthogonal to the axis, then the third of the frame.
    const core::Vec3 helper = std::abs(a.y) < 0.9f ? core::Vec3{0, 1, 0} : core::Vec3{1, 0, 0};
    const core::Vec3 u = normalized(core::cross(a, helper));
    const core::Vec3 v = core::cross(a, u);
    const core::Vec3 base = c.apex + a * c.height;
    const float r = c.height * std::tan(c.half_angle);
    auto rim = [&](int k, int n) {
      const float phi = 2.0f * std::numbers::pi_v<float> * float(k) / float(n);
      return base + u * (r * std::cos(phi)) + v * (r * std::sin(phi));
    };
    line_scratch_.clear();
    auto put = [&](core::Vec3 p) { line_scratch_.insert(line_scratch_.end(), {p.x, p.y, p.z}); };
    for (int k = 0; k < kConeSegments; ++k) {
      put(rim(k, kConeSegments));
      put(rim(k + 1, kConeSegments));
    }
    for (int k = 0; k < kConeGenerators; ++k) {
      put(c.apex);
      put(rim(k, kConeGenerators));
    }
    put(c.apex);
    put(base);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(line_scratch_.size() * sizeof(float)),
                 line_scratch_.data(), GL_STREAM_DRAW);
    set_color(c.color);
    glDrawArrays(GL_LINES, 0, GLsizei(line_scratch_.size() / 3));
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
  glDepthMask(GL_TRUE);
}

OrbitCamera camera_for(const core::View3D& view) {
  constexpr float kDeg = 3.14159265358979f / 180.0f;
  OrbitCamera camera;
  camera.target = view.target;
  camera.yaw = view.yaw_deg * kDeg;
  camera.pitch = view.pitch_deg * kDeg;
  camera.distance = view.distance;
  camera.fov_y = view.fov_deg * kDeg;
  return camera;
}

BillboardStyle style_for(const core::View3D& view, const core::Box3& volume) {
  BillboardStyle style;
  style.background = view.background;
  style.backdrop = view.backdrop;
  style.diameter = view.diameter;
  style.exposure = view.exposure;
  style.look = view.style;
  style.fog = view.fog;
  style.ground = view.ground;
  style.floor_y = volume.lo.y;
  style.floor_area = {{volume.lo.x, volume.lo.z}, {volume.hi.x, volume.hi.z}};
  return style;
}

}  // namespace flowsculpt::render
