// What the studio remembers between runs (settings.hpp): applied at start, collected at exit.
#include <cstdio>

#include "app.hpp"

namespace flowsculpt::studio {

void apply_remembered(Options& o, const Settings& s) {
  if (s.window && !o.size_given) o.width = s.window->width, o.height = s.window->height;
  if (s.mode && !o.mode_given && o.scene.empty()) o.mode = *s.mode;  // a named scene shows its mode
}

namespace {
Settings::SketchLook sketch_look_of(const render::BillboardStyle& style) {
  return {style.look, style.exposure, style.fog.density, style.ground.on};
}
}  // namespace

void App::restore_settings(const Settings& s) {
  remembered_ = s;
  scene_look_ = modes_.shape.look();
  scene_sketch_look_ = sketch_look_of(modes_.sketch.style());
  if (s.window) window_.set_position(s.window->x, s.window->y);
  if (s.panel) show_panel_ = *s.panel;
  // The remembered looks when no scene is named; a named scene shows its own.
  if (!o_.scene.empty()) return;
  if (s.shape_look) modes_.shape.set_look(*s.shape_look);
  if (s.sketch_look) {
    render::BillboardStyle& style = modes_.sketch.style();
    style.look = s.sketch_look->style;
    style.exposure = s.sketch_look->exposure;
    style.fog.density = s.sketch_look->fog;
    style.ground.on = s.sketch_look->floor;
  }
}

Settings App::current_settings() const {
  Settings s;
  Settings::Window w;
  window_.geometry(w.x, w.y, w.width, w.height);
  if (w.width >= 320 && w.height >= 240) s.window = w;  // not a minimized window's
  s.mode = modes_.sketch_mode ? "sketch" : "shape";
  s.panel = show_panel_;
  // A look the scene came with is not a choice: the one remembered before stays.
  const core::Look2D look = modes_.shape.look();
  s.shape_look = look != scene_look_ ? std::optional(look) : remembered_.shape_look;
  const Settings::SketchLook sketch = sketch_look_of(modes_.sketch.style());
  s.sketch_look = sketch != scene_sketch_look_ ? std::optional(sketch) : remembered_.sketch_look;
  return s;
}

}  // namespace flowsculpt::studio
