#include "render/water_renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <tuple>
#include <utility>

#include "render/gl_program.hpp"
#include "render/water_shaders.hpp"

namespace flowsculpt::render {

namespace {

namespace glsl = water_glsl;
constexpr int kMipLevels = 7;  // the coarsest level averages 128 field texels
constexpr int kMaxTaps = 16;   // the blur's half-width [texels] (kBlurFs's weight array)
constexpr int kMaxPairs = 13;  // the blur's bilinear fetches per side (kBlurFs's arrays)
constexpr float kPi = 3.14159265358979f;
constexpr float kLightDir[3] = {-0.3f, 0.8f, 0.5f};  // from the upper left, toward the viewer

// Uniform setters by name: a few dozen look-ups a frame, no allocation.
void set1i(GLuint p, const char* name, int v) { glUniform1i(glGetUniformLocation(p, name), v); }
void set1f(GLuint p, const char* name, float v) { glUniform1f(glGetUniformLocation(p, name), v); }
void set2f(GLuint p, const char* name, float a, float b) {
  glUniform2f(glGetUniformLocation(p, name), a, b);
}
void set3f(GLuint p, const char* name, float a, float b, float c) {
  glUniform3f(glGetUniformLocation(p, name), a, b, c);
}

/// (Re)allocates `tex` as w x h of `internal` with clamped edges and the given filters.
void allocate(GLuint& tex, int w, int h, GLenum internal, GLenum format, GLenum type,
              GLenum min_filter, GLenum mag_filter) {
  if (tex == 0) glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal), w, h, 0, format, type, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GLint(min_filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GLint(mag_filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

/// Attaches the textures (up to 3; 0 ends the list) to `fbo` as colour attachments 0, 1, 2.
GLenum attach(GLuint& fbo, std::array<GLuint, 3> textures) {
  if (fbo == 0) glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
  const std::array<GLenum, 3> bufs{GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                   GL_COLOR_ATTACHMENT2};
  int n = 0;
  for (GLuint t : textures) {
    if (t == 0) break;
    glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, bufs[std::size_t(n)], GL_TEXTURE_2D, t, 0);
    ++n;
  }
  glDrawBuffers(n, bufs.data());
  return glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
}

void bind_texture(int unit, GLuint tex) {
  glActiveTexture(GLenum(GL_TEXTURE0 + unit));
  glBindTexture(GL_TEXTURE_2D, tex);
}

/// Sets the uniforms that kShadeGlsl declares.
void set_shading(GLuint p, const WaterStyle& s, int fb_w, int fb_h) {
  set1i(p, "u_scene", 0);
  set1i(p, "u_field", 1);
  set1i(p, "u_extra", 2);
  set2f(p, "u_screen", float(fb_w), float(fb_h));
  const float len = std::sqrt(kLightDir[0] * kLightDir[0] + kLightDir[1] * kLightDir[1] +
                              kLightDir[2] * kLightDir[2]);
  set3f(p, "u_light", kLightDir[0] / len, kLightDir[1] / len, kLightDir[2] / len);
  set1f(p, "u_absorption", s.absorption);
  set1f(p, "u_scatter", s.scatter);
  set1f(p, "u_specular", s.specular);
  set1f(p, "u_shininess", s.shininess);
  set3f(p, "u_env_top", 0.92f, 0.95f, 1.0f);
  set3f(p, "u_env_bottom", 0.06f, 0.07f, 0.09f);
  set3f(p, "u_foam_color", 0.93f, 0.95f, 0.97f);
  set1f(p, "u_rim_shade", s.rim_shade);
}

}  // namespace

WaterRenderer2D::~WaterRenderer2D() { release(); }

void WaterRenderer2D::release() {
  for (GLuint* p :
       {&field_program_, &solid_program_, &blur_program_, &composite_program_, &spray_program_}) {
    if (*p != 0) glDeleteProgram(*p);
    *p = 0;
  }
  for (GLuint* v : {&particle_vao_, &solid_vao_, &empty_vao_}) {
    if (*v != 0) glDeleteVertexArrays(1, v);
    *v = 0;
  }
  for (GLuint* b : {&corner_vbo_, &x_vbo_, &y_vbo_, &rgba_vbo_, &vx_vbo_, &vy_vbo_, &solid_vbo_}) {
    if (*b != 0) glDeleteBuffers(1, b);
    *b = 0;
  }
  for (GLuint* t : {&scene_tex_, &field_tex_, &extra_tex_, &tmp_field_tex_, &tmp_extra_tex_}) {
    if (*t != 0) glDeleteTextures(1, t);
    *t = 0;
  }
  for (GLuint* f : {&scene_fbo_, &field_fbo_, &tmp_fbo_}) {
    if (*f != 0) glDeleteFramebuffers(1, f);
    *f = 0;
  }
  fb_w_ = fb_h_ = field_w_ = field_h_ = 0;
  ready_ = false;
}

core::Status WaterRenderer2D::init() {
  release();
  const std::string composite_fs =
      std::string(glsl::kCompositeFsHead) + glsl::kShadeGlsl + glsl::kCompositeFsMain;
  const std::string particle_vs = std::string(kSplatInputs2D) + glsl::kParticleVsMain;
  const std::string spray_fs =
      std::string(glsl::kSprayFsHead) + glsl::kShadeGlsl + glsl::kSprayFsMain;
  struct Build {
    GLuint* out;
    const char* vs;
    const char* fs;
    const char* name;
  };
  const std::array<Build, 5> builds{{
      {&field_program_, particle_vs.c_str(), glsl::kFieldFs, "field"},
      {&solid_program_, glsl::kSolidVs, glsl::kSolidFs, "solids"},
      {&blur_program_, kFullScreenTriangleVs, glsl::kBlurFs, "smoothing"},
      {&composite_program_, kFullScreenTriangleVs, composite_fs.c_str(), "surface"},
      {&spray_program_, particle_vs.c_str(), spray_fs.c_str(), "spray"},
  }};
  for (const Build& b : builds) {
    auto prog = link_program(b.vs, b.fs, "water renderer", b.name);
    if (!prog.ok()) {
      release();
      return prog.error();
    }
    *b.out = prog.value();
  }

  glGenVertexArrays(1, &empty_vao_);
  glGenVertexArrays(1, &particle_vao_);
  glGenVertexArrays(1, &solid_vao_);
  for (GLuint* b : {&corner_vbo_, &x_vbo_, &y_vbo_, &rgba_vbo_, &vx_vbo_, &vy_vbo_, &solid_vbo_}) {
    glGenBuffers(1, b);
  }
  glBindVertexArray(solid_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, solid_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(SplatRenderer2D::FillVertex),
                        gl_offset(offsetof(SplatRenderer2D::FillVertex, x)));
  glBindVertexArray(particle_vao_);
  quad_corners_attribute(corner_vbo_);
  for (auto [loc, vbo] : {std::pair{1u, x_vbo_}, {2u, y_vbo_}, {4u, vx_vbo_}, {5u, vy_vbo_}}) {
    instance_attribute(loc, vbo, 1, GL_FLOAT);
  }
  instance_attribute(3, rgba_vbo_, 4, GL_UNSIGNED_BYTE);
  if (auto st = end_buffer_setup("water renderer"); !st.ok()) {
    release();
    return st;
  }
  ready_ = true;
  return {};
}

core::Status WaterRenderer2D::ensure_targets(int fb_w, int fb_h, int field_w, int field_h) {
  if (fb_w == fb_w_ && fb_h == fb_h_ && field_w == field_w_ && field_h == field_h_) return {};
  while (glGetError() != GL_NO_ERROR) {
  }
  fb_w_ = fb_h_ = field_w_ = field_h_ = 0;
  allocate(scene_tex_, fb_w, fb_h, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, GL_LINEAR, GL_LINEAR);
  // The smoothed field is sampled at coarser levels too (depth, colour blend): mipmapped.
  for (GLuint* tex : {&field_tex_, &extra_tex_}) {
    allocate(*tex, field_w, field_h, GL_RGBA16F, GL_RGBA, GL_HALF_FLOAT, GL_LINEAR_MIPMAP_LINEAR,
             GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, kMipLevels);
    glGenerateMipmap(GL_TEXTURE_2D);  // allocates the levels once
  }
  for (GLuint* tex : {&tmp_field_tex_, &tmp_extra_tex_}) {
    allocate(*tex, field_w, field_h, GL_RGBA16F, GL_RGBA, GL_HALF_FLOAT, GL_LINEAR, GL_LINEAR);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  const GLenum s1 = attach(scene_fbo_, {scene_tex_, 0, 0});
  const GLenum s2 = attach(field_fbo_, {field_tex_, extra_tex_, 0});
  const GLenum s3 = attach(tmp_fbo_, {tmp_field_tex_, tmp_extra_tex_, 0});
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(target_fbo_));
  const GLenum err = glGetError();
  if (s1 != GL_FRAMEBUFFER_COMPLETE || s2 != GL_FRAMEBUFFER_COMPLETE ||
      s3 != GL_FRAMEBUFFER_COMPLETE || err != GL_NO_ERROR) {
    return core::Error{"water renderer: cannot allocate the " + std::to_string(field_w) + "x" +
                       std::to_string(field_h) + " float field (GL error " + std::to_string(err) +
                       ")"};
  }
  fb_w_ = fb_w, fb_h_ = fb_h, field_w_ = field_w, field_h_ = field_h;
  return {};
}

void WaterRenderer2D::upload(const core::ParticleView2D& p) {
  const std::size_t n = p.count;
  glBindVertexArray(particle_vao_);
  stream_array_buffer(x_vbo_, n * sizeof(float), p.x);
  stream_array_buffer(y_vbo_, n * sizeof(float), p.y);
  stream_array_buffer(rgba_vbo_, n * sizeof(std::uint32_t), p.rgba);
  has_velocity_ = p.vx != nullptr && p.vy != nullptr;
  for (auto [loc, vbo, data] : {std::tuple{4u, vx_vbo_, p.vx}, std::tuple{5u, vy_vbo_, p.vy}}) {
    if (has_velocity_) {
      stream_array_buffer(vbo, n * sizeof(float), data);
      glEnableVertexAttribArray(loc);
    } else {
      glDisableVertexAttribArray(loc);
      glVertexAttrib1f(loc, 0.0f);  // at rest
    }
  }
}

void WaterRenderer2D::splat_field(const core::View2D& view, std::uint32_t count,
                                  std::span<const SplatRenderer2D::FillVertex> solids,
                                  float spacing_field_px) {
  begin_additive_pass(field_fbo_, field_w_, field_h_);
  const GLuint p = field_program_;
  const float kr = std::clamp(style_.kernel_radius, 1.0f, 4.0f);
  const float radius = kr * spacing_field_px;
  glUseProgram(p);
  set2f(p, "u_center", view.center.x, view.center.y);
  set2f(p, "u_scale", scale_x_, scale_y_);
  set2f(p, "u_px_to_ndc", 2.0f / float(field_w_), 2.0f / float(field_h_));
  set1f(p, "u_extent_px", radius + 1.0f);
  set1i(p, "u_cull_inside", 0);
  set1f(p, "u_radius_px", radius);
  set1f(p, "u_norm", 4.0f / (kPi * kr * kr));  // ∫ w dA over one spacing² = 1
  glBindVertexArray(particle_vao_);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(count));
  if (!solids.empty()) {
    // Solids replace (not add to) whatever the particles' kernels left inside them.
    glBlendFunc(GL_ONE, GL_ZERO);
    glUseProgram(solid_program_);
    set2f(solid_program_, "u_center", view.center.x, view.center.y);
    set2f(solid_program_, "u_scale", scale_x_, scale_y_);
    glBindVertexArray(solid_vao_);
    stream_array_buffer(solid_vbo_, solids.size_bytes(), solids.data());
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(solids.size()));
  }
  glDisable(GL_BLEND);
}

