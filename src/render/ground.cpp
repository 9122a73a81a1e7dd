#include "render/ground.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "render/gl_program.hpp"

namespace flowsculpt::render {

namespace {

/// Margin of the shadow map around the floor area, as a fraction of its size: room for the
/// blur, so the floor's edge never samples the map's clamped border.
constexpr float kShadowMargin = 0.08f;
/// Taps on each side of the blur kernel (≈ 2.8 σ).
constexpr int kBlurRadius = 7;

// Top-down orthographic splat: one texel per particle, its optical depth on the floor.
constexpr const char* kSplatVsMain = R"(
uniform vec4 u_area;   // map's lo.x, lo.z, 2/size.x, 2/size.z
uniform vec2 u_floor;  // floor y [m], 1/h0 [1/m]
uniform float u_tau;   // optical depth of one opaque particle lying on the floor
uniform uint u_active_mask;
flat out float v_tau;
void main() {
  gl_PointSize = 1.0;
  if ((a_flags & u_active_mask) == 0u || a_color.a <= 0.0) {
    v_tau = 0.0;
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    return;
  }
  v_tau = u_tau * a_color.a * exp(-max(a_y - u_floor.x, 0.0) * u_floor.y);
  gl_Position = vec4((a_x - u_area.x) * u_area.z - 1.0, (a_z - u_area.y) * u_area.w - 1.0,
                     0.0, 1.0);
}
)";

constexpr const char* kSplatFs = R"(#version 330 core
flat in float v_tau;
out vec4 o_tau;
void main() { o_tau = vec4(v_tau, 0.0, 0.0, 0.0); }
)";

// One direction of the separable Gaussian blur (texel coordinates clamped to the map).
constexpr const char* kBlurFs = R"(#version 330 core
uniform sampler2D u_src;
uniform ivec2 u_dir;
out vec4 o_tau;
const int kRadius = 7;      // kBlurRadius
const float kSigma = 2.5;  // kShadowBlurTexels
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  ivec2 last = textureSize(u_src, 0) - 1;
  float sum = 0.0, wsum = 0.0;
  for (int k = -kRadius; k <= kRadius; ++k) {
    float w = exp(-0.5 * float(k * k) / (kSigma * kSigma));
    sum += w * texelFetch(u_src, clamp(p + k * u_dir, ivec2(0), last), 0).r;
    wsum += w;
  }
  o_tau = vec4(sum / wsum, 0.0, 0.0, 0.0);
}
)";

static_assert(kBlurRadius == 7 && kShadowBlurTexels == 2.5f, "kBlurFs spells both out");

}  // namespace

// The floor seen through pixel `frag`: the view ray meets the plane y = floor at view depth t
// (the ray's direction has unit depth). Everything is computed on every pixel of the floor
// pass and masked at the end, so the derivatives of the grid coordinate stay defined.
const char* const kGroundGlsl = R"(
uniform int u_g_on;
uniform vec3 u_g_eye;          // world eye [m]
uniform vec3 u_g_fwd;          // unit view direction
uniform vec3 u_g_right;        // image right * tan(fov/2) * aspect
uniform vec3 u_g_up;           // image up * tan(fov/2)
uniform vec2 u_g_viewport;     // [px]
uniform float u_g_floor_y;     // [m]
uniform vec4 u_g_area;         // floor footprint lo.x, lo.z, hi.x, hi.z [m]
uniform float u_g_fade;        // lines beyond this view depth fade by 1/e over half as much [m]
uniform float u_g_spacing;     // grid cell [m], 0: no grid
uniform vec4 u_g_grid;         // line colour (linear), peak alpha
uniform vec4 u_g_tint;         // floor tint (linear), alpha: lifts a dark floor so shadows show
uniform float u_g_shadow;      // shadow darkness 0..1
uniform sampler2D u_g_shadow_tex;
uniform vec4 u_g_shadow_area;  // map lo.x, lo.z, 1/size.x, 1/size.z
vec4 ground_layer(vec2 frag) {
  if (u_g_on == 0) return vec4(0.0);  // uniform: the derivatives below stay defined
  vec2 ndc = frag / u_g_viewport * 2.0 - 1.0;
  vec3 dir = u_g_fwd + ndc.x * u_g_right + ndc.y * u_g_up;
  float t = (u_g_floor_y - u_g_eye.y) / min(dir.y, -1e-6);
  vec3 p = u_g_eye + t * dir;
  // Fades out radially over the footprint's outer part.
  vec2 centre = 0.5 * (u_g_area.xy + u_g_area.zw);
  vec2 half_size = max(0.5 * (u_g_area.zw - u_g_area.xy), vec2(1e-6));
  float area = 1.0 - smoothstep(0.55, 1.15, length((p.xz - centre) / half_size));
  // Lines one pixel wide, anti-aliased by their distance in pixels; faded out where the
  // cells shrink below a few pixels (towards the horizon), which would only shimmer.
  vec2 u = p.xz / max(u_g_spacing, 1e-6);
  vec2 fw = max(fwidth(u), vec2(1e-6));
  vec2 d_px = abs(fract(u - 0.5) - 0.5) / fw;
  float line = clamp(1.0 - min(d_px.x, d_px.y), 0.0, 1.0);
  float dense = 1.0 - smoothstep(0.12, 0.35, max(fw.x, fw.y));
  float distance_fade = exp(-2.0 * max(t - u_g_fade, 0.0) / u_g_fade);
  float grid_a = u_g_spacing > 0.0 ? u_g_grid.a * line * dense * area * distance_fade : 0.0;
  float tau = texture(u_g_shadow_tex, (p.xz - u_g_shadow_area.xy) * u_g_shadow_area.zw).r;
  float shadow = u_g_shadow * (1.0 - exp(-max(tau, 0.0)));
  // Premultiplied, back to front: tint, shadow (black), lines.
  vec4 g = vec4(u_g_tint.rgb, 1.0) * (u_g_tint.a * area);
  g = vec4(0.0, 0.0, 0.0, shadow) + (1.0 - shadow) * g;
  g = vec4(u_g_grid.rgb * grid_a, grid_a) + (1.0 - grid_a) * g;
  bool seen = dir.y < 0.0 && t > 0.0;
  return seen ? g * (1.0 - fog_amount(t)) : vec4(0.0);
}
)";

