#include "render/billboard_renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <string_view>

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

// One point sprite per particle, straight from the SoA arrays: its size follows the particle's
// world-space diameter with perspective, widened by the pixel filter (EWA splatting) with the
// weight scaled so that the particle's total light is kept. Inactive particles and those
// behind the eye go to a point outside the clip volume, which is discarded before raster.
constexpr const char* kParticleVs = R"(#version 330 core
layout(location = 0) in float a_x;
layout(location = 1) in float a_y;
layout(location = 2) in float a_z;
layout(location = 3) in vec4 a_color;
layout(location = 4) in uint a_flags;
uniform mat4 u_view;
uniform mat4 u_proj;           // includes the guard band's shrink
uniform float u_radius;        // billboard radius [m]
uniform float u_px_per_m;      // pixels per metre at unit depth
uniform float u_filter_px2;    // squared pixel filter radius [px^2]
uniform float u_max_size_px;   // largest point size the implementation draws
uniform uint u_active_mask;
flat out vec4 v_weighted;      // linear colour * weight, weight
vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}
void main() {
  vec4 pv = u_view * vec4(a_x, a_y, a_z, 1.0);
  float depth = -pv.z;
  if ((a_flags & u_active_mask) == 0u || a_color.a <= 0.0 || depth <= 0.0) {
    v_weighted = vec4(0.0);
    gl_PointSize = 1.0;
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    return;
  }
  float r_px = u_radius * u_px_per_m / depth;
  float r2 = r_px * r_px;
  float eff2 = r2 + u_filter_px2;
  gl_PointSize = min(2.0 * sqrt(eff2), u_max_size_px);
  gl_Position = u_proj * pv;
  float w = a_color.a * (r2 / eff2);
  v_weighted = vec4(srgb_to_linear(a_color.rgb) * w, w);
}
)";

// Soft radial falloff (1 - r^2)^2: 1 at the centre, 0 with zero slope at the rim.
constexpr const char* kParticleFs = R"(#version 330 core
flat in vec4 v_weighted;
out vec4 o_color;
void main() {
  vec2 local = 2.0 * gl_PointCoord - 1.0;
  float r2 = dot(local, local);
  if (r2 >= 1.0) discard;
  float f = 1.0 - r2;
  o_color = v_weighted * (f * f);
}
)";

// A triangle covering the viewport, from gl_VertexID alone.
constexpr const char* kCompositeVs = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

// Tone mapping and compositing (see Compositing); output is sRGB-encoded and opaque.
constexpr const char* kCompositeFs = R"(#version 330 core
uniform sampler2D u_hdr;
uniform int u_guard;        // guard band width of the summed buffer [px]
uniform vec3 u_background;  // linear
uniform float u_exposure;
uniform float u_whitening;
uniform int u_mode;         // 0 additive, 1 paint
out vec4 o_color;
vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
  vec4 acc = max(texelFetch(u_hdr, ivec2(gl_FragCoord.xy) + u_guard, 0), vec4(0.0));
  vec3 lin;
  if (u_mode == 0) {
    vec3 l = acc.rgb * u_exposure;
    float m = max(max(l.r, l.g), l.b);
    vec3 keep_hue = m > 0.0 ? l * ((1.0 - exp(-m)) / m) : vec3(0.0);
    vec3 per_channel = vec3(1.0) - exp(-l);
    vec3 t = mix(keep_hue, per_channel, u_whitening);
    lin = u_background + (vec3(1.0) - u_background) * t;
  } else {
    vec3 pigment = acc.a > 0.0 ? min(acc.rgb / acc.a, vec3(1.0)) : u_background;
    lin = mix(u_background, pigment, 1.0 - exp(-u_exposure * acc.a));
  }
  o_color = vec4(linear_to_srgb(lin), 1.0);
}
)";

