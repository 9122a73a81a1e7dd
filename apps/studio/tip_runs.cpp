// The tiny runs behind the visual tooltips (tip_runs.hpp).
#include "tip_runs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "core/parallel.hpp"

namespace flowsculpt::studio {

using core::Command;
using core::CommandKind;
using core::Vec3;

namespace {
/// A current value of 0 on a logarithmic slider is compared with this many steps.
constexpr float kStepsFromZero = 250.0f;
/// The 3D preview's cube [m] and the plane its stroke is drawn in (z = 0).
constexpr core::Box3 kCube{{-0.5f, 0.0f, -0.5f}, {0.5f, 1.0f, 0.5f}};
constexpr float kCubeCell = 0.05f;
/// When the gesture after the stroke starts [s].
constexpr double kToolStart = 1.0;

/// The engines' OpenMP teams of the calling thread (the UI's) set to one thread while it
/// lives: a preview is too small to share out, and a team of two on a busy machine waits for
/// each other at every phase (measured: 16 times slower under load). Results do not depend on
/// the thread count (core/parallel.hpp); other threads keep theirs.
class OneThread : core::NonCopyable {
 public:
  OneThread() : before_(core::thread_count()) { core::set_thread_count(1); }
  ~OneThread() { core::set_thread_count(before_); }

