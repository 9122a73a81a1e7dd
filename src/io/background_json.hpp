#pragma once
/// The "view.background" value of both scene file kinds (2D scenes, scene_json.hpp; 3D sketch
/// scenes, sketch_scene.hpp): a colour, a vertical gradient {"top", "bottom"} or an image
/// {"image", "color"} (core::Backdrop; docs/scene-format.md, "background"). One reader and one
/// writer, so that both files spell it alike and give the same errors.
#include <filesystem>
#include <memory>
#include <string>

#include "core/json_reader.hpp"
#include "core/math.hpp"
#include "core/view.hpp"
#include "io/png.hpp"

namespace flowsculpt::io {

/// What a load (not a parse from memory) adds to reading a background: the folder that a
/// relative image path starts from (the scene file's) and where the decoded image goes.
struct BackgroundFiles {
  std::filesystem::path dir;
  std::shared_ptr<const Image>* image = nullptr;  ///< set to the image read, never null here
};

/// Reads the background value `n` (at `field`, e.g. "view.background") into `color` (the
/// plain colour, a gradient's top colour, or the colour under an image's transparent parts)
/// and `backdrop`. With `files`, an image's file is read (relative to files->dir) into
/// *files->image; null reads no file. Throws core::json::Failure (caught by the reader's
/// json::read_document()) naming the field, e.g. "view.background.image: cannot read image
/// \"sky.png\": 'scenes/sky.png': cannot open file (No such file or directory)".
void read_background(const core::json::Node& n, const std::string& field, core::Rgba8& color,
                     core::Backdrop& backdrop, const BackgroundFiles* files);

/// The background as read_background() reads it back: "#rrggbb[aa]", {"top": …, "bottom": …}
/// or {"image": "…", "color": …}.
std::string background_json(core::Rgba8 color, const core::Backdrop& backdrop);

}  // namespace flowsculpt::io