// Tool overlays: a unit mesh placed by u_xform (centre xyz, scale w), or world-space lines
// with u_xform = (0, 0, 0, 1).
constexpr const char* kOverlayVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
uniform vec4 u_xform;
out vec3 v_world;
out vec3 v_normal;
void main() {
  v_world = u_xform.xyz + u_xform.w * a_pos;
  v_normal = a_pos;
  gl_Position = u_view_proj * vec4(v_world, 1.0);
}
)";

// Shaded 1: alpha rises towards the silhouette (a translucent bubble with a visible outline);
// shaded 2: an opaque ball lit from the eye; unshaded: flat colour. Output is premultiplied.
constexpr const char* kOverlayFs = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
uniform vec4 u_color;
uniform vec3 u_eye;
uniform int u_shaded;
out vec4 o_color;
void main() {
  vec3 c = u_color.rgb;
  float a = u_color.a;
  if (u_shaded == 2) {  // solid: opaque, lit from the eye
    float facing = abs(dot(normalize(v_normal), normalize(u_eye - v_world)));
    a = 0.92;
    c *= 0.45 + 0.55 * facing;
  } else if (u_shaded != 0) {
    float facing = abs(dot(normalize(v_normal), normalize(u_eye - v_world)));
    float rim = (1.0 - facing) * (1.0 - facing);
    a = clamp(a * (0.6 + 2.4 * rim), 0.0, 1.0);
    c *= 0.82 + 0.18 * facing;
  }
  o_color = vec4(c * a, a);
}
)";


/// sRGB 8-bit value → linear 0..1 (IEC 61966-2-1), as the shaders decode it.
float srgb_to_linear(std::uint8_t v) {
  const float c = float(v) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

bool style_is_valid(const BillboardStyle& s) {
  return std::isfinite(s.diameter) && s.diameter > 0.0f && std::isfinite(s.exposure) &&
         s.exposure > 0.0f && std::isfinite(s.pixel_filter_px) && std::isfinite(s.whitening);
}

core::Vec3 normalized(core::Vec3 v) { return v * (1.0f / core::length(v)); }

}  // namespace

BillboardRenderer::~BillboardRenderer() { release(); }

void BillboardRenderer::release() {
  for (GLuint p : {particle_program_, composite_program_, overlay_program_}) {
    if (p != 0) {
      glDeleteProgram(p);
    }
  }
  for (GLuint v : {particle_vao_, empty_vao_, sphere_vao_, line_vao_}) {
    if (v != 0) {
      glDeleteVertexArrays(1, &v);
    }
  }
  for (GLuint b : {particle_vbo_, sphere_vbo_, sphere_ibo_, line_vbo_}) {
    if (b != 0) {
      glDeleteBuffers(1, &b);
    }
  }
  if (hdr_fbo_ != 0) {
    glDeleteFramebuffers(1, &hdr_fbo_);
  }
  if (hdr_tex_ != 0) {
    glDeleteTextures(1, &hdr_tex_);
  }
  particle_program_ = composite_program_ = overlay_program_ = 0;
  particle_vao_ = empty_vao_ = sphere_vao_ = line_vao_ = 0;
  particle_vbo_ = sphere_vbo_ = sphere_ibo_ = line_vbo_ = 0;
  hdr_fbo_ = hdr_tex_ = 0;
  hdr_width_ = hdr_height_ = 0;
  capacity_ = 0;
  sphere_index_count_ = 0;
  ready_ = false;
}

