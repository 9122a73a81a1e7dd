#pragma once
/// The particle engine of [seed001 §3.1]–[seed001 §3.2] and [seed001 §4.3]–[seed001 §4.6]: curl-noise advection, grid-based
/// particle–particle interaction, hand spheres ([seed001 eq.2]) and blow cones ([seed001 eq.3]), damping ([seed001 eq.4]),
/// age-based settling, freeze with wake propagation, pause and the eraser.
///
/// One step, for each active particle that is neither frozen nor settled:
///   v_sum = w_prev·v_prev + w_grid·v_grid + w_ext·(Σ v_sphere + Σ v_cone) + w_noise·s·v_noise
///   v     = (1 − k_d)·v_sum                                                      ([seed001 eq.4])
///   x    += v·dt                                                          (first-order Euler)
/// where v_grid is the mean velocity of the moving particles in the particle's cell and its 26
/// neighbours ([seed001 §3.1]), s = (1 − age/diffusion_time)² with settling on ([seed001 §4.3]) or 1, and v_noise
/// is the curl-noise field ([seed001 eq.1], sketch3d/noise.hpp). A particle whose age reaches the
/// diffusion time settles: velocity 0, out of the simulation until a hand or blow touches it.
///
/// Deterministic: the same sequence of calls gives a bit-identical state (state_hash()) for
/// any thread count and ISA. The grid sums are fixed-point integers (exact in any order) and
/// every other quantity is computed per particle by a fixed formula.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/error.hpp"
#include "core/math.hpp"
#include "sketch3d/colour.hpp"
#include "sketch3d/noise.hpp"
#include "sketch3d/particles.hpp"

namespace flowsculpt::sketch3d {

/// A hand's spherical influence ([seed001 eq.2], [seed001 §4.5.1]) for one step:
///   v_sphere = (Δp_sphere/Δt)·(1 − ‖p_sphere − p‖/r_sphere)·f_strength  inside the sphere.
/// Δt is the step's dt, so `previous` is where the hand was one step ago.
struct HandSphere {
  core::Vec3 position;    ///< p_sphere now [m]
  core::Vec3 previous;    ///< p_sphere at the previous step [m]
  float radius = 0.15f;   ///< r_sphere [m], > 0
  float strength = 1.0f;  ///< f_strength, >= 0 (1: particles at the centre follow the hand)
};

/// A blow's conical influence ([seed001 eq.3], [seed001 §4.5.2]) for one step:
///   v_cone = d̂·(1 − ‖p_apex − p‖/h_cone)·(1 − θ/α)·f_strength  inside the cone,
/// d̂ the unit vector from the apex to the particle, θ its angle to the axis, α = 30° (the
/// 60° opening of [seed001 §4.5.2]).
struct BlowCone {
  core::Vec3 apex;            ///< p_apex, the mouth [m]
  core::Vec3 axis{0, 0, -1};  ///< blowing direction (any length > 0)
  float range = 1.0f;         ///< h_cone, the blowing range [m], > 0
  float strength = 1.0f;      ///< f_strength [m/s], >= 0 (the smoothed microphone level)
};

/// Half opening angle α of every blow cone [rad] ([seed001 §4.5.2]: 60° opening).
inline constexpr float kConeHalfAngle = 0.52359878f;

/// Most hand spheres and most blow cones in one step (two hands, a few mouths).
inline constexpr std::size_t kMaxInfluences = 8;

/// The external influences active during one step (at most kMaxInfluences of each kind).
/// Spans are read during step() only.
struct Influences {
  std::span<const HandSphere> hands;
  std::span<const BlowCone> blows;
};

/// Engine parameters. Velocity weights are per step; the defaults assume 60 steps per second.
///
/// Weight choices: w_prev + w_grid = 0.9 < 1 makes the update a contraction in the speed —
/// |v_new| <= (1 − k_d)·(0.9·max|v| + w_ext·|v_ext| + w_noise·|v_noise|) — so speeds stay
/// bounded by (w_ext·|v_ext| + w_noise·|v_noise|)/(1 − 0.9) whatever the input, and smoothing
/// forgets over ~1/(1 − 0.9) = 10 steps (1/6 s). w_ext = w_noise = 1 − w_prev − w_grid = 0.1
/// makes that bound the target: in a steady field a water particle (k_d = 0) settles at
/// exactly the noise speed, and a particle held in a steadily moving hand at the hand's
/// [seed001 eq.2] velocity. w_grid = 0.3 of 0.9 pulls a third of the memory toward the neighbourhood
/// mean: enough that a stirred region moves as one body and carries its neighbours along,
/// while the noise's own swirls (scale L >> cell) survive.
struct EngineParams {
  /// Curl noise ([seed001 eq.1]). noise.speed is the diffusion speed of [seed001 §4.3] [m/s]; the field also
  /// evolves in proportion to it (noise time advances by dt·speed/scale, one vortex turnover
  /// per unit), so a higher speed is a time-lapse of the same flow.
  CurlParams noise;
  /// Interaction volume ([seed001 §3.1]): particles outside it are inactive and cost nothing. Default:
  /// the aixCAVE of [seed001 §4.1], 5.25 × 3.3 × 5.25 m, floor at y = 0.
  core::Box3 volume{{-2.625f, 0.0f, -2.625f}, {2.625f, 3.3f, 2.625f}};
  float cell_size = 0.1f;            ///< edge of the low-resolution interaction grid cells [m], > 0
  float w_prev = 0.6f;               ///< weight of the previous velocity (temporal smoothing), >= 0
  float w_grid = 0.3f;               ///< weight of the neighbourhood mean velocity ([seed001 §3.1]), >= 0
  float w_external = 0.1f;           ///< weight of Σ v_sphere + Σ v_cone ([seed001 eq.2], 3), >= 0
  float w_noise = 0.1f;              ///< weight of the curl-noise velocity ([seed001 eq.1]), >= 0
  std::size_t capacity = 4'000'000;  ///< most particles held at once, >= 1
  bool settling = false;             ///< age-based settling ([seed001 §4.3])
  float diffusion_time = 10.0f;      ///< settling time [s], > 0: noise fades to 0 over it
  /// A frozen particle wakes when the mean velocity of the moving particles around it (its
  /// cell and the 26 neighbours) exceeds this [m/s], > 0. Keep it above noise.speed so that
  /// diffusing neighbours do not wake a frozen sketch; hand and blow are faster.
  float wake_speed = 0.2f;
  int reorder_interval = 16;  ///< steps between sorts by grid cell (and compactions), >= 1
  /// Lane width of step()'s curl noise: results are identical for every width (tests run
  /// both).
  SimdWidth simd = SimdWidth::best;
};

/// Checks every range documented on EngineParams; the error names the field.
core::Status validate(const EngineParams& params);

namespace detail {
/// The interaction grid's storage (engine.cpp): the volume's cells plus one ghost layer on
/// every side, so the 27-cell neighbourhood of any particle's cell needs no bounds check.
struct GridScratch {
  int nx = 0, ny = 0, nz = 0;       ///< interior cells per axis
  std::vector<std::int64_t> sums;   ///< per thread: cells × {Σvx, Σvy, Σvz, count}, fixed point
  std::vector<std::int64_t> box;    ///< cells × 4: box-filter pass
  std::vector<float> mean;          ///< cells × 4: neighbourhood mean velocity (4th unused)
  std::vector<std::size_t> ranges;  ///< per thread: cell range its scatter touched
  std::size_t mean_lo = 0, mean_hi = 0;  ///< cell range of `mean` that may be non-zero
};
}  // namespace detail

class SketchEngine {
 public:
  SketchEngine();
  /// Fails (and the engine keeps its defaults) when validate(params) fails.
  static core::Result<SketchEngine> create(const EngineParams& params);

