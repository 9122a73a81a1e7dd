#pragma once
/// Sketch scene files: a 3D sketch of seed 001 — its engine settings, a preset, the Command
/// stream that draws it and how to look at it — in the same strict JSON dialect and with the
/// same one-line errors as the 2D scene files (docs/scene-format.md, "Sketch scenes").
///   scenes/x.json:9:17: sketch.cell_size: must be in (0, 10] m, got -1
/// A file is a sketch scene when its top level has a "sketch" object; everything else is a
/// 2D liquid scene (scene_json.hpp).
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "core/math.hpp"
#include "core/view.hpp"

namespace flowsculpt::io {

struct SketchSceneFile {
  std::string name;  ///< free text
  /// "sketch" section.
  core::Box3 volume{{-1.0f, 0.0f, -1.0f}, {1.0f, 2.0f, 1.0f}};  ///< interaction volume [m]
  float cell_size = 0.1f;          ///< interaction grid cell [m], (0, 10]
  std::uint32_t capacity = 2'000'000;  ///< most particles, 1..50'000'000
  std::uint64_t seed = 1;          ///< brush random stream
  std::string preset;              ///< preset name (presets/<name>.json) or "" for defaults
  std::string commands;            ///< Command stream path, relative to the scene file's folder
  core::View3D view;               ///< camera and output
  float duration = 8.0f;           ///< seconds of simulated time for a default render, (0, 3600]
  /// Where it came from (not stored in the file).
  std::string path;
};

/// True when `text` parses as JSON whose top level is an object with a "sketch" key (used to
/// pick the reader; malformed text gives false and the 2D reader reports the error).
bool is_sketch_scene_text(std::string_view text);

/// Reads and validates a sketch scene. Errors name the file, line, column and field.
core::Result<SketchSceneFile> load_sketch_scene(const std::string& path);
core::Result<SketchSceneFile> parse_sketch_scene(std::string_view text,
                                                 const std::string& name_for_errors);

/// Pretty-printed JSON with every field explicit; parse_sketch_scene(to_json(f)) == f.
std::string to_json(const SketchSceneFile& file);

}  // namespace flowsculpt::io