core::Status BillboardRenderer::init() {
  release();
  auto particle = link_program(kParticleVs, kParticleFs, "billboard renderer", "particle");
  if (!particle.ok()) {
    return particle.error();
  }
  particle_program_ = particle.value();
  auto composite = link_program(kCompositeVs, kCompositeFs, "billboard renderer", "composite");
  if (!composite.ok()) {
    release();
    return composite.error();
  }
  composite_program_ = composite.value();
  auto overlay = link_program(kOverlayVs, kOverlayFs, "billboard renderer", "overlay");
  if (!overlay.ok()) {
    release();
    return overlay.error();
  }
  overlay_program_ = overlay.value();

  p_u_view_ = glGetUniformLocation(particle_program_, "u_view");
  p_u_proj_ = glGetUniformLocation(particle_program_, "u_proj");
  p_u_radius_ = glGetUniformLocation(particle_program_, "u_radius");
  p_u_px_per_m_ = glGetUniformLocation(particle_program_, "u_px_per_m");
  p_u_filter_px2_ = glGetUniformLocation(particle_program_, "u_filter_px2");
  p_u_max_size_px_ = glGetUniformLocation(particle_program_, "u_max_size_px");
  p_u_active_mask_ = glGetUniformLocation(particle_program_, "u_active_mask");
  c_u_hdr_ = glGetUniformLocation(composite_program_, "u_hdr");
  c_u_guard_ = glGetUniformLocation(composite_program_, "u_guard");
  c_u_background_ = glGetUniformLocation(composite_program_, "u_background");
  c_u_exposure_ = glGetUniformLocation(composite_program_, "u_exposure");
  c_u_whitening_ = glGetUniformLocation(composite_program_, "u_whitening");
  c_u_mode_ = glGetUniformLocation(composite_program_, "u_mode");
  o_u_view_proj_ = glGetUniformLocation(overlay_program_, "u_view_proj");
  o_u_xform_ = glGetUniformLocation(overlay_program_, "u_xform");
  o_u_color_ = glGetUniformLocation(overlay_program_, "u_color");
  o_u_eye_ = glGetUniformLocation(overlay_program_, "u_eye");
  o_u_shaded_ = glGetUniformLocation(overlay_program_, "u_shaded");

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
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);

  if (GLenum err = glGetError(); err != GL_NO_ERROR) {
    release();
    return core::Error{"billboard renderer: GL error " + std::to_string(err) +
                       " while creating buffers (is an OpenGL 3.3 core context current?)"};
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
  if (hdr_tex_ == 0) {
    glGenTextures(1, &hdr_tex_);
  }
  if (hdr_fbo_ == 0) {
    glGenFramebuffers(1, &hdr_fbo_);
  }
  glBindTexture(GL_TEXTURE_2D, hdr_tex_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, width, height, 0, GL_RGBA, GL_HALF_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, hdr_fbo_);  // the caller's read binding stays
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, hdr_tex_, 0);
  const GLenum status = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
  const GLenum err = glGetError();
  if (status != GL_FRAMEBUFFER_COMPLETE || err != GL_NO_ERROR) {
    hdr_width_ = hdr_height_ = 0;
    glDeleteFramebuffers(1, &hdr_fbo_);
    glDeleteTextures(1, &hdr_tex_);
    hdr_fbo_ = hdr_tex_ = 0;
    return core::Error{"billboard renderer: cannot allocate a " + std::to_string(width) + "x" +
                       std::to_string(height) + " RGBA16F buffer (status 0x" +
                       std::to_string(status) + ", GL error " + std::to_string(err) + ")"};
  }
  hdr_width_ = width;
  hdr_height_ = height;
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

