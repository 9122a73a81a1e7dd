#include "render/gl_program.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

namespace flowsculpt::render {

namespace {

/// A driver log on one line: trailing blanks dropped, line breaks as " | ".
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '\n') {
      out += " | ";
    } else if (c != '\r') {
      out += c;
    }
  }
  return out;
}

std::string prefix(std::string_view owner, std::string_view name) {
  return std::string(owner) + ": " + std::string(name);
}

/// The info log of shader or program `id` on one line: `get_iv` and `get_log` are
/// glGetShaderiv and glGetShaderInfoLog, or glGetProgramiv and glGetProgramInfoLog.
template <class GetIv, class GetLog>
std::string info_log(GLuint id, GetIv get_iv, GetLog get_log) {
  GLint len = 0;
  get_iv(id, GL_INFO_LOG_LENGTH, &len);
  std::string log(std::size_t(std::max(len, 1)), '\0');
  get_log(id, len, nullptr, log.data());
  log.resize(std::strlen(log.c_str()));
  return one_line(log);
}

core::Result<GLuint> compile(GLenum type, const char* src, std::string_view owner,
                             std::string_view name) {
  GLuint sh = glCreateShader(type);
  glShaderSource(sh, 1, &src, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return sh;
  const std::string log = info_log(sh, glGetShaderiv, glGetShaderInfoLog);
  glDeleteShader(sh);
  return core::Error{prefix(owner, name) + (type == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                     " shader does not compile: " + log};
}

}  // namespace

core::Result<unsigned> link_program(const char* vertex_src, const char* fragment_src,
                                    std::string_view owner, std::string_view name) {
  auto vs = compile(GL_VERTEX_SHADER, vertex_src, owner, name);
  if (!vs.ok()) return vs.error();
  auto fs = compile(GL_FRAGMENT_SHADER, fragment_src, owner, name);
  if (!fs.ok()) {
    glDeleteShader(vs.value());
    return fs.error();
  }
  GLuint prog = glCreateProgram();
  glAttachShader(prog, vs.value());
  glAttachShader(prog, fs.value());
  glLinkProgram(prog);
  glDetachShader(prog, vs.value());
  glDetachShader(prog, fs.value());
  glDeleteShader(vs.value());
  glDeleteShader(fs.value());
  GLint ok = 0;
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (ok == GL_TRUE) return prog;
  const std::string log = info_log(prog, glGetProgramiv, glGetProgramInfoLog);
  glDeleteProgram(prog);
  return core::Error{prefix(owner, name) + " program does not link: " + log};
}

const char* const kFullScreenTriangleVs = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

void draw_points(std::size_t count, std::size_t chunk) {
  const std::size_t step = chunk > 0 ? chunk : count;
  for (std::size_t first = 0; first < count; first += step) {
    glDrawArrays(GL_POINTS, GLint(first), GLsizei(std::min(step, count - first)));
    if (chunk > 0) {
      glFlush();
    }
  }
}

float srgb_to_linear(std::uint8_t v) {
  const float c = float(v) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

void stream_array_buffer(unsigned vbo, std::size_t bytes, const void* data) {
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), nullptr, GL_STREAM_DRAW);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), data);
}

const char* const kParticleInputs3D = R"(#version 330 core
layout(location = 0) in float a_x;
layout(location = 1) in float a_y;
layout(location = 2) in float a_z;
layout(location = 3) in vec4 a_color;
layout(location = 4) in uint a_flags;
)";

const char* const kSplatInputs2D = R"(#version 330 core
layout(location = 0) in vec2 a_corner;
layout(location = 1) in float a_x;
layout(location = 2) in float a_y;
layout(location = 3) in vec4 a_color;
uniform vec2 u_center;
uniform vec2 u_scale;
uniform vec2 u_px_to_ndc;
)";

void instance_attribute(unsigned location, unsigned vbo, int components, unsigned type) {
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, components, type, type == GL_FLOAT ? GL_FALSE : GL_TRUE, 0,
                        nullptr);
  glVertexAttribDivisor(location, 1);
}

void quad_corners_attribute(unsigned vbo) {
  constexpr std::array<float, 8> corners{-1.0f, -1.0f, 1.0f, -1.0f, -1.0f, 1.0f, 1.0f, 1.0f};
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof(corners), corners.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
}

core::Status gl_status(std::string_view owner, std::string_view what) {
  const GLenum err = glGetError();
  if (err == GL_NO_ERROR) return {};
  return core::Error{std::string(owner) + ": GL error " + std::to_string(err) + " while " +
                     std::string(what) + " (is an OpenGL 3.3 core context current?)"};
}

core::Status end_buffer_setup(std::string_view owner) {
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return gl_status(owner, "creating buffers");
}

bool attach_color_texture(unsigned fbo, unsigned texture, int w, int h, int internal_format,
                          unsigned format, unsigned type, int filter) {
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexImage2D(GL_TEXTURE_2D, 0, internal_format, w, h, 0, format, type, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  return glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
}

void begin_additive_pass(unsigned fbo, int w, int h) {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
  glViewport(0, 0, w, h);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_ONE, GL_ONE);
}

}  // namespace flowsculpt::render