void WaterRenderer2D::smooth_field(float spacing_field_px) {
  // Gaussian weights, cut at 2.5 σ (the rest is under 5% of the centre weight).
  const float sigma = std::clamp(style_.blur_sigma, 0.0f, 3.0f) * spacing_field_px;
  const int taps = sigma > 0.2f ? std::min(int(std::ceil(2.5f * sigma)), kMaxTaps) : 0;
  std::array<float, kMaxTaps + 1> w{};
  float sum = 0.0f;
  for (int k = 0; k <= taps; ++k) {
    w[std::size_t(k)] = taps == 0 ? 1.0f : std::exp(-0.5f * float(k * k) / (sigma * sigma));
    sum += (k == 0 ? 1.0f : 2.0f) * w[std::size_t(k)];
  }
  for (float& v : w) v /= sum;
  const GLuint p = blur_program_;
  glUseProgram(p);
  set1i(p, "u_a", 0);
  set1i(p, "u_b", 1);
  set1i(p, "u_taps", taps);
  glUniform1fv(glGetUniformLocation(p, "u_w"), GLsizei(w.size()), w.data());
  glBindVertexArray(empty_vao_);
  // Horizontal: field → scratch; vertical: scratch → field.
  const std::array<std::array<GLuint, 3>, 2> passes{
      {{tmp_fbo_, field_tex_, extra_tex_}, {field_fbo_, tmp_field_tex_, tmp_extra_tex_}}};
  for (int pass = 0; pass < 2; ++pass) {
    const auto& [fbo, a, b] = passes[std::size_t(pass)];
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
    bind_texture(0, a);
    bind_texture(1, b);
    glUniform2i(glGetUniformLocation(p, "u_dir"), pass == 0 ? 1 : 0, pass == 0 ? 0 : 1);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  for (GLuint tex : {field_tex_, extra_tex_}) {  // the coarse depth
    bind_texture(0, tex);
    glGenerateMipmap(GL_TEXTURE_2D);
  }
  bind_texture(1, 0);
}

void WaterRenderer2D::composite(core::Look2D look, float spacing_px, float spacing_field_px) {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(target_fbo_));
  glViewport(0, 0, fb_w_, fb_h_);
  const GLuint p = composite_program_;
  glUseProgram(p);
  glDisable(GL_BLEND);  // writes the liquid's pixels whole (edges mixed in the shader)
  set_shading(p, style_, fb_w_, fb_h_);
  bind_texture(0, scene_tex_);
  bind_texture(1, field_tex_);
  bind_texture(2, extra_tex_);
  set2f(p, "u_field_texel", 1.0f / float(field_w_), 1.0f / float(field_h_));
  set1f(p, "u_field_step", float(fb_w_) / float(field_w_));
  set1f(p, "u_iso", style_.iso);
  set1f(p, "u_bevel_px", std::max(style_.bevel * spacing_px, 1.5f));
  set1f(p, "u_refract_px", style_.refraction * spacing_px);
  // A whole level: one bilinear fetch, not two.
  set1f(p, "u_coarse_lod",
        std::min(std::round(std::log2(std::max(style_.coarse * spacing_field_px, 1.0f))),
                 float(kMipLevels)));
  set2f(p, "u_deep", style_.deep_from, style_.deep_to);
  set1f(p, "u_tint_lod",
        std::min(std::round(std::log2(std::max(style_.tint_blend * spacing_field_px, 1.0f))),
                 float(kMipLevels)));
  set1f(p, "u_dome", style_.dome);
  set2f(p, "u_foam_spread", style_.foam_spread, 2.0f * style_.foam_spread);
  set1i(p, "u_look", look == core::Look2D::kWater ? 2 : 1);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

void WaterRenderer2D::draw_spray(const core::View2D& view, core::Look2D look, std::uint32_t count,
                                 float spacing_px) {
  // The composite replaced every pixel; the droplets go over it, premultiplied.
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  const GLuint p = spray_program_;
  glUseProgram(p);
  set_shading(p, style_, fb_w_, fb_h_);
  const float radius = std::max(style_.droplet * spacing_px, 1.0f);
  set2f(p, "u_center", view.center.x, view.center.y);
  set2f(p, "u_scale", scale_x_, scale_y_);
  set2f(p, "u_px_to_ndc", 2.0f / float(fb_w_), 2.0f / float(fb_h_));
  set1f(p, "u_extent_px", radius + 1.0f);
  set2f(p, "u_foam_speed", style_.foam_speed, 2.0f * style_.foam_speed);
  set1i(p, "u_liquid", 2);
  set1f(p, "u_iso", style_.iso);
  set1i(p, "u_cull_inside", 1);
  set1f(p, "u_radius_px", radius);
  set1i(p, "u_look", look == core::Look2D::kWater ? 2 : 1);
  glBindVertexArray(particle_vao_);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(count));
  glDisable(GL_BLEND);
}