core::Box2 shadow_area(const core::Box2& a) {
  const float mx = kShadowMargin * a.width(), mz = kShadowMargin * a.height();
  return {{a.lo.x - mx, a.lo.y - mz}, {a.hi.x + mx, a.hi.y + mz}};
}

bool floor_visible(const OrbitCamera& camera, float floor_y) {
  return camera.eye().y > floor_y + 1e-4f;
}

ContactShadow::~ContactShadow() { release(); }

void ContactShadow::release() {
  for (GLuint p : {splat_program_, blur_program_}) {
    if (p != 0) glDeleteProgram(p);
  }
  if (empty_vao_ != 0) glDeleteVertexArrays(1, &empty_vao_);
  glDeleteFramebuffers(2, fbo_);
  glDeleteTextures(2, tex_);
  splat_program_ = blur_program_ = empty_vao_ = 0;
  fbo_[0] = fbo_[1] = tex_[0] = tex_[1] = 0;
}

core::Status ContactShadow::init() {
  release();
  auto splat = link_program((std::string(kParticleInputs3D) + kSplatVsMain).c_str(), kSplatFs, "billboard renderer", "shadow splat");
  if (!splat.ok()) return splat.error();
  splat_program_ = splat.value();
  auto blur = link_program(kFullScreenTriangleVs, kBlurFs, "billboard renderer", "shadow blur");
  if (!blur.ok()) {
    release();
    return blur.error();
  }
  blur_program_ = blur.value();
  s_u_area_ = glGetUniformLocation(splat_program_, "u_area");
  s_u_floor_ = glGetUniformLocation(splat_program_, "u_floor");
  s_u_tau_ = glGetUniformLocation(splat_program_, "u_tau");
  s_u_mask_ = glGetUniformLocation(splat_program_, "u_active_mask");
  b_u_src_ = glGetUniformLocation(blur_program_, "u_src");
  b_u_dir_ = glGetUniformLocation(blur_program_, "u_dir");
  glGenVertexArrays(1, &empty_vao_);
  glGenTextures(2, tex_);
  glGenFramebuffers(2, fbo_);
  GLint old_fbo = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &old_fbo);
  for (int k = 0; k < 2; ++k) {
    if (!attach_color_texture(fbo_[k], tex_[k], kShadowMapTexels, kShadowMapTexels, GL_R16F,
                              GL_RED, GL_HALF_FLOAT, GL_LINEAR)) {
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(old_fbo));
      release();
      return core::Error{"billboard renderer: the R16F shadow map is not renderable here"};
    }
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(old_fbo));
  return {};
}