  /// Replaces the parameters; on an error nothing changes. Particles keep their state;
  /// those outside a new volume become inactive at the next step.
  core::Status set_params(const EngineParams& params);
  const EngineParams& params() const { return params_; }

  /// Adds particles (active, not frozen, age 0; inactive at once if outside the volume). All
  /// or nothing: a batch that would exceed the capacity, or holds a non-finite position or
  /// velocity or a damping outside [0, 1], is refused with a message and changes nothing.
  core::Status add(const ParticleInit& particle);
  core::Status add(std::span<const ParticleInit> particles);

  /// Eraser ([seed001 §4.5.3]): deactivates exactly the active particles with ‖p − center‖ <= radius.
  /// Works while paused. Returns how many it erased.
  std::size_t erase(core::Vec3 center, float radius);

  /// Recolour brush (colour.hpp, sketch3d::recolor): the active particles inside the sphere
  /// move towards `color` by `strength`. Works while paused. Returns how many were inside.
  std::size_t recolor(core::Vec3 center, float radius, core::Rgba8 color, float strength);
  /// The global hue / saturation / brightness adjustment (colour.hpp) of every particle.
  void adjust_colors(const HsbAdjust& a);

  /// Freeze ([seed001 §4.6]): every existing active particle gets velocity 0 and the frozen flag; it is
  /// left out of the simulation until a hand or blow affects it (v_ext ≠ 0) or the moving
  /// particles around it exceed wake_speed. Particles added later are not frozen.
  void freeze();
  /// Clears the frozen flag of every particle (leaving freeze mode).
  void unfreeze();

  /// Pause ([seed001 §4.6]): step() moves nothing and nothing interacts; add() and erase() still work.
  void set_paused(bool paused) { paused_ = paused; }
  bool paused() const { return paused_; }

  /// Advances the simulation by dt [s] (> 0) under the given influences. Refuses (changing
  /// nothing) a bad dt or an influence with non-finite values, radius/range <= 0 or a zero
  /// axis. Order: every reorder_interval-th step first sorts the particles by grid cell and
  /// drops inactive ones; then the grid is built from the velocities of the moving particles,
  /// then every particle is updated.
  core::Status step(float dt, const Influences& influences = {});
  /// The same step through the scalar reference update (plain loops, one thread, no SIMD):
  /// the baseline of the benchmark and the oracle of the tests. Bit-identical to step().
  core::Status step_reference(float dt, const Influences& influences = {});

  const Particles& particles() const { return particles_; }
  /// Particles that are active (simulated and drawn).
  std::size_t active_count() const;
  /// Noise time (the fourth noise coordinate) of the next step.
  double noise_time() const { return noise_time_; }
  /// FNV-1a over every particle array and the engine's own state.
  std::uint64_t state_hash() const;
  /// Bytes held per particle slot: particle arrays and per-particle scratch (by capacity).
  double bytes_per_particle() const;
  /// Bytes held by the interaction grid.
  std::size_t grid_bytes() const;

 private:
  core::Status run_step(float dt, const Influences& influences, bool reference);
  /// Stable counting sort of the active particles by grid cell; drops the inactive ones.
  void reorder();

  EngineParams params_;
  Particles particles_;
  double noise_time_ = 0.0;
  std::uint64_t steps_ = 0;
  bool paused_ = false;

  detail::GridScratch grid_;
  // Reorder scratch.
  std::vector<std::uint32_t> order_, cell_start_;
  std::vector<float> gather_;
  std::vector<std::uint8_t> gather_flags_;
};

}  // namespace flowsculpt::sketch3d
