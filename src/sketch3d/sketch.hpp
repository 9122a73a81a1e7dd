#pragma once
/// A 3D fluid sketch (seed 001): the particle engine, the brush and the tools, driven by
/// Commands only — a script, the studio, a recording and a replay are the same thing.
///
/// Time advances in fixed steps of `step` seconds (the engine's velocity weights are per
/// step; sketch3d/engine.hpp). advance_to(t) runs every step that ends by t; a Command takes
/// effect between steps. Brush samples, the hand sphere ([seed001 eq.2]), the blow cone ([seed001 eq.3]), the
/// eraser ([seed001 §4.5.3]), freeze and pause ([seed001 §4.6]), presets, parameters, the modulation
/// matrix and the colour tools (colour.hpp) all arrive as Commands.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"
#include "core/frame_view.hpp"
#include "core/symmetry.hpp"
#include "sketch3d/brush.hpp"
#include "sketch3d/engine.hpp"
#include "sketch3d/preset.hpp"

namespace flowsculpt::sketch3d {

/// Resolves a preset name (a Command's "name") to its settings; the studio and the CLI read
/// presets/<name>.json through io::load_preset. Without a loader, preset Commands are refused.
using PresetLoader = std::function<core::Result<Preset>(const std::string& name)>;

/// What the tools are doing now, for overlays and the studio's feedback.
struct ToolState {
  /// Per hand id (Command::hand): that hand's sphere is on, and its centre [m].
  std::array<bool, core::kMaxHands> hand{};
  std::array<core::Vec3, core::kMaxHands> hand_at{};
  float hand_radius = 0;  ///< r_sphere [m], both hands
  bool eraser = false;    ///< the eraser is on
  core::Vec3 eraser_at{};
  float eraser_radius = 0;
  float blow = 0;         ///< current cone strength f_strength [m/s] (0: not blowing)
  core::Vec3 blow_apex{}, blow_axis{0, 0, -1};
  float blow_range = 0;   ///< h_cone [m]
  core::Symmetry symmetry{};  ///< the last "symmetry" Command's (guides)
  bool recolor = false;   ///< the recolour brush is on
  core::Vec3 recolor_at{};
  float recolor_radius = 0;  ///< half the brush size [m]
};

class Sketch {
 public:
  /// `engine` fixes the volume, grid, capacity and weights; the preset's fluid settings then
  /// set the noise (turbulence p, vorticity L, diffusion speed) and settling. Fails when
  /// either is invalid.
  static core::Result<Sketch> create(const EngineParams& engine, const Preset& preset = {},
                                     std::uint64_t seed = 1, float step = 1.0f / 60.0f);

  void set_preset_loader(PresetLoader loader) { loader_ = std::move(loader); }

  /// Applies one Command now. A Command that cannot apply (no stroke open, a 2D kind, an
  /// unknown parameter, a preset that fails to load, the particle limit reached) is refused
  /// with a message naming it and why; what was drawn so far is kept.
  core::Status apply(const core::Command& command);

  /// Runs every step that ends at or before t [s].
  void advance_to(double t);

  double time() const { return double(steps_) * double(step_); }
  float step_seconds() const { return step_; }
  const SketchEngine& engine() const { return engine_; }
  const Preset& settings() const { return settings_; }
  ToolState tools() const;
  /// The active particles for the renderers.
  core::ParticleView3D view() const;
  /// Engine state, tool state, modulation sources and time: equal hashes mean equal runs.
  std::uint64_t state_hash() const;

  /// The whole state at one moment, for undo (session/history.hpp). A Sketch holds values only
  /// (no pointers into itself), so a snapshot is a copy; restore() keeps the live preset loader.
  struct Snapshot;
  /// Copies the whole state. restore(snapshot()) changes nothing: state_hash() is equal and
  /// the run goes on bit for bit as it would have.
  Snapshot snapshot() const;
  /// Returns to a snapshot (vectors reuse their memory: no reallocation when it fits).
  void restore(const Snapshot& snapshot);

  /// Sets a setting by Command name: any preset scalar as "<section>_<key>" (brush_size,
  /// fluid_turbulence, tools_hand_radius, …; docs/presets.md), "fluid_settling" (0 or 1) or
  /// "brush_color_r", "_g", "_b", "_a" (0..1, the sRGB channel of the brush colour).
  core::Status set_param(const std::string& name, float value);

  /// The modulation sources now ([seed001 §4.4]): joystick, pressure and audio of the latest
  /// brush or blow Command, the brush tip's speed (0 outside a stroke) and the blow level.
  /// The blow strength target reads these at every step.
  SourceValues sources() const;

 private:
  Sketch(SketchEngine engine, Preset preset, std::uint64_t seed, float step);
  core::Status use_settings(const Preset& preset);
  core::Status add_emitted();
  core::Status apply_symmetry(const core::Command& c);
  void take_sources(const core::Command& c);
  core::Status set_binding(const core::Command& c);

  SketchEngine engine_;
  Preset settings_;
  Brush brush_;
  float step_;
  std::uint64_t steps_ = 0;
  PresetLoader loader_;
  std::vector<ParticleInit> emitted_;  // scratch: the brush's output before it joins the engine
  SourceValues live_;                  // joystick, pressure, audio of the latest brush or blow Command

  struct Hand {
    bool on = false;
    core::Vec3 at{}, prev{};  // now, and at the last step (Δp/Δt of [seed001 eq.2])
  };
  std::array<Hand, core::kMaxHands> hands_{};
  core::Symmetry symmetry_{};
  std::vector<core::SymmetryMap> symmetry_maps_{};  // of symmetry_, the identity first
  bool eraser_on_ = false;
  core::Vec3 eraser_at_{};
  bool recolor_on_ = false;
  core::Vec3 recolor_at_{};
  float blow_level_ = 0.0f;
  core::Vec3 blow_apex_{}, blow_axis_{0, 0, -1};
};

struct Sketch::Snapshot {
  Sketch sketch;
  double time() const { return sketch.time(); }
};

inline Sketch::Snapshot Sketch::snapshot() const { return Snapshot{*this}; }

inline void Sketch::restore(const Snapshot& snapshot) {
  PresetLoader loader = std::move(loader_);
  *this = snapshot.sketch;
  loader_ = std::move(loader);
}

}  // namespace flowsculpt::sketch3d
