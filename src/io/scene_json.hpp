#pragma once
/// Scene files: a strict JSON format for a 2D liquid scene plus how to look at it and for how
/// long to render it (docs/scene-format.md documents every key, unit, range and default).
///
/// Every error is one line that names the place and the field, e.g.
///   scenes/x.json:12:5: physics.viscosity: must be in [0, 1], got 3
/// Lines and columns are 1-based; a column counts Unicode code points (a tab counts as one).
/// The parser is a small strict RFC 8259 parser of its own (nlohmann::json 3.11 reports no
/// positions for keys and values); it never throws and never crashes, whatever the input.
#include <cstddef>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include <memory>

#include "core/view.hpp"
#include "io/png.hpp"
#include "sph2d/scene.hpp"
#include "sph2d/shape.hpp"

namespace flowsculpt::io {

/// A scene as stored in a file: the engine-side scene, the camera and a default length.
struct SceneFile {
  sph2d::SceneDesc scene;  ///< what is simulated
  core::View2D view;       ///< how it is looked at and written out
  /// The shape-design operators' parameters ("shape"; rows of sph2d::shape_params()).
  sph2d::ShapeParams shape;
  float duration = 3.0f;   ///< seconds of simulated time for a default render, (0, 3600]
  /// Where it came from: the path given to load_scene() or the name given to parse_scene().
  /// Not stored in the file itself.
  std::string path;
  /// The pixels of view.backdrop's image (Backdrop::Kind::kImage), as load_scene() read them
  /// (RGBA8, straight alpha); null otherwise and after parse_scene(), which reads no file.
  std::shared_ptr<const Image> background_image;
};

/// The largest scene file accepted [bytes] (16 MiB).
inline constexpr std::size_t kMaxSceneFileBytes = std::size_t{16} << 20;
/// The deepest nesting of arrays and objects accepted.
inline constexpr int kMaxSceneJsonDepth = 64;
/// The most JSON values (numbers, strings, arrays, ...) one file may hold; bounds memory.
inline constexpr std::size_t kMaxSceneJsonValues = std::size_t{1} << 20;

/// Reads and validates the scene file at `path` (at most kMaxSceneFileBytes), and the image of
/// an image background (relative to the scene file's folder). Errors name the file as given,
/// e.g. "scenes/x.json: cannot open file: No such file or directory", or
/// "scenes/x.json:9:28: view.background.image: cannot read image "sky.png": 'scenes/sky.png':
/// cannot open file (No such file or directory)".
core::Result<SceneFile> load_scene(const std::string& path);

/// Parses and validates scene JSON from memory; an image background's file is named, not read. `name_for_errors` starts every error message
/// and becomes SceneFile::path. Also runs sph2d::validate() on the result; its error is
/// reported as "NAME: <its message>". Never throws.
core::Result<SceneFile> parse_scene(std::string_view text, const std::string& name_for_errors);

/// Writes a scene as pretty-printed JSON with every field explicit, so that
/// parse_scene(to_json(s), s.path) reproduces s field by field (floats are written in their
/// shortest round-trip form). Stripes are written only when enabled; SceneFile::path is not
/// written. Non-finite numbers become null (which parse_scene() then rejects).
std::string to_json(const SceneFile& file);

/// Saves to_json(file) to `path` atomically: writes "<path>.tmp.<pid>", flushes and fsyncs
/// it, then renames it over `path`; on failure `path` is left as it was.
core::Status save_scene(const std::string& path, const SceneFile& file);

}  // namespace flowsculpt::io
