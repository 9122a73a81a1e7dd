#include "render/splat_renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>

#include "render/gl_program.hpp"

namespace flowsculpt::render {

// Packed colours are uploaded byte-wise as R, G, B, A.
static_assert(std::endian::native == std::endian::little, "packed RGBA assumes little endian");

namespace {

constexpr const char* kFillVs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
uniform vec2 u_center;
uniform vec2 u_scale;
out vec4 v_color;
void main() {
  v_color = vec4(a_color.rgb * a_color.a, a_color.a);
  gl_Position = vec4((a_pos - u_center) * u_scale, 0.0, 1.0);
}
)";

constexpr const char* kFillFs = R"(#version 330 core
in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)";

// One instanced quad per particle; positions come straight from the SoA arrays.
constexpr const char* kSplatVsMain = R"(
uniform float u_extent;
out vec2 v_local;
flat out vec4 v_color;
void main() {
  vec2 c = (vec2(a_x, a_y) - u_center) * u_scale;
  v_local = a_corner * u_extent;
  v_color = a_color;
  gl_Position = vec4(c + v_local * u_px_to_ndc, 0.0, 1.0);
}
)";

// Coverage of a disc of radius u_radius [px] with a soft edge of 2*u_edge [px]; output is
// premultiplied.
constexpr const char* kSplatFs = R"(#version 330 core
in vec2 v_local;
flat in vec4 v_color;
uniform float u_radius;
uniform float u_edge;
uniform float u_shade;
out vec4 o_color;
void main() {
  float d = length(v_local);
  float cov = 1.0 - smoothstep(u_radius - u_edge, u_radius + u_edge, d);
  if (cov <= 0.0) discard;
  float a = v_color.a * cov;
  o_color = vec4(v_color.rgb * (u_shade * a), a);
}
)";


/// Twice the signed area of triangle abc, in double so that near-collinear tests are stable.
double cross3(core::Vec2 a, core::Vec2 b, core::Vec2 c) {
  return (double(b.x) - a.x) * (double(c.y) - a.y) - (double(b.y) - a.y) * (double(c.x) - a.x);
}

/// p inside or on the counter-clockwise triangle abc.
bool in_triangle(core::Vec2 a, core::Vec2 b, core::Vec2 c, core::Vec2 p) {
  return cross3(a, b, p) >= 0.0 && cross3(b, c, p) >= 0.0 && cross3(c, a, p) >= 0.0;
}

}  // namespace

void triangulate_polygon(std::span<const core::Vec2> poly, std::vector<std::uint32_t>& out) {
  if (poly.size() < 3) {
    return;
  }
  std::vector<std::uint32_t> idx;
  idx.reserve(poly.size());
  for (std::uint32_t i = 0; i < poly.size(); ++i) {
    if (idx.empty() || !(poly[i] == poly[idx.back()])) {
      idx.push_back(i);
    }
  }
  while (idx.size() > 1 && poly[idx.front()] == poly[idx.back()]) {
    idx.pop_back();
  }
  if (idx.size() < 3) {
    return;
  }
  double area2 = 0.0;
  for (std::size_t i = 0; i < idx.size(); ++i) {
    const core::Vec2 a = poly[idx[i]];
    const core::Vec2 b = poly[idx[(i + 1) % idx.size()]];
    area2 += double(a.x) * b.y - double(b.x) * a.y;
  }
  if (area2 == 0.0) {
    return;
  }
  if (area2 < 0.0) {
    std::reverse(idx.begin(), idx.end());
  }

  std::size_t m = idx.size();
  std::size_t i = 0;
  std::size_t misses = 0;  // vertices tried since the last clip
  while (m > 3) {
    const std::size_t ip = (i + m - 1) % m;
    const std::size_t in = (i + 1) % m;
    const core::Vec2 a = poly[idx[ip]], b = poly[idx[i]], c = poly[idx[in]];
    const double cr = cross3(a, b, c);
    bool clip = false;
    bool emit = false;
    if (cr == 0.0) {
      clip = true;  // collinear or a zero-area spike: drop the vertex, no triangle
    } else if (cr > 0.0) {
      bool ear = true;
      for (std::size_t k = 0; k < m && ear; ++k) {
        if (k == ip || k == i || k == in) {
          continue;
        }
        const core::Vec2 p = poly[idx[k]];
        if (p == a || p == b || p == c) {
          continue;  // shared vertex of a bridge or touch
        }
        if (in_triangle(a, b, c, p)) {
          ear = false;
        }
      }
      clip = emit = ear;
    }
    if (!clip && misses > m) {
      // No ear anywhere: the outline self-intersects. Clip anyway so that it terminates.
      clip = true;
      emit = cr > 0.0;
    }
    if (!clip) {
      i = in;
      ++misses;
      continue;
    }
    if (emit) {
      out.push_back(idx[ip]);
      out.push_back(idx[i]);
      out.push_back(idx[in]);
    }
    idx.erase(idx.begin() + std::ptrdiff_t(i));
    --m;
    i = (i == 0) ? m - 1 : i - 1;  // revisit the previous vertex: it may have become an ear
    misses = 0;
  }
  if (cross3(poly[idx[0]], poly[idx[1]], poly[idx[2]]) > 0.0) {
    out.insert(out.end(), {idx[0], idx[1], idx[2]});
  }
}

