#pragma once
/// Sketch scene files: a 3D sketch of seed 001 — its engine settings, a preset, the Command
/// stream that draws it and how to look at it — in the same strict JSON dialect and with the
/// same one-line errors as the 2D scene files (docs/scene-format.md, "Sketch scenes").
///   scenes/x.json:9:17: sketch.cell_size: must be in (0, 10] m, got -1
/// A file is a sketch scene when its top level has a "sketch" object; everything else is a
/// 2D liquid scene (scene_json.hpp).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/math.hpp"
#include "core/view.hpp"
#include "io/png.hpp"
#include "sketch3d/sketch.hpp"

namespace flowsculpt::io {

struct SketchSceneFile {
  std::string name;  ///< free text
  /// "sketch" section.
  core::Box3 volume{{-1.0f, 0.0f, -1.0f}, {1.0f, 2.0f, 1.0f}};  ///< interaction volume [m]
  float cell_size = 0.1f;              ///< interaction grid cell [m], (0, 10]
  std::uint32_t capacity = 2'000'000;  ///< most particles, 1..50'000'000
  std::uint64_t seed = 1;              ///< brush random stream, 0..2^53
  std::string preset;     ///< preset name (presets/<name>.json), [a-z_][a-z0-9_-]*, ≤ 64 chars;
                          ///< "" for the defaults (null or absent in the file)
  std::string commands;   ///< Command stream path as written: relative to the scene file's
                          ///< folder or absolute, ≤ 4096 bytes, no NUL; "" for none (null/absent)
  core::View3D view;      ///< camera and output
  float duration = 8.0f;  ///< seconds of simulated time for a default render, (0, 3600]
  /// Where it came from (not stored in the file).
  std::string path;
  /// The pixels of view.backdrop's image (Backdrop::Kind::kImage), as load_sketch_scene()
  /// read them (RGBA8, straight alpha), like SceneFile::background_image; null otherwise and
  /// after parse_sketch_scene(), which reads no file. == compares it by pointer.
  std::shared_ptr<const Image> background_image;

  bool operator==(const SketchSceneFile&) const = default;
};

/// Bounds of the format (docs/scene-format.md, "Sketch scenes"). The file size, nesting and
/// value count limits are those of the 2D scene files (kMaxSceneFileBytes, ... in
/// scene_json.hpp).
inline constexpr double kMaxSketchCoordinate = 1.0e4;  ///< |sketch.volume|, |view.target| [m]
inline constexpr double kMaxSketchCellSize = 10.0;     ///< sketch.cell_size [m]
inline constexpr std::uint32_t kMaxSketchCapacity = 50'000'000;          ///< sketch.capacity
inline constexpr std::uint64_t kMaxSketchSeed = std::uint64_t{1} << 53;  ///< sketch.seed
inline constexpr std::size_t kMaxSketchPresetName = 64;                  ///< bytes of sketch.preset
inline constexpr std::size_t kMaxSketchCommandsPath = 4096;  ///< bytes of sketch.commands

/// True when `text` parses as JSON whose top level is an object with a "sketch" key (used to
/// pick the reader; malformed text gives false and the 2D reader reports the error).
bool is_sketch_scene_text(std::string_view text);

/// Reads and validates a sketch scene (at most kMaxSceneFileBytes), and the image of an image
/// background (relative to the scene file's folder), as load_scene() does. Errors name the
/// file, line, column and field, and read like load_scene()'s
/// ("x.json: cannot open file: No such file or directory", "x.json:14:29:
/// view.background.image: cannot read image \"sky.png\": ..."). Never throws.
core::Result<SketchSceneFile> load_sketch_scene(const std::string& path);
/// The same from memory; an image background's file is named, not read. `name_for_errors`
/// starts every message and becomes SketchSceneFile::path. The top level must hold "sketch";
/// every other key is optional.
core::Result<SketchSceneFile> parse_sketch_scene(std::string_view text,
                                                 const std::string& name_for_errors);

/// Pretty-printed JSON with every field explicit (preset and commands "" as null, floats in
/// their shortest round-trip form): parse_sketch_scene(to_json(f), f.path) == f field by
/// field. SketchSceneFile::path and background_image are not written (the image's file name is).
std::string to_json(const SketchSceneFile& file);

/// Loads preset NAME from the first of `dirs` that holds NAME.json (io::load_preset); the
/// error names the folders searched.
sketch3d::PresetLoader preset_loader(std::vector<std::string> dirs);

/// The Sketch a scene file describes: its volume, cell size, capacity and seed, its preset
/// (by `loader`, which the sketch keeps for preset Commands). Errors name the preset.
core::Result<sketch3d::Sketch> create_sketch(const SketchSceneFile& file,
                                             const sketch3d::PresetLoader& loader);

}  // namespace flowsculpt::io