core::Status BillboardRenderer::draw(const core::ParticleView3D& particles,
                                     const OrbitCamera& camera, const BillboardStyle& style,
                                     int fb_width, int fb_height) {
  FS_ASSERT(ready_, "BillboardRenderer::draw before a successful init()");
  FS_ASSERT(fb_width > 0 && fb_height > 0, "framebuffer size must be positive");
  GLint target = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);

  const core::Rgba8 bg = style.background;
  const std::array<float, 3> bg_lin{srgb_to_linear(bg.r), srgb_to_linear(bg.g),
                                    srgb_to_linear(bg.b)};
  const bool valid = style_is_valid(style);
  const bool any = valid && particles.count > 0;
  const int gw = fb_width + 2 * kGuardPx, gh = fb_height + 2 * kGuardPx;
  core::Status st = ensure_hdr_target(gw, gh);

  // 1. Sum the particles' light into the floating-point buffer, which has a guard band of
  // kGuardPx around the frame: points are clipped by their centre, so billboards whose centre
  // lies just outside the frame still reach into it instead of popping out.
  if (st.ok()) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, hdr_fbo_);
    glViewport(0, 0, gw, gh);
    glDisable(GL_BLEND);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  if (st.ok() && any) {
    FS_ASSERT(particles.x != nullptr && particles.y != nullptr && particles.z != nullptr &&
                  particles.rgba != nullptr,
              "ParticleView3D with count > 0 needs x, y, z and rgba");
    upload(particles);
    const Mat4 view = camera.view();
    const Mat4 proj = camera.projection(float(fb_width) / float(fb_height));
    Mat4 guard;  // NDC of the frame → NDC of the larger guarded buffer
    guard.at(0, 0) = float(fb_width) / float(gw);
    guard.at(1, 1) = float(fb_height) / float(gh);
    const Mat4 guarded_proj = guard * proj;
    const float filter = std::clamp(style.pixel_filter_px, kMinPixelFilterPx, kMaxPixelFilterPx);
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE, GL_ONE);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glUseProgram(particle_program_);
    glUniformMatrix4fv(p_u_view_, 1, GL_FALSE, view.data());
    glUniformMatrix4fv(p_u_proj_, 1, GL_FALSE, guarded_proj.data());
    glUniform1f(p_u_radius_, 0.5f * style.diameter);
    glUniform1f(p_u_px_per_m_, proj.at(1, 1) * 0.5f * float(fb_height));
    glUniform1f(p_u_filter_px2_, filter * filter);
    glUniform1f(p_u_max_size_px_, max_point_size_);
    glUniform1ui(p_u_active_mask_, particles.flags != nullptr ? particles.active_mask : 0xffu);
    // A software rasterizer bins a whole draw before its threads start shading; flushing every
    // chunk lets them shade one chunk while the next one is binned, and keeps bins in cache.
    const std::size_t n = particles.count;
    const std::size_t chunk = software_rasterizer_ ? kSoftwareChunk : n;
    for (std::size_t first = 0; first < n; first += chunk) {
      glDrawArrays(GL_POINTS, GLint(first), GLsizei(std::min(chunk, n - first)));
      if (software_rasterizer_) {
        glFlush();
      }
    }
    glDisable(GL_PROGRAM_POINT_SIZE);
  }

  // 2. Tone-map and composite onto the background, into the caller's framebuffer.
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(target));
  glViewport(0, 0, fb_width, fb_height);
  glDisable(GL_BLEND);
  if (st.ok()) {
    glUseProgram(composite_program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, hdr_tex_);
    glUniform1i(c_u_hdr_, 0);
    glUniform1i(c_u_guard_, kGuardPx);
    glUniform3f(c_u_background_, bg_lin[0], bg_lin[1], bg_lin[2]);
    glUniform1f(c_u_exposure_, valid ? style.exposure : 1.0f);
    glUniform1f(c_u_whitening_, std::clamp(style.whitening, 0.0f, 1.0f));
    glUniform1i(c_u_mode_, style.compositing == Compositing::kPaint ? 1 : 0);
    glBindVertexArray(empty_vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindTexture(GL_TEXTURE_2D, 0);
  } else {
    glClearColor(float(bg.r) / 255.0f, float(bg.g) / 255.0f, float(bg.b) / 255.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
  glDepthMask(GL_TRUE);
  return st;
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

BillboardStyle style_for(const core::View3D& view) {
  BillboardStyle style;
  style.background = view.background;
  style.diameter = view.diameter;
  style.exposure = view.exposure;
  style.compositing = view.paint ? Compositing::kPaint : Compositing::kAdditive;
  return style;
}

}  // namespace flowsculpt::render
