#pragma once
/// Visual tooltips (docs/studio.md, "Tooltips"): hovering a Sketch preset or setting, or a Shape
/// setting, shows a live picture above the tooltip's text — a tiny run (tip_runs.hpp) with
/// that preset, or with the setting at the two values of preview_values() side by side,
/// rendered offscreen by the modes' own renderers into 160 × 120 textures and shown with
/// ImGui::Image. Cheap by construction: a few thousand 3D or a few hundred 2D particles per
/// picture, advanced a fixed step per UI frame only while the tooltip is open, rebuilt when
/// the hovered item changes or the tooltip opens again, and nothing when none is open.
///
/// Test hook: with FLOWSCULPT_STUDIO_TIP_REPORT=FILE in the environment, every UI frame that a
/// tooltip shows pictures writes one line to FILE (atomically): "NAME n X0 Y0 X1 Y1 ... tip X0
/// Y0 X1 Y1 t SECONDS", the hovered row's name (or "preset:NAME"), the number of pictures,
/// each picture's rectangle and the tooltip window's in framebuffer pixels, and how far the
/// run has played since its loop started (simulated seconds).
#include <array>
#include <functional>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "core/noncopyable.hpp"
#include "render/billboard_renderer.hpp"
#include "render/splat_renderer.hpp"
#include "sketch3d/sketch.hpp"
#include "tip_runs.hpp"

namespace flowsculpt::studio {

/// One picture [px] (the texture; on screen it scales with the menus' content scale).
inline constexpr int kTipW = 160, kTipH = 120;

/// The pictures of a tooltip: two offscreen frames (each an RGBA8 texture in its own
/// framebuffer), made at the first use. Needs the window's GL context for every call and for
/// destruction (the modes own one each and go before the window).
class TipPictures : core::NonCopyable {
 public:
  TipPictures();
  ~TipPictures();
  /// True when the tooltip now shows another item than in the last UI frame, or had closed:
  /// its run is to be built again.
  bool changed(const std::string& key);
  /// The framebuffers and `init_renderer`'s renderer, made at the first call; false (and
  /// error() says why, shown in the tooltip) when either fails.
  bool ready(const std::function<core::Status()>& init_renderer);
  const std::string& error() const { return error_; }
  /// Draws picture k (0 or 1): `draw(w, h)` into its framebuffer, then the framebuffer and
  /// viewport that were bound before.
  void render(int k, const std::function<void(int w, int h)>& draw);
  /// In the open tooltip: the first `n` pictures side by side, each with its caption under it
  /// (`name` and `seconds` played: the test hook's).
  void show(int n, const std::array<std::string, 2>& captions, const std::string& name, double seconds);

 private:
  void report(int n, const std::string& name, double seconds);

  std::array<unsigned, 2> fbo_{}, tex_{};
  bool tried_ = false;
  std::string error_;
  std::string key_;
  int last_frame_ = -2;  ///< ImGui's frame count when the tooltip last showed a picture
  std::string report_path_;
  std::array<float, 8> rects_{};  ///< the pictures' rectangles on screen this frame [UI px]
};

/// The Sketch mode's tooltip pictures: the 3D preview of a setting or a preset.
class SketchTipPreview : core::NonCopyable {
 public:
  /// In an open tooltip: the run with `settings` and row `p` at each of its two preview values,
  /// drawn in `style` (the mode's look; no floor, no image behind).
  void setting(const sketch3d::FloatParam& p, const sketch3d::Preset& settings,
               const render::BillboardStyle& style);
  /// In an open tooltip: the run with preset `name` (read by `loader` when it changes).
  /// Returns the preset's description ("" when it has none; why not when it does not load).
  std::string preset(const std::string& name, const sketch3d::PresetLoader& loader,
                     const render::BillboardStyle& style);

 private:
  void draw(int n, const render::BillboardStyle& style, const std::string& name);

  TipPictures pictures_;
  render::BillboardRenderer renderer_;
  std::array<std::unique_ptr<SketchTipRun>, 2> runs_;
  std::array<std::string, 2> captions_;
  std::string preset_text_;
};

/// The Shape mode's tooltip pictures: the 2D preview of a setting.
class LiquidTipPreview : core::NonCopyable {
 public:
  /// In an open tooltip: the run with `params`, `physics` and row `p` at its two preview values.
  void setting(const sph2d::ShapeParam& p, const sph2d::ShapeParams& params,
               const sph2d::Physics& physics);

 private:
  TipPictures pictures_;
  render::SplatRenderer2D renderer_;
  std::array<std::unique_ptr<LiquidTipRun>, 2> runs_;
  std::array<std::string, 2> captions_;
  std::vector<float> cx_, cy_;
  std::vector<std::uint32_t> crgba_;
};

}  // namespace flowsculpt::studio
