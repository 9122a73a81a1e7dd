#pragma once
/// Fluid shape design by direct manipulation ([seed000 §4.1]–[seed000 §4.6]): control particles that the
/// liquid is attracted to ([seed000 eq.2]) with a density scale ([seed000 eq.3]), flow along them, range
/// specification, scaling, viscosity control, touching with a hand outline and reset;
/// blowing on the liquid ([seed001 §4.5.2], [seed001 eq.3] in 2D; a kBlow Command, see blow_forces);
/// and an emitter that pours liquid in (a kEmit Command, see Emitter).
///
/// ShapeEngine owns the SPH Solver and takes core::Commands and nothing else (the one door of
/// STYLE.md). Applying the same Commands at the same simulated times reproduces a run bit for
/// bit: every operator is a function of the state and the simulated time, never of wall time.
#include "core/noncopyable.hpp"
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/command.hpp"
#include "core/error.hpp"
#include "core/grid.hpp"
#include "sph2d/params.hpp"
#include "core/symmetry.hpp"
#include "sph2d/solver.hpp"

namespace flowsculpt::sph2d {

/// The operators' parameters. Each can be changed by a "set" Command of the same name; their
/// labels, units, ranges and defaults are rows of shape_params() (sph2d/params.hpp), which a
/// test holds these initializers to.
struct ShapeParams {
  /// Attraction strength A [m/s²] ([seed000 eq.2]): the coefficient w = ρ0 A Δc², so a fluid
  /// particle fully surrounded by uncovered control particles accelerates at about A toward
  /// them. Negative values repel. −1000..1000.
  float attraction = 20.0f;
  /// Spacing Δc [m] at which trajectories are resampled into control particles; 0 chooses
  /// 4 particle spacings. Range 0 or [spacing, container size / 4].
  float control_spacing = 0.0f;
  /// Smoothing length h_c [m] of W in [seed000 eq.2] (support 2 h_c: how far the pull reaches); 0
  /// chooses Δc. [seed000 eq.3] uses the fluid's own h, so α_c is the fluid cover at the particle.
  float control_radius = 0.0f;
  /// Scaling ([seed000 §4.4]): relative change of the control interval per second, 0.01..10.
  float scale_rate = 0.5f;
  /// Scaling narrows to this fraction of the interval, then spreads again, 0.05..1.
  float scale_min = 0.3f;
  /// Spreading holds at this fraction of the interval the scaling started from, 1..4.
  float scale_max = 1.0f;
  /// Drag time constant [s]: while attracting, fluid among the control particles loses its
  /// velocity with this time constant, so attracted fluid settles instead of overshooting and
  /// flying off. 0.01..10.
  float control_damping = 0.05f;
  /// Flow ([seed000 §4.2]): the fluid's speed along the trajectory follows hand speed × flow_gain …
  float flow_gain = 1.0f;
  /// … with this response time [s], 0.01..10.
  float flow_response = 0.1f;
  /// The control field (the sums of [seed000 eq.2] and the flow direction at each fluid particle, and α
  /// of [seed000 eq.3]) varies over h_c, ten smoothing lengths of the fluid or more. It is re-evaluated
  /// once fluid or control particles may have moved this fraction of h_c since the last
  /// evaluation (and after every command); in between each step reuses it with the current
  /// density and velocity. 0 evaluates every step. 0..0.5.
  float control_refresh = 0.05f;
  /// Blowing on the liquid ([seed001 §4.5.2], [seed001 eq.3] in 2D): the cone's height h_cone [m], the
  /// blowing range. 0.01..100.
  float blow_range = 0.5f;
  /// Speed [m/s] that [seed001 eq.3] gives at the apex on the axis for blow level 1 (f_strength =
  /// level × blow_speed). 0..100.
  float blow_speed = 1.0f;
  /// Response time [s] with which the liquid's speed away from the apex rises to [seed001 eq.3]'s
  /// speed, 0.005..10.
  float blow_response = 0.05f;
};

/// Half opening angle α of the blowing cone [rad]: the 60° opening of [seed001 §4.5.2].
inline constexpr float kBlowHalfAngle = 0.52359878f;

// validate(const ShapeParams&), set_param() and the parameter table: sph2d/params.hpp.

/// An emitter (a nozzle pouring liquid, the "emit" Command): while on, a row of particles
/// across the nozzle leaves it each time the liquid has advanced one particle spacing.
struct Emitter {
  bool on = false;
  Vec2 centre{};           ///< nozzle centre [m]
  Vec2 direction{0, -1};   ///< unit vector the liquid leaves along
  float speed = 0.0f;      ///< [m/s] along direction, > 0 while on
  float width = 0.0f;      ///< nozzle width [m] (rows of max(1, round(width / spacing)))
  std::uint32_t rgba = 0;  ///< colour of the poured particles (packed Rgba8)
  float travel = 0.0f;     ///< how far the liquid has advanced since the last row [m]
  double last_time = 0.0;  ///< when `travel` was last brought up to date [s]
};

/// An emitted position closer than this many particle spacings to an existing particle is
/// skipped: a nozzle under the surface pours nothing instead of stacking particles. More than
/// 1/√2, so no position in a resting lattice is free. Measured (1 m tank 0.3 m deep, 1 cm
/// spacing, IISPH, a 5 cm nozzle at 1.5 m/s under the surface for 1 s): 0 lets 750 particles
/// in, the fluid reaches 5 m/s and 5% compression; 0.5 lets 512 in, 3.3 m/s and 7%; 0.75
/// lets none in, the tank stays at 0.4 m/s and 1% (the solver's own tolerance).
inline constexpr float kEmitClearance = 0.75f;

/// A read-only view of the control particles for renderers and tests.
struct ControlView {
  std::span<const float> x, y;            ///< positions [m]
  std::span<const std::uint8_t> selected;  ///< 1 when selected by range specification
  std::span<const std::uint32_t> set;      ///< the stroke each particle came from (stable id)
  std::span<const float> alpha;            ///< [seed000 eq.3] scale of the last step, 0 (covered) .. 1
};

namespace detail {

/// Everything of a ShapeEngine that Commands and steps change: the Solver, the control
/// particles, selections, operator states, parameters, and the caches and scratch they use (so
/// that a restored engine goes on bit for bit as the original did). Not the constant part (the
/// scene, the solver options, the initial condition). ShapeEngine derives from it privately;
/// ShapeEngine::Snapshot holds a copy whose Solver has no force hook.
struct ShapeState {
  ShapeState(const SceneDesc& scene, SolverOptions options, ShapeParams params)
      : params_(params), solver_(scene, options) {}

