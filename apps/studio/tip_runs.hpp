#pragma once
/// The tiny runs behind the studio's visual tooltips (tip_preview.hpp draws them): while a
/// preset or a setting is hovered, a small 3D sketch or 2D liquid with that preset or value
/// plays one short scripted gesture and starts again every kTipLoopSeconds. No GL and no
/// ImGui here, so test_tip_runs checks headless that the two values of each setting give two
/// different runs.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"
#include "core/frame_view.hpp"
#include "core/noncopyable.hpp"
#include "core/param_table.hpp"
#include "core/view.hpp"
#include "session/player.hpp"
#include "sketch3d/preset.hpp"
#include "sketch3d/sketch.hpp"
#include "sph2d/params.hpp"
#include "sph2d/shape.hpp"

namespace flowsculpt::studio {

/// The two values a setting's preview shows side by side. A toggle: off and on. A
/// logarithmic slider (its range spans decades, whose ends are extremes nobody paints with):
/// a tenth and ten times the current value, or for a current 0 (often "automatic") 0 and
/// 100 steps (−100 and +100 steps when the range is signed). A linear slider: its range's
/// ends (an open lower end just inside, as the slider). Both always in the row's range.
struct PreviewPair {
  float low = 0.0f, high = 0.0f;
};
PreviewPair preview_values(const core::ParamInfo& p, float current);

/// Simulated seconds a preview plays before it starts again.
inline constexpr double kTipLoopSeconds = 4.0;
/// The most particles one 3D preview holds (its engine's capacity): the brush lays no more.
inline constexpr std::size_t kTipSketchParticles = 5000;
/// The 3D preview's stroke is about this long [m] (its Hermite curve); its density is capped so that it
/// fits kTipSketchParticles (n = f³·length, [seed001 §4.2]).
inline constexpr float kTipStrokeLength = 0.85f;

/// What both runs share: a script played into an engine from its start state by a
/// session::Player, in the calling thread with one OpenMP thread, and from the start again
/// once kTipLoopSeconds are played.
class TipLoop : core::NonCopyable {
 public:
  virtual ~TipLoop() = default;
  /// Advances by `seconds` of simulated time (to the nearest whole step of an engine with
  /// fixed steps); once kTipLoopSeconds are played it starts again from the same state.
  void advance(double seconds);
  /// Simulated seconds since the loop last started.
  double elapsed() const { return elapsed_; }

 protected:
  /// `step`: the engine's fixed step [s] (0: it advances to any time).
  TipLoop(std::vector<core::Command> script, double step) : script_(std::move(script)), step_(step) {}
  /// Puts the engine back to its start state; a Player of script() into it.
  virtual session::Player rewind() = 0;
  /// Starts the loop (the derived constructor, once its engine is built).
  void begin();
  const std::vector<core::Command>& script() const { return script_; }

 private:
  std::vector<core::Command> script_;
  double step_;
  std::optional<session::Player> player_;
  double elapsed_ = 0.0;
};

/// A tiny 3D sketch ([seed001 §4.2]–[seed001 §4.5]) in a 1 m cube: one S-shaped stroke across
/// the view in the first 0.7 s, then what the focused setting acts through — the hand sphere
/// sweeping through the paint (tools_hand_*), a blow from the left (tools_blow_*), the eraser
/// along the stroke (tools_eraser_radius); settling is switched on for the settling time.
class SketchTipRun : public TipLoop {
 public:
  /// `settings`: the mode's or a preset's; `focus`: the hovered row's name ("" for a preset).
  /// Fails when the settings are invalid (the message of Sketch::create).
  static core::Result<std::unique_ptr<SketchTipRun>> create(sketch3d::Preset settings,
                                                            std::string_view focus);
  const sketch3d::Sketch& sketch() const { return live_; }
  core::ParticleView3D view() const { return live_.view(); }
  /// Where the preview is looked at from (target, distance, field of view; 160 × 120 px).
  static core::View3D camera();

 private:
  SketchTipRun(sketch3d::Sketch start, std::vector<core::Command> script);
  session::Player rewind() override;

  sketch3d::Sketch start_, live_;
};

/// A tiny 2D liquid ([seed000 §4]) of about 250 particles in a 1 × 0.75 m tank: a layer on the
/// floor under a control stroke that attracts it ([seed000 eq.2]), and by the hovered row's
/// group also scales it (Scaling), streams along it (Flow), or instead a blow from the left
/// (Blowing) or a dam break (Liquid: viscosity and gravity; a weightless liquid's thickness
/// falls under the Earth's gravity, or nothing would move).
class LiquidTipRun : public TipLoop {
 public:
  /// `params`, `physics`: the mode's (with the hovered value set); `focus`: the hovered row's
  /// name (sph2d::shape_params()).
  static std::unique_ptr<LiquidTipRun> create(const sph2d::ShapeParams& params,
                                              sph2d::Physics physics, std::string_view focus);
  const sph2d::ShapeEngine& engine() const { return engine_; }
  /// The tank, seen whole (splats as the stripes look draws them).
  static core::View2D view();

 private:
  LiquidTipRun(const sph2d::SceneDesc& scene, const sph2d::ShapeParams& params,
               std::vector<core::Command> script);
  session::Player rewind() override;

  sph2d::ShapeEngine engine_;
  sph2d::ShapeEngine::Snapshot start_;
};

}  // namespace flowsculpt::studio