SplatRenderer2D::~SplatRenderer2D() { release(); }

void SplatRenderer2D::release() {
  if (fill_program_ != 0) {
    glDeleteProgram(fill_program_);
  }
  if (splat_program_ != 0) {
    glDeleteProgram(splat_program_);
  }
  const std::array<GLuint, 2> vaos{fill_vao_, splat_vao_};
  const std::array<GLuint, 5> vbos{fill_vbo_, corner_vbo_, x_vbo_, y_vbo_, rgba_vbo_};
  for (GLuint v : vaos) {
    if (v != 0) {
      glDeleteVertexArrays(1, &v);
    }
  }
  for (GLuint b : vbos) {
    if (b != 0) {
      glDeleteBuffers(1, &b);
    }
  }
  fill_program_ = splat_program_ = fill_vao_ = splat_vao_ = 0;
  fill_vbo_ = corner_vbo_ = x_vbo_ = y_vbo_ = rgba_vbo_ = 0;
  ready_ = false;
}

core::Status SplatRenderer2D::init() {
  release();
  auto fill = link_program(kFillVs, kFillFs, "splat renderer", "fill");
  if (!fill.ok()) {
    return fill.error();
  }
  fill_program_ = fill.value();
  auto splat = link_program((std::string(kSplatInputs2D) + kSplatVsMain).c_str(), kSplatFs, "splat renderer", "splat");
  if (!splat.ok()) {
    release();
    return splat.error();
  }
  splat_program_ = splat.value();
  if (auto st = background_.init(); !st.ok()) {
    release();
    return st;
  }
  fill_u_center_ = glGetUniformLocation(fill_program_, "u_center");
  fill_u_scale_ = glGetUniformLocation(fill_program_, "u_scale");
  splat_u_center_ = glGetUniformLocation(splat_program_, "u_center");
  splat_u_scale_ = glGetUniformLocation(splat_program_, "u_scale");
  splat_u_px_to_ndc_ = glGetUniformLocation(splat_program_, "u_px_to_ndc");
  splat_u_extent_ = glGetUniformLocation(splat_program_, "u_extent");
  splat_u_radius_ = glGetUniformLocation(splat_program_, "u_radius");
  splat_u_edge_ = glGetUniformLocation(splat_program_, "u_edge");
  splat_u_shade_ = glGetUniformLocation(splat_program_, "u_shade");

  glGenVertexArrays(1, &fill_vao_);
  glGenBuffers(1, &fill_vbo_);
  glBindVertexArray(fill_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, fill_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(FillVertex),
                        gl_offset(offsetof(FillVertex, x)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(FillVertex),
                        gl_offset(offsetof(FillVertex, rgba)));

  glGenVertexArrays(1, &splat_vao_);
  glGenBuffers(1, &corner_vbo_);
  glGenBuffers(1, &x_vbo_);
  glGenBuffers(1, &y_vbo_);
  glGenBuffers(1, &rgba_vbo_);
  glBindVertexArray(splat_vao_);
  quad_corners_attribute(corner_vbo_);
  instance_attribute(1, x_vbo_, 1, GL_FLOAT);
  instance_attribute(2, y_vbo_, 1, GL_FLOAT);
  instance_attribute(3, rgba_vbo_, 4, GL_UNSIGNED_BYTE);
  if (auto st = end_buffer_setup("splat renderer"); !st.ok()) {
    release();
    return st;
  }
  ready_ = true;
  return {};
}

void SplatRenderer2D::build_fills(const core::SolidsView2D& solids, const core::View2D& view) {
  fills_.clear();
  auto quad = [&](core::Vec2 lo, core::Vec2 hi, std::uint32_t rgba) {
    const FillVertex v00{lo.x, lo.y, rgba}, v10{hi.x, lo.y, rgba};
    const FillVertex v01{lo.x, hi.y, rgba}, v11{hi.x, hi.y, rgba};
    fills_.insert(fills_.end(), {v00, v10, v11, v00, v11, v01});
  };
  const core::Box2& box = solids.container;
  if (box.width() > 0.0f && box.height() > 0.0f) {
    const float t = kWallThickness * view.width;
    const std::uint32_t c = kWallColor.packed();
    quad({box.lo.x - t, box.lo.y - t}, {box.hi.x + t, box.lo.y}, c);  // floor
    quad({box.lo.x - t, box.hi.y}, {box.hi.x + t, box.hi.y + t}, c);  // ceiling
    quad({box.lo.x - t, box.lo.y}, {box.lo.x, box.hi.y}, c);          // left
    quad({box.hi.x, box.lo.y}, {box.hi.x + t, box.hi.y}, c);          // right
  }

  // Obstacles are static in practice: triangulate again only when an outline changed.
  bool same = cached_polygons_.size() == solids.polygons.size();
  for (std::size_t p = 0; same && p < solids.polygons.size(); ++p) {
    same = cached_polygons_[p] == solids.polygons[p];
  }
  if (!same) {
    cached_polygons_.assign(solids.polygons.begin(), solids.polygons.end());
    cached_obstacle_fills_.clear();
    const std::uint32_t c = kObstacleColor.packed();
    for (const std::vector<core::Vec2>& poly : cached_polygons_) {
      tri_scratch_.clear();
      triangulate_polygon(poly, tri_scratch_);
      for (std::uint32_t k : tri_scratch_) {
        cached_obstacle_fills_.push_back({poly[k].x, poly[k].y, c});
      }
    }
  }
  fills_.insert(fills_.end(), cached_obstacle_fills_.begin(), cached_obstacle_fills_.end());
}

void SplatRenderer2D::draw(const core::ParticleView2D& particles, const core::SolidsView2D& solids,
                           const core::View2D& view, int fb_width, int fb_height) {
  FS_ASSERT(ready_, "SplatRenderer2D::draw before a successful init()");
  FS_ASSERT(fb_width > 0 && fb_height > 0, "framebuffer size must be positive");
  background_.draw(view.background, view.backdrop, fb_width, fb_height);  // the clear step
  glViewport(0, 0, fb_width, fb_height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glEnable(GL_MULTISAMPLE);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied alpha
  if (!(view.width > 0.0f) || !std::isfinite(view.width)) {
    return;
  }

  draw_solids(solids, view, fb_width, fb_height);

  if (particles.count > 0) {
    FS_ASSERT(particles.x != nullptr && particles.y != nullptr && particles.rgba != nullptr,
              "ParticleView2D with count > 0 needs x, y and rgba");
    const float px_per_m = float(fb_width) / view.width;
    const float radius_px = std::max(0.5f * view.splat_scale * particles.spacing * px_per_m, 0.5f);
    const float rim_px = std::clamp(kRimFraction * radius_px, kRimMinPx, kRimMaxPx);
    begin_splats(particles, view, fb_width, fb_height, radius_px + rim_px + kEdgeHalfWidthPx + 1.0f);
    // Pass 1: every rim; pass 2: every body on top, so rims survive only at the free surface.
    draw_splats(particles.count, radius_px + rim_px, kRimShade);
    draw_splats(particles.count, radius_px, 1.0f);
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
}

void SplatRenderer2D::draw_solids(const core::SolidsView2D& solids, const core::View2D& view,
                                  int fb_width, int fb_height) {
  FS_ASSERT(ready_, "SplatRenderer2D::draw_solids before a successful init()");
  if (!(view.width > 0.0f) || !std::isfinite(view.width)) return;
  build_fills(solids, view);
  if (fills_.empty()) return;
  glViewport(0, 0, fb_width, fb_height);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  const float world_h = view.width * float(fb_height) / float(fb_width);
  glUseProgram(fill_program_);
  glUniform2f(fill_u_center_, view.center.x, view.center.y);
  glUniform2f(fill_u_scale_, 2.0f / view.width, 2.0f / world_h);
  glBindVertexArray(fill_vao_);
  stream_array_buffer(fill_vbo_, fills_.size() * sizeof(FillVertex), fills_.data());
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(fills_.size()));
  glBindVertexArray(0);
}

void SplatRenderer2D::draw_overlay(const core::ParticleView2D& points, const core::View2D& view,
                                   int fb_width, int fb_height, float diameter_px) {
  FS_ASSERT(ready_, "SplatRenderer2D::draw_overlay before a successful init()");
  if (points.count == 0 || !(view.width > 0.0f) || !std::isfinite(view.width)) return;
  FS_ASSERT(points.x != nullptr && points.y != nullptr && points.rgba != nullptr,
            "ParticleView2D with count > 0 needs x, y and rgba");
  glViewport(0, 0, fb_width, fb_height);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  const float radius_px = std::max(0.5f * diameter_px, 0.5f);
  begin_splats(points, view, fb_width, fb_height, radius_px + kEdgeHalfWidthPx + 1.0f);
  draw_splats(points.count, radius_px, 1.0f);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glUseProgram(0);
}

void SplatRenderer2D::begin_splats(const core::ParticleView2D& points, const core::View2D& view,
                                   int fb_width, int fb_height, float extent_px) {
  const std::size_t n = points.count;
  const float world_h = view.width * float(fb_height) / float(fb_width);
  glBindVertexArray(splat_vao_);
  stream_array_buffer(x_vbo_, n * sizeof(float), points.x);
  stream_array_buffer(y_vbo_, n * sizeof(float), points.y);
  stream_array_buffer(rgba_vbo_, n * sizeof(std::uint32_t), points.rgba);
  glUseProgram(splat_program_);
  glUniform2f(splat_u_center_, view.center.x, view.center.y);
  glUniform2f(splat_u_scale_, 2.0f / view.width, 2.0f / world_h);
  glUniform2f(splat_u_px_to_ndc_, 2.0f / float(fb_width), 2.0f / float(fb_height));
  glUniform1f(splat_u_extent_, extent_px);
  glUniform1f(splat_u_edge_, kEdgeHalfWidthPx);
}

void SplatRenderer2D::draw_splats(std::size_t n, float radius_px, float shade) {
  glUniform1f(splat_u_radius_, radius_px);
  glUniform1f(splat_u_shade_, shade);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(n));
}

}  // namespace flowsculpt::render