  enum class ScaleMode : std::uint8_t { kOff, kNarrow, kSpread, kHold };

  ShapeParams params_;
  Solver solver_;

  // Control particles (SoA). Base positions are where scaling started from.
  std::vector<float> cx_, cy_, bx_, by_, tx_, ty_, alpha_;
  std::vector<std::uint8_t> csel_;
  std::vector<std::uint32_t> cset_;
  std::uint32_t next_set_ = 1;
  core::UniformGrid cgrid_;
  float cgrid_cell_ = 0.0f;  // the cell size cgrid_ is configured for
  std::vector<float> sx_, sy_, stx_, sty_, salpha_;  // control particles sorted by cell
  std::vector<std::uint32_t> keys_;
  // The control field at each fluid particle (by id), valid while field_valid_: Σ α W r̂
  // ([seed000 eq.2] without w/ρ), Σ W t (flow direction) and Σ W; see ShapeParams::control_refresh.
  std::vector<float> field_ax_, field_ay_, field_tx_, field_ty_, field_w_;
  std::vector<float> field_cx_, field_cy_;  // control positions when the field was evaluated
  bool field_valid_ = false;
  double field_time_ = 0.0;   // when the field was evaluated
  double last_call_ = 0.0;    // time of the last force evaluation
  float fluid_travel_ = 0.0f; // bound on the fluid's displacement since then [m]