 private:
  int before_;
};

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

/// The stroke: 13 tip samples over 0.6 s along an S across the view, pointing into it.
Vec3 stroke_point(int k) {
  const float u = float(k) / 12.0f;
  return {-0.3f + 0.6f * u, 0.5f + 0.1f * std::sin(2.0f * std::numbers::pi_v<float> * u), 0.0f};
}

std::vector<Command> sketch_script(std::string_view focus) {
  std::vector<Command> s;
  for (int k = 0; k <= 12; ++k)
    s.push_back({.t = 0.05 + 0.05 * k, .kind = k ? CommandKind::kBrushExtend : CommandKind::kBrushBegin,
                 .position = stroke_point(k), .direction = {0.0f, 0.0f, -1.0f}});
  s.push_back({.t = 0.7, .kind = CommandKind::kBrushEnd});
  if (starts_with(focus, "tools_hand")) {
    // The hand sphere sweeps left to right through the paint in a second.
    for (int k = 0; k <= 10; ++k)
      s.push_back({.t = kToolStart + 0.1 * k, .kind = CommandKind::kHand, .on = true,
                   .position = {-0.45f + 0.09f * float(k), 0.5f, 0.0f}});
    s.push_back({.t = kToolStart + 1.1, .kind = CommandKind::kHand, .on = false});
  } else if (starts_with(focus, "tools_blow")) {
    // A breath from the left, along the stroke, for a second and a half.
    s.push_back({.t = kToolStart, .kind = CommandKind::kBlow, .value = 1.0f,
                 .position = {-0.48f, 0.5f, 0.0f}, .direction = {1.0f, 0.0f, 0.0f}});
    s.push_back({.t = kToolStart + 1.5, .kind = CommandKind::kBlow, .value = 0.0f,
                 .position = {-0.48f, 0.5f, 0.0f}, .direction = {1.0f, 0.0f, 0.0f}});
  } else if (focus == "tools_eraser_radius") {
    // The eraser along the first half of the stroke.
    for (int k = 0; k <= 6; ++k)
      s.push_back({.t = kToolStart + 0.1 * k, .kind = CommandKind::kErase, .on = true, .position = stroke_point(k)});
    s.push_back({.t = kToolStart + 0.7, .kind = CommandKind::kErase, .on = false, .position = stroke_point(6)});
  }
  return s;
}

std::vector<Command> liquid_script(std::string_view group) {
  std::vector<Command> s;
  if (group == "Liquid") return s;  // the dam break needs no hands
  if (group == "Blowing") {
    const Vec3 apex{0.02f, 0.3f, 0.0f}, axis{1.0f, -0.25f, 0.0f};
    s.push_back({.t = 0.3, .kind = CommandKind::kBlow, .value = 1.0f, .position = apex, .direction = axis});
    s.push_back({.t = 2.5, .kind = CommandKind::kBlow, .value = 0.0f, .position = apex, .direction = axis});
    return s;
  }
  // A control stroke above the layer, then attract: the liquid rises into it.
  for (int k = 0; k <= 8; ++k)
    s.push_back({.t = 0.1 + 0.025 * k, .kind = k ? CommandKind::kStrokeExtend : CommandKind::kStrokeBegin,
                 .target = core::CommandTarget::kControl, .point = {0.3f + 0.05f * float(k), 0.32f}});
  s.push_back({.t = 0.32, .kind = CommandKind::kStrokeEnd});
  s.push_back({.t = 0.4, .kind = CommandKind::kAttract, .on = true});
  if (group == "Scaling") s.push_back({.t = 0.45, .kind = CommandKind::kScale, .on = true});
  if (group == "Flow") s.push_back({.t = 1.0, .kind = CommandKind::kFlow, .value = 1.0f});
  return s;
}
}  // namespace

PreviewPair preview_values(const core::ParamInfo& p, float current) {
  const float lo = p.lo_open ? p.lo + 1e-4f * (p.hi - p.lo) : p.lo;  // as the slider (slider_spec)
  auto clamp = [&](float v) { return std::clamp(v, lo, p.hi); };
  if (p.kind == core::ParamKind::kToggle) return {0.0f, 1.0f};
  if (!p.log) return {lo, p.hi};
  if (current == 0.0f) {
    const float far = kStepsFromZero * (p.step > 0.0f ? p.step : 1e-3f * (p.hi - p.lo));
    return {clamp(p.lo < 0.0f ? -far : 0.0f), clamp(far)};
  }
  // A tenth and ten times, in the current value's direction (a signed range's negative side
  // goes from −v/10 to −10 v).
  return {clamp(current / 10.0f), clamp(current * 10.0f)};
}

void TipLoop::begin() {
  player_.emplace(rewind());
  elapsed_ = 0.0;
}

void TipLoop::advance(double seconds) {
  const OneThread one;
  if (elapsed_ >= kTipLoopSeconds - 1e-9) begin();
  elapsed_ += seconds;
  // With fixed steps, the end of a whole step computed as the engine's time is (steps × step),
  // so that the step runs.
  player_->advance_to(step_ > 0.0 ? double(std::llround(elapsed_ / step_)) * step_ : elapsed_);
}

// ---- 3D -------------------------------------------------------------------------------------

core::Result<std::unique_ptr<SketchTipRun>> SketchTipRun::create(sketch3d::Preset settings,
                                                                  std::string_view focus) {
  // The stroke must fit the preview's particles: n = f³·length ([seed001 §4.2]).
  const float most = std::cbrt(float(kTipSketchParticles) / kTipStrokeLength);
  settings.brush.density = std::min(settings.brush.density, most);
  if (focus == "fluid_diffusion_time") settings.fluid.settling = true;
  sketch3d::EngineParams engine;
  engine.volume = kCube;
  engine.cell_size = kCubeCell;
  engine.capacity = kTipSketchParticles;
  const OneThread one;
  auto sketch = sketch3d::Sketch::create(engine, settings);
  if (!sketch) return sketch.error();
  return std::unique_ptr<SketchTipRun>(new SketchTipRun(std::move(sketch).value(), sketch_script(focus)));
}

SketchTipRun::SketchTipRun(sketch3d::Sketch start, std::vector<Command> script)
    : TipLoop(std::move(script), double(start.step_seconds())), start_(start), live_(std::move(start)) {
  begin();
}

session::Player SketchTipRun::rewind() {
  live_ = start_;
  return session::Player(live_, script(), "tooltip preview");
}

core::View3D SketchTipRun::camera() {
  core::View3D v;
  v.target = {0.0f, 0.5f, 0.0f};
  v.pitch_deg = 10.0f;
  v.distance = 1.0f;
  v.fov_deg = 45.0f;
  v.pixels_w = 160, v.pixels_h = 120;
  return v;
}

// ---- 2D -------------------------------------------------------------------------------------

std::unique_ptr<LiquidTipRun> LiquidTipRun::create(const sph2d::ShapeParams& params,
                                                   sph2d::Physics physics, std::string_view focus) {
  const sph2d::ShapeParam* row = core::find(sph2d::shape_params(), focus);
  const std::string_view group = row ? row->group : std::string_view();
  if (focus == "viscosity" && physics.gravity.x == 0.0f && physics.gravity.y == 0.0f)
    physics.gravity.y = -9.81f;
  sph2d::SceneDesc scene;
  scene.name = "tooltip preview";
  scene.container = {{0.0f, 0.0f}, {1.0f, 0.75f}};
  scene.spacing = 0.025f;
  // The implicit solver whatever the scene's: its steps follow the flow speed, so a preview
  // costs about the same for any liquid.
  physics.solver = sph2d::PressureSolver::kIisph;
  scene.physics = physics;
  const core::Box2 block = group == "Liquid" ? core::Box2{{0.0f, 0.0f}, {0.35f, 0.45f}}
                                             : core::Box2{{0.1f, 0.0f}, {0.9f, 0.2f}};
  scene.blocks.push_back({block, {40, 110, 200, 255}});
  const OneThread one;
  return std::unique_ptr<LiquidTipRun>(new LiquidTipRun(scene, params, liquid_script(group)));
}

LiquidTipRun::LiquidTipRun(const sph2d::SceneDesc& scene, const sph2d::ShapeParams& params,
                           std::vector<Command> script)
    : TipLoop(std::move(script), 0.0), engine_(scene, {}, params), start_(engine_.snapshot()) {
  begin();
}

session::Player LiquidTipRun::rewind() {
  engine_.restore(start_);
  return session::Player(engine_, script(), "tooltip preview");
}

core::View2D LiquidTipRun::view() {
  core::View2D v;
  v.center = {0.5f, 0.375f};
  v.width = 1.08f;  // the tank and its walls
  v.pixels_w = 160, v.pixels_h = 120;
  return v;
}

}  // namespace flowsculpt::studio
