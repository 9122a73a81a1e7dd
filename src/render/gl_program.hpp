#pragma once
/// GLSL program building shared by the renderers: compile a vertex and a fragment shader, link
/// them, and report a failure as one line that names the renderer, the program and the stage,
/// with the driver's log folded onto that line. Needs a current GL 3.3 core context.
#include <cstddef>
#include <string_view>

#include "core/error.hpp"

namespace flowsculpt::render {

/// The linked program's GL name, or an error like
///   "splat renderer: fill vertex shader does not compile: 0:3(1): error: ... | ..."
///   "billboard renderer: overlay program does not link: ..."
core::Result<unsigned> link_program(const char* vertex_src, const char* fragment_src,
                                    std::string_view owner, std::string_view name);

/// A byte offset into the bound vertex buffer, in the pointer type GL's API wants.
inline const void* gl_offset(std::size_t bytes) {
  return reinterpret_cast<const void*>(bytes);  // NOLINT(performance-no-int-to-ptr)
}

/// Streams `bytes` from `data` into the array buffer `vbo` (left bound), orphaning the
/// previous storage so that the driver need not wait for draws still reading it.
void stream_array_buffer(unsigned vbo, std::size_t bytes, const void* data);

}  // namespace flowsculpt::render