  // The outlines of closed control strokes (shapes to fill, see ShapeEngine::confine): the
  // drawn polygon's signed distance (> 0 outside) on a grid in drawn coordinates, and where
  // scaling has moved it: current = k·drawn + o (base_*: at the start of the scaling).
  struct Outline {
    std::uint32_t set = 0;
    Vec2 lo{};
    float cell = 0;
    int cols = 0, rows = 0;
    std::vector<float> sdf;
    float area = 0;  // of the drawn polygon [m²]
    Vec2 centroid{};  // of the drawn polygon's area
    int parent = -1;  // a hole: the index of the outline it was drawn inside (even-odd fill)
    float k = 1, base_k = 1;
    Vec2 o{}, base_o{};
    float distance(Vec2 drawn, Vec2& gradient) const;  // signed distance and its gradient
  };
  std::vector<Outline> outlines_;

  std::vector<Vec2> stroke_;
  core::CommandTarget stroke_target_ = core::CommandTarget::kNone;
  std::vector<Vec2> lasso_;
  std::vector<std::uint8_t> fluid_selected_;  // by particle id

  bool attract_ = false;
  float flow_speed_ = 0.0f;
  ScaleMode scale_mode_ = ScaleMode::kOff;
  double scale_t0_ = 0.0;   // when narrowing started
  float scale_hold_ = 1.0f; // the relative interval while holding
  Vec2 scale_center_{};
  float viscosity_max_ = -1.0f;  // < 0: no viscosity command started
  std::vector<Vec2> hand_;  // hand 0's touch outline (empty: not touching)
  double hand_t_ = 0.0;     // when it was last set
  // The other hands' (ids 1 …), the same way.
  std::array<std::vector<Vec2>, core::kMaxHands - 1> hands_more_{};
  std::array<double, core::kMaxHands - 1> hands_more_t_{};
  core::Symmetry symmetry_{};  // control strokes are drawn once per map of it
  float blow_level_ = 0.0f;          // 0: not blowing
  Vec2 blow_apex_{}, blow_axis_{0, -1};  // axis unit length
  Emitter emitter_;
  bool fluid_range_ = false;    // a fluid range was selected: emitted particles are outside it
  std::vector<Vec2> emit_row_;  // scratch: one row's positions
  std::vector<std::uint8_t> emit_blocked_;  // scratch: crowded row positions
};

}  // namespace detail

class ShapeEngine : private detail::ShapeState, core::NonCopyable {
 public:
  /// Builds the liquid of a validated scene (settled when the scene asks) and remembers that
  /// initial condition for Reset.
  explicit ShapeEngine(const SceneDesc& scene, SolverOptions options = {},
                       ShapeParams params = {});
  // The solver's force hook points at this engine: not copyable or movable (Snapshot copies).

  /// The whole changeable state at one moment (detail::ShapeState: solver, control particles,
  /// selections, operator states, parameters, caches), for undo (session/history.hpp). Its Solver copy holds no force hook, so a Snapshot never points
  /// at an engine; restore() installs the live engine's own.
  class Snapshot {
   public:
    double time() const { return state_.solver_.time(); }

   private:
    friend class ShapeEngine;
    explicit Snapshot(const detail::ShapeState& s) : state_(s) {}
    detail::ShapeState state_;
  };

  /// Copies the whole state. restore(snapshot()) changes nothing: state_hash() is equal and
  /// the run goes on bit for bit as it would have.
  Snapshot snapshot() const;
  /// Returns to a snapshot of this engine (or of one built from the same scene and options).
  void restore(const Snapshot& snapshot);

  /// Applies one Command now (at time()). Returns an error naming the command and why when it
  /// does not apply in the current state (e.g. "select: no range drawn"); the state is then
  /// unchanged. Never crashes on any Command.
  core::Status apply(const core::Command& command);

  /// Simulates until time t_end [s] exactly (substeps decided from the state).
  void advance_to(double t_end);

