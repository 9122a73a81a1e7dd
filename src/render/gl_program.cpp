#include "render/gl_program.hpp"

#include <epoxy/gl.h>

#include <algorithm>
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

}  // namespace flowsculpt::render
