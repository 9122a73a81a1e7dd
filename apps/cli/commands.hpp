#pragma once
/// Subcommands of the flowsculpt command-line program.
#include <string>

namespace flowsculpt::cli {

struct RenderArgs {
  std::string commands;  ///< command stream to play, or empty
  bool show_controls = false;  ///< draw the control particles over the fluid
  std::string scene;
  int frames = -1;           ///< -1: the scene's duration × fps
  std::string out_dir;       ///< PNG frames go here (empty: none)
  std::string video;         ///< MP4 path (empty: none)
  std::string size;          ///< "WxH" (empty: the scene's view size)
  int threads = 0;           ///< 0: all cores
};
int run_render(const RenderArgs& args);

struct BenchArgs {
  std::string sizes = "5000,20000,100000";  ///< particle counts of the dam break
  std::string solver = "both";              ///< wcsph | dfsph | both
  std::string scenario = "dambreak";        ///< dambreak | heart
  int threads = 0;
  bool reference = true;  ///< also run the scalar path and 1 thread at the first size
  std::string json;       ///< optional machine-readable output
};
int run_bench(const BenchArgs& args);

}  // namespace flowsculpt::cli
