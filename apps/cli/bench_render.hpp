#pragma once
/// `flowsculpt bench --scenario render`: milliseconds per frame of the renderers, offscreen
/// (llvmpipe without a GPU), each frame read back so that the GPU work is in the time. The 2D
/// rows live in bench_render.cpp; the 3D rows (bench_render3d.cpp) use the same timing and
/// table helpers below so that both halves print one table.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/gl_context_egl.hpp"

namespace flowsculpt::cli {

/// One measured configuration.
struct RenderRow {
  std::string what;  ///< e.g. "2D stripes (splats)", "2D water"
  std::size_t particles = 0;
  int width = 0, height = 0;  ///< framebuffer [px]
  int frames = 0;             ///< timed frames
  double ms_per_frame = 0;    ///< wall time per frame incl. glFinish + readback [ms]
  double baseline_ms = 0;     ///< the row this one is compared with (0: none)
};

/// Draws `warmup` untimed frames, then times `frames` frames of draw() + ctx.read_rgba()
/// (which waits for the GPU); returns ms per frame.
double time_frames(render::OffscreenContext& ctx, int warmup, int frames,
                   const std::function<void()>& draw, std::vector<std::uint8_t>& readback);

/// The table: a header line, then one line per row ("× base" when baseline_ms > 0).
void print_render_header();
void print_render_row(const RenderRow& row);

}  // namespace flowsculpt::cli
