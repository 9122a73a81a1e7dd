#pragma once
/// GLSL program building shared by the renderers: compile a vertex and a fragment shader, link
/// them, and report a failure as one line that names the renderer, the program and the stage,
/// with the driver's log folded onto that line. Needs a current GL 3.3 core context.
#include <string_view>

#include "core/error.hpp"

namespace flowsculpt::render {

/// The linked program's GL name, or an error like
///   "splat renderer: fill vertex shader does not compile: 0:3(1): error: ... | ..."
///   "billboard renderer: overlay program does not link: ..."
core::Result<unsigned> link_program(const char* vertex_src, const char* fragment_src,
                                    std::string_view owner, std::string_view name);

}  // namespace flowsculpt::render
