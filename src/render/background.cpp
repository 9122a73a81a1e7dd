#include "render/background.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <string>
#include <vector>

#include "render/gl_program.hpp"

namespace flowsculpt::render {

namespace {

// A triangle covering the viewport, from gl_VertexID alone.
constexpr const char* kVs = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

// Mode 1: vertical gradient in sRGB values, dithered by interleaved gradient noise (Jimenez
// 2014) so that 8 bits do not band; mode 2: the premultiplied image, cover-fit by u_uv.
constexpr const char* kFs = R"(#version 330 core
uniform int u_mode;
uniform vec2 u_size;     // framebuffer [px]
uniform vec4 u_top;      // straight sRGB
uniform vec4 u_bottom;
uniform vec4 u_uv;       // u0, v0, u1, v1 of the visible part, v = 0 the image's top row
uniform sampler2D u_image;
out vec4 o_color;
void main() {
  vec2 f = gl_FragCoord.xy / u_size;  // 0 at the bottom-left corner, 1 at the top-right
  if (u_mode == 1) {
    vec4 c = mix(u_bottom, u_top, f.y);
    float n = fract(52.9829189 * fract(dot(floor(gl_FragCoord.xy), vec2(0.06711056, 0.00583715))));
    c.rgb = clamp(c.rgb + (n - 0.5) / 255.0, 0.0, 1.0);
    o_color = vec4(c.rgb * c.a, c.a);
  } else {
    o_color = texture(u_image, vec2(mix(u_uv.x, u_uv.z, f.x), mix(u_uv.w, u_uv.y, f.y)));
  }
}
)";

void set_color(int location, core::Rgba8 c) {
  glUniform4f(location, float(c.r) / 255.0f, float(c.g) / 255.0f, float(c.b) / 255.0f,
              float(c.a) / 255.0f);
}

}  // namespace

std::array<float, 4> cover_fit(int image_w, int image_h, int frame_w, int frame_h) {
  const double image_aspect = double(image_w) / double(image_h);
  const double frame_aspect = double(frame_w) / double(frame_h);
  if (image_aspect > frame_aspect) {  // wider than the frame: crop left and right
    const auto half = float(0.5 * frame_aspect / image_aspect);
    return {0.5f - half, 0.0f, 0.5f + half, 1.0f};
  }
  const auto half = float(0.5 * image_aspect / frame_aspect);  // taller: crop top and bottom
  return {0.0f, 0.5f - half, 1.0f, 0.5f + half};
}

BackgroundPass::~BackgroundPass() { release(); }

void BackgroundPass::release() {
  if (program_ != 0) glDeleteProgram(program_);
  if (vao_ != 0) glDeleteVertexArrays(1, &vao_);
  if (texture_ != 0) glDeleteTextures(1, &texture_);
  program_ = vao_ = texture_ = 0;
  image_w_ = image_h_ = 0;
}

core::Status BackgroundPass::init() {
  release();
  auto program = link_program(kVs, kFs, "background", "background");
  if (!program.ok()) return program.error();
  program_ = program.value();
  u_mode_ = glGetUniformLocation(program_, "u_mode");
  u_size_ = glGetUniformLocation(program_, "u_size");
  u_top_ = glGetUniformLocation(program_, "u_top");
  u_bottom_ = glGetUniformLocation(program_, "u_bottom");
  u_uv_ = glGetUniformLocation(program_, "u_uv");
  u_image_ = glGetUniformLocation(program_, "u_image");
  glGenVertexArrays(1, &vao_);
  glGenTextures(1, &texture_);
  if (auto st = gl_status("background", "creating it"); !st.ok()) {
    release();
    return st;
  }
  return {};
}

core::Status BackgroundPass::set_image(int w, int h, std::span<const std::uint8_t> rgba) {
  image_w_ = image_h_ = 0;
  if (rgba.empty()) return {};
  if (w <= 0 || h <= 0 || rgba.size() != std::size_t(w) * std::size_t(h) * 4)
    return core::Error{"background image: " + std::to_string(rgba.size()) + " bytes for " +
                       std::to_string(w) + "x" + std::to_string(h) + " RGBA"};
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (w > max_size || h > max_size)
    return core::Error{"background image: " + std::to_string(w) + "x" + std::to_string(h) +
                       " px is larger than this OpenGL's textures (" + std::to_string(max_size) +
                       " per side)"};
  // Premultiplied before filtering, so that transparent texels do not bleed their colour.
  std::vector<std::uint8_t> premultiplied(rgba.begin(), rgba.end());
  for (std::size_t i = 0; i < premultiplied.size(); i += 4) {
    const unsigned a = premultiplied[i + 3];
    for (std::size_t k = 0; k < 3; ++k)
      premultiplied[i + k] = std::uint8_t((premultiplied[i + k] * a + 127u) / 255u);
  }
  while (glGetError() != GL_NO_ERROR) {
  }
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               premultiplied.data());
  glGenerateMipmap(GL_TEXTURE_2D);  // photos are mostly shown smaller than they are
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  if (GLenum err = glGetError(); err != GL_NO_ERROR)
    return core::Error{"background image: GL error " + std::to_string(err) + " uploading " +
                       std::to_string(w) + "x" + std::to_string(h) + " px"};
  image_w_ = w, image_h_ = h;
  return {};
}

void BackgroundPass::draw(core::Rgba8 color, const core::Backdrop& backdrop, int fb_width,
                          int fb_height) {
  FS_ASSERT(program_ != 0, "BackgroundPass::draw before a successful init()");
  glViewport(0, 0, fb_width, fb_height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_SCISSOR_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  const float a = float(color.a) / 255.0f;
  glClearColor(float(color.r) / 255.0f * a, float(color.g) / 255.0f * a,
               float(color.b) / 255.0f * a, a);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied over
  const bool gradient = backdrop.kind == core::Backdrop::Kind::kGradient;
  const bool image = backdrop.kind == core::Backdrop::Kind::kImage && has_image();
  if (!gradient && !image) return;
  glUseProgram(program_);
  glUniform1i(u_mode_, gradient ? 1 : 2);
  glUniform2f(u_size_, float(fb_width), float(fb_height));
  if (gradient) {
    glDisable(GL_BLEND);  // replaces the clear colour
    set_color(u_top_, color);
    set_color(u_bottom_, backdrop.bottom);
  } else {
    const std::array<float, 4> uv = cover_fit(image_w_, image_h_, fb_width, fb_height);
    glUniform4f(u_uv_, uv[0], uv[1], uv[2], uv[3]);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glUniform1i(u_image_, 0);
  }
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glUseProgram(0);
  glEnable(GL_BLEND);
}

}  // namespace flowsculpt::render
