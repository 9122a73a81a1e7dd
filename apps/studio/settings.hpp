#pragma once
/// What the studio remembers between runs: $XDG_CONFIG_HOME/flowsculpt/studio.json (else
/// ~/.config/flowsculpt/studio.json) — the window's size and position, the mode on screen, the
/// settings panel shown or hidden, the Shape look and the Sketch look. Read before the window
/// opens, written atomically at a clean exit; a damaged file is one warning line and the
/// defaults. Every field is optional: what the file leaves out stays as the scene says.
/// --size and --mode win over the file; a scene named with --scene shows its own mode and
/// looks; a look is remembered when the person chose another than the scene's.
#include <optional>
#include <string>

#include "core/error.hpp"
#include "core/view.hpp"

namespace flowsculpt::studio {

struct Settings {
  struct Window {
    int x = 0, y = 0;               ///< top-left corner on the screen [screen px]
    int width = 1280, height = 720; ///< [screen px]
    bool operator==(const Window&) const = default;
  };
  struct SketchLook {
    core::SketchStyle style = core::SketchStyle::kGlow;
    float exposure = 1.0f;  ///< (0, 1000]
    float fog = 0.0f;       ///< fog density [1/m], 0..100
    bool floor = false;
    bool operator==(const SketchLook&) const = default;
  };
  std::optional<Window> window;
  std::optional<std::string> mode;  ///< "shape" or "sketch"
  std::optional<bool> panel;        ///< the settings panel is shown
  std::optional<core::Look2D> shape_look;
  std::optional<SketchLook> sketch_look;
  bool operator==(const Settings&) const = default;
};

/// $XDG_CONFIG_HOME/flowsculpt/studio.json ("" when neither XDG_CONFIG_HOME nor HOME is set).
std::string settings_path();

/// The settings in `path`: a missing file is no settings (no error). Error: one line,
/// "PATH:LINE:COL: FIELD: what".
core::Result<Settings> load_settings(const std::string& path);

/// `s` as the JSON that load_settings reads.
std::string settings_json(const Settings& s);

/// Writes `s` to `path` atomically, creating its folder.
core::Status save_settings(const std::string& path, const Settings& s);

}  // namespace flowsculpt::studio
