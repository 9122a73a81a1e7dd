#pragma once
/// GLSL program building shared by the renderers: compile a vertex and a fragment shader, link
/// them, and report a failure as one line that names the renderer, the program and the stage,
/// with the driver's log folded onto that line. Needs a current GL 3.3 core context.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"

namespace flowsculpt::render {

/// The linked program's GL name, or an error like
///   "splat renderer: fill vertex shader does not compile: 0:3(1): error: ... | ..."
///   "billboard renderer: overlay program does not link: ..."
core::Result<unsigned> link_program(const char* vertex_src, const char* fragment_src,
                                    std::string_view owner, std::string_view name);

/// Vertex shader of a full-screen pass: one triangle covering the viewport from gl_VertexID
/// alone (draw 3 vertices with any vertex array bound).
extern const char* const kFullScreenTriangleVs;

/// "#version 330 core" and the inputs of a vertex shader over the 3D sketch's SoA arrays
/// (attributes 0–4: a_x, a_y, a_z, a_color, a_flags); the shader's own code follows.
extern const char* const kParticleInputs3D;
/// "#version 330 core" and the inputs of an instanced 2D splat (attributes 0–3: a_corner, the
/// quad corner of quad_corners_attribute(), then per instance a_x, a_y, a_color) with the
/// uniforms that place it: u_center, u_scale (world → clip), u_px_to_ndc.
extern const char* const kSplatInputs2D;

/// glDrawArrays(GL_POINTS, 0, count), in chunks of `chunk` points with a glFlush after each
/// when chunk > 0: a software rasterizer (llvmpipe) bins a whole draw before its threads start
/// shading, so flushing lets them shade one chunk while the next one is binned.
void draw_points(std::size_t count, std::size_t chunk);

/// sRGB 8-bit value → linear 0..1 (IEC 61966-2-1), as the shaders decode it.
float srgb_to_linear(std::uint8_t v);
/// A byte offset into the bound vertex buffer, in the pointer type GL's API wants.
inline const void* gl_offset(std::size_t bytes) {
  return reinterpret_cast<const void*>(bytes);  // NOLINT(performance-no-int-to-ptr)
}

/// Streams `bytes` from `data` into the array buffer `vbo` (left bound), orphaning the
/// previous storage so that the driver need not wait for draws still reading it.
void stream_array_buffer(unsigned vbo, std::size_t bytes, const void* data);

/// Makes the buffer `vbo` vertex attribute `location` of the bound vertex array, one value of
/// `components` × `type` per instance (divisor 1); integer types are normalized to 0..1.
void instance_attribute(unsigned location, unsigned vbo, int components, unsigned type);

/// Fills `vbo` with the four corners (±1, ±1) of a triangle-strip quad and makes it attribute 0
/// (two floats per vertex) of the bound vertex array: the shape every instanced splat draws.
void quad_corners_attribute(unsigned vbo);

/// OK, or "<owner>: GL error N while <what> (is an OpenGL 3.3 core context current?)" for the
/// oldest pending GL error.
core::Status gl_status(std::string_view owner, std::string_view what);

/// The end of a renderer's buffer set-up: unbinds the vertex array and the array buffer, then
/// gl_status(owner, "creating buffers").
core::Status end_buffer_setup(std::string_view owner);

/// Binds `fbo` for drawing over a `w` × `h` viewport, clears it to transparent black and
/// blends additively (ONE, ONE): how the renderers splat a field into a texture.
void begin_additive_pass(unsigned fbo, int w, int h);

/// Gives `texture` storage of `w` × `h` texels (`internal_format`, from `format` and `type`;
/// no data), `filter` (GL_LINEAR or GL_NEAREST) and clamped edges, and attaches it as colour 0
/// of `fbo`. Leaves the texture bound and `fbo` bound for drawing (the read binding as it was);
/// false when the driver cannot render into it (so far: more attachments may follow).
bool attach_color_texture(unsigned fbo, unsigned texture, int w, int h, int internal_format,
                          unsigned format, unsigned type, int filter);

}  // namespace flowsculpt::render