core::Status WaterRenderer2D::draw(const core::ParticleView2D& particles,
                                   std::span<const SplatRenderer2D::FillVertex> solids,
                                   const core::View2D& view, core::Look2D look, int fb_width,
                                   int fb_height) {
  FS_ASSERT(ready_, "WaterRenderer2D::draw before a successful init()");
  FS_ASSERT(fb_width > 0 && fb_height > 0, "framebuffer size must be positive");
  if (look == core::Look2D::kStripes || particles.count == 0 || !(view.width > 0.0f) ||
      !std::isfinite(view.width) || !(particles.spacing > 0.0f)) {
    return {};
  }
  FS_ASSERT(particles.x != nullptr && particles.y != nullptr && particles.rgba != nullptr,
            "ParticleView2D with count > 0 needs x, y and rgba");
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target_fbo_);
  GLint read_fbo = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fbo);
  const float spacing_px = particles.spacing * float(fb_width) / view.width;
  const float fraction = std::clamp(style_.texels_per_spacing / std::max(spacing_px, 1e-3f), 0.25f,
                                    std::clamp(style_.max_resolution, 0.25f, 1.0f));
  const int field_w = std::max(1, int(std::lround(float(fb_width) * fraction)));
  const int field_h = std::max(1, int(std::lround(float(fb_height) * fraction)));
  if (auto st = ensure_targets(fb_width, fb_height, field_w, field_h); !st) return st;
  const float spacing_field_px = spacing_px * float(field_w) / float(fb_width);
  scale_x_ = 2.0f / view.width;
  scale_y_ = 2.0f / (view.width * float(fb_height) / float(fb_width));

  // The picture behind the liquid: a copy of what the caller drew (resolving multisampling).
  glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(target_fbo_));
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, scene_fbo_);
  glBlitFramebuffer(0, 0, fb_width, fb_height, 0, 0, fb_width, fb_height, GL_COLOR_BUFFER_BIT,
                    GL_NEAREST);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  upload(particles);
  splat_field(view, particles.count, solids, spacing_field_px);
  smooth_field(spacing_field_px);
  composite(look, spacing_px, spacing_field_px);
  draw_spray(view, look, particles.count, spacing_px);

  for (int unit = 2; unit >= 0; --unit) bind_texture(unit, 0);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(target_fbo_));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(read_fbo));
  return {};
}

}  // namespace flowsculpt::render