void ContactShadow::update(std::size_t count, unsigned active_mask, const FloorParams& floor,
                           std::size_t chunk) {
  FS_ASSERT(splat_program_ != 0, "ContactShadow::update before a successful init()");
  const core::Box2 a = shadow_area(floor.area);
  const float texel_area =
      (a.width() / float(kShadowMapTexels)) * (a.height() / float(kShadowMapTexels));
  const float r = 0.5f * floor.particle_diameter;
  const float h0 = kShadowFalloff * std::max(floor.area.width(), floor.area.height());
  begin_additive_pass(fbo_[0], kShadowMapTexels, kShadowMapTexels);
  glUseProgram(splat_program_);
  glUniform4f(s_u_area_, a.lo.x, a.lo.y, 2.0f / a.width(), 2.0f / a.height());
  glUniform2f(s_u_floor_, floor.y, 1.0f / std::max(h0, 1e-6f));
  glUniform1f(s_u_tau_, std::numbers::pi_v<float> * r * r / texel_area);
  glUniform1ui(s_u_mask_, active_mask);
  draw_points(count, chunk);
  // Blur: map 0 → 1 along x, 1 → 0 along z.
  glDisable(GL_BLEND);
  glUseProgram(blur_program_);
  glUniform1i(b_u_src_, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(empty_vao_);
  for (int pass = 0; pass < 2; ++pass) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_[1 - pass]);
    glBindTexture(GL_TEXTURE_2D, tex_[pass]);
    glUniform2i(b_u_dir_, pass == 0 ? 1 : 0, pass == 0 ? 0 : 1);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
}

void GroundUniforms::locate(unsigned program) {
  const auto at = [program](const char* name) { return glGetUniformLocation(program, name); };
  on_ = at("u_g_on"), eye_ = at("u_g_eye"), fwd_ = at("u_g_fwd"), right_ = at("u_g_right");
  up_ = at("u_g_up"), viewport_ = at("u_g_viewport"), floor_y_ = at("u_g_floor_y");
  area_ = at("u_g_area"), spacing_ = at("u_g_spacing"), grid_rgba_ = at("u_g_grid");
  fade_ = at("u_g_fade");
  tint_ = at("u_g_tint"), shadow_ = at("u_g_shadow"), shadow_tex_ = at("u_g_shadow_tex");
  shadow_area_ = at("u_g_shadow_area");
}

void GroundUniforms::set(bool on, const FloorParams& floor, const OrbitCamera& camera, int fb_width,
                         int fb_height, core::Rgba8 background, int shadow_unit) const {
  glUniform1i(on_, on ? 1 : 0);
  glUniform1i(shadow_tex_, shadow_unit);
  if (!on) return;
  const float ty = std::tan(0.5f * camera.fov_y);
  const float tx = ty * float(fb_width) / float(fb_height);
  const core::Vec3 eye = camera.eye(), f = camera.forward();
  const core::Vec3 r = camera.right() * tx, u = camera.up() * ty;
  glUniform3f(eye_, eye.x, eye.y, eye.z);
  glUniform3f(fwd_, f.x, f.y, f.z);
  glUniform3f(right_, r.x, r.y, r.z);
  glUniform3f(up_, u.x, u.y, u.z);
  glUniform2f(viewport_, float(fb_width), float(fb_height));
  glUniform1f(floor_y_, floor.y);
  glUniform1f(fade_, std::max(camera.distance, 1e-3f));
  glUniform4f(area_, floor.area.lo.x, floor.area.lo.y, floor.area.hi.x, floor.area.hi.y);
  glUniform1f(spacing_, floor.look.grid ? floor.look.spacing : 0.0f);
  // Lines and tint that contrast with the background: dark lines on a light one; light lines
  // and a faintly lit floor (where a shadow can show) on a dark one.
  const float luminance = 0.2126f * srgb_to_linear(background.r) +
                          0.7152f * srgb_to_linear(background.g) +
                          0.0722f * srgb_to_linear(background.b);
  const bool light = luminance > 0.18f;
  glUniform4f(grid_rgba_, light ? 0.0f : 1.0f, light ? 0.0f : 1.0f, light ? 0.0f : 1.0f,
              light ? 0.30f : 0.20f);
  glUniform4f(tint_, 1.0f, 1.0f, 1.0f, light ? 0.0f : 0.06f);
  glUniform1f(shadow_, std::clamp(floor.look.shadow, 0.0f, 1.0f));
  const core::Box2 s = shadow_area(floor.area);
  glUniform4f(shadow_area_, s.lo.x, s.lo.y, 1.0f / s.width(), 1.0f / s.height());
}

}  // namespace flowsculpt::render