  double time() const { return solver_.time(); }
  const Solver& solver() const { return solver_; }
  const ShapeParams& params() const { return params_; }
  ControlView controls() const;
  std::size_t control_count() const { return cx_.size(); }
  /// Current control interval relative to the drawn one (scaling, [seed000 §4.4]).
  float scale() const;
  /// True while the interval narrows or spreads (a scale command on, not yet stopped).
  bool scaling() const {
    return scale_mode_ == ScaleMode::kNarrow || scale_mode_ == ScaleMode::kSpread;
  }
  bool attracting() const { return attract_; }
  /// Current blow level (a kBlow Command's value; 0: not blowing), apex [m] and unit axis.
  float blow_level() const { return blow_level_; }
  Vec2 blow_apex() const { return blow_apex_; }
  Vec2 blow_axis() const { return blow_axis_; }
  float flow_speed() const { return flow_speed_; }
  /// The emitter (the last "emit" Command; `on` false when none pours).
  const Emitter& emitter() const { return emitter_; }
  /// The most fluid particles emitters fill the scene up to (SceneDesc::max_particles, or
  /// default_max_particles() of the initial count).
  std::uint32_t max_particles() const { return max_particles_; }
  /// Per fluid particle id: 1 when subject to shape control (all, until a fluid range is set).
  std::span<const std::uint8_t> fluid_selected() const { return fluid_selected_; }
  /// The open or last closed lasso outline [m] (range specification).
  std::span<const Vec2> lasso() const { return lasso_; }
  /// The latest trajectory while it is being drawn [m].
  std::span<const Vec2> open_stroke() const { return stroke_; }
  /// Hand `hand`'s touch outline [m] (empty when that hand does not touch).
  std::span<const Vec2> touch_outline(std::size_t hand) const {
    return hand == 0 ? std::span<const Vec2>(hand_) : std::span<const Vec2>(hands_more_[hand - 1]);
  }
  /// The symmetry control strokes are drawn with (the last "symmetry" Command).
  const core::Symmetry& symmetry() const { return symmetry_; }

  /// Hash of everything a Command can change: the solver state, control particles,
  /// selections and operator states. Equal hashes mean equal runs.
  std::uint64_t state_hash() const;

 private:
  void install_forces();
  void finish_stroke();
  void add_control_set(const std::vector<Vec2>& stroke);
  void fill_outline(const std::vector<Vec2>& line, float ds, float inset, std::vector<Vec2>& pts,
                    std::vector<Vec2>& tan) const;
  int enclosing_outline(const std::vector<Vec2>& line) const;
  std::uint32_t cut_hole(const std::vector<Vec2>& line, std::size_t parent, float inset,
                         std::vector<Vec2>& pts, std::vector<Vec2>& tan);
  void update_controls();
  void control_forces(const ForceContext& c);
  void confine(const ForceContext& c, float strength);
  bool set_selected(std::uint32_t set) const;
  void blow_forces(const ForceContext& c);
  // The Commands of apply() with more to do than a line or two.
  core::Status apply_select(const core::Command& c);
  core::Status apply_scale(const core::Command& c);
  core::Status apply_touch(const core::Command& c);
  core::Status apply_symmetry(const core::Command& c);
  void apply_reset();
  core::Status apply_blow(const core::Command& c);
  core::Status apply_emit(const core::Command& c);
  void emit_rows();
  void emit_row(Vec2 centre);
  void evaluate_control_field(const ForceContext& c);
  float control_spacing() const;
  float control_radius() const;

  SceneDesc scene_;
  SolverOptions options_;
  ShapeParams initial_params_;
  Solver initial_;        // the initial condition for Reset, without the force hook
  int force_handle_ = 0;  // the hook's handle in solver_
  std::uint32_t max_particles_ = 0;
  std::uint32_t fluid_rgba_ = 0;  // the colour of emitted liquid when "emit" gives none
};

}  // namespace flowsculpt::sph2d
