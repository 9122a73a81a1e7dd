#pragma once
/// The 2D weakly compressible SPH liquid of [seed000 §4] ([seed000 eq.1]):
///   ρ Dv/Dt = F_pressure + F_viscosity + ρ g + F_externals.
/// Density by summation, Tait equation of state, symmetric pressure force, laminar viscosity
/// (live parameter), gravity, and an external-force hook that tools write into. Boundaries are
/// lattice boundary particles (energy-consistent pressure term, optional wall friction) plus a
/// geometric guard that keeps every particle inside the container and outside obstacles at
/// any speed.
///
/// Data: structure of arrays, reordered by grid cell every step (stable counting sort); inner
/// loops over contiguous 3-cell row ranges, 8 lanes at a time (or 1: the scalar reference path,
/// see KernelPath). Deterministic: the same scene gives bit-identical state after N steps for
/// any thread count.
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "core/frame_view.hpp"
#include "core/grid.hpp"
#include "sph2d/kernel.hpp"
#include "sph2d/coarse.hpp"
#include "sph2d/scene.hpp"

namespace flowsculpt::sph2d {

/// Which instantiation of the neighbour passes runs. Every pass is one template over the lane
/// count (solver.cpp, iisph.cpp): the same arithmetic on both paths, summed in a different
/// order, so the two agree to rounding.
enum class KernelPath {
  kSimd,    ///< 8 lanes (default): bit-identical across thread counts and ISA clones
  kScalar,  ///< 1 lane: the scalar reference the SIMD path is tested against
};

/// How the laminar viscosity (Morris 1997 form, user ν plus the artificial part) is integrated.
enum class ViscosityMode {
  /// Implicit where the explicit limit dt ≤ h²/8ν would shrink the step below what the other
  /// conditions allow (Solver::viscosity_is_implicit), explicit otherwise (default): below it
  /// the explicit term costs nothing but the force pass's arithmetic.
  kAuto,
  kExplicit,  ///< always explicit, limited to dt ≤ h²/8ν (the reference)
  kImplicit,  ///< always the implicit solve (viscosity.cpp), at any dt
};

struct SolverOptions {
  KernelPath path = KernelPath::kSimd;
  ViscosityMode viscosity = ViscosityMode::kAuto;
  /// Implicit viscosity (Weiler et al. 2018, viscosity.cpp): conjugate gradients stop when the
  /// RMS residual of the velocity change is at most this fraction of the explicit change
  /// dt·a_visc(v*) (or 1e-6 of the fastest speed), or after viscosity_max_iterations.
  float viscosity_tolerance = 1e-3f;
  int viscosity_max_iterations = 100;
  float cfl = 0.4f;  ///< Courant number for dt ≤ cfl·dx/(c + v_max), 0.05..0.5
  /// Smoothing length over particle spacing, h/dx, 1..1.5 (support 2h must stay ≤ 3 dx).
  float smoothing_ratio = 1.0f;
  // DFSPH (scenes with "solver": "dfsph"). `path` selects its passes' lane count too (the
  // neighbour-list loops are scalar on both paths).
  float dfsph_cfl = 0.5f;  ///< dt ≤ cfl·dx/v_max (flow speed, no sound speed), 0.05..1
  /// Mean predicted density error the constant-density solve leaves, relative to ρ0.
  float dfsph_density_tolerance = 0.002f;
  /// Largest predicted compression of any one particle the constant-density solve leaves,
  /// relative to ρ0: the solve also goes on until no particle is compressed more than this.
  /// 0.3%: the weightless heart demo cracks open and sprays with the mean criterion alone and
  /// still shows cracks at 1% (docs/performance.md); at 0.3% it stays whole, as with WCSPH.
  float dfsph_peak_density_tolerance = 0.003f;
  /// Mean density change over one step from the velocity divergence, relative to ρ0.
  float dfsph_divergence_tolerance = 0.002f;
  int dfsph_max_iterations = 100;  ///< per solve and step
  /// DFSPH: the density/factor pass stores each particle's fluid neighbours with m∇W and the
  /// boundary's Σ m∇W, and the pressure solves' passes (same positions) read them instead of
  /// scanning the grid. false: scan in every pass (the reference the lists are tested against).
  bool dfsph_neighbour_lists = true;
  /// Neighbour slots per particle, a multiple of 8; 0: room for 1.6× a rest lattice's. A
  /// particle with more neighbours scans the grid in the solves.
  std::uint32_t dfsph_neighbour_cap = 0;

  // IISPH (scenes with "solver": "iisph", the default).
  float iisph_cfl = 0.5f;  ///< dt ≤ cfl·dx/v_max (flow speed), 0.05..1
  /// Mean density error the pressure solve leaves, relative to ρ0: compression anywhere, and
  /// expansion where the pressure is positive (confined fluid).
  float iisph_density_tolerance = 0.001f;
  /// Largest predicted compression of any one particle the solve leaves, relative to ρ0. The
  /// density a step reaches differs from the linear prediction by second-order terms: at 0.7%
  /// the largest compression measured in the 20k dam break stays under 1%.
  float iisph_peak_tolerance = 0.007f;
  /// Once those hold, up to iisph_relative_iterations more iterations while the summed error is
  /// above this fraction of the error without pressure, Σ|b|. A fluid at rest needs them: its
  /// pressure (hydrostatic, carried over from step to step) changes a step's densities only by
  /// Δt² g/h at the floor, far below the density tolerance, so without them a resting pressure
  /// 30% off is never corrected; with them (and the coarse level) it converges over the steps
  /// (the tank's largest speed drops from 0.07–0.11 m/s to under 1% of √(gH)).
  float iisph_relative_tolerance = 0.1f;
  int iisph_relative_iterations = 6;
  /// Side of the coarse level's cells in spacings (sph2d/coarse.hpp); 0 turns it off.
  float iisph_coarse_cell = 8.0f;
  /// The first solve (no last pressure to start from: the whole hydrostatic field is built from
  /// zero) runs to tolerances this much tighter, with this many times the iteration limit; an
  /// unconverged start leaves the column falling and the next solves chasing it.
  float iisph_cold_tightening = 0.01f;
  int iisph_cold_iteration_factor = 10;
  /// dt may grow by at most this factor per step (after a slowdown, so the warm start stays
  /// close to the new step's pressure).
  float iisph_dt_growth = 1.25f;
  int iisph_min_iterations = 0;    ///< solver iterations per step at least
  int iisph_max_iterations = 100;  ///< per step
  /// The solve starts from this fraction of the last step's pressure (warm start).
  float iisph_warm_start = 1.0f;
  /// A particle whose summed density lacks more than this fraction of ρ0 is at the free
  /// surface: its pressure is 0 (a top-row particle of a rest lattice lacks 16%).
  float iisph_free_deficit = 0.05f;
};

/// One step's fluid neighbours (IISPH), built by one grid scan per step and read by every other
/// pass of the step, forces included: j (index) and gx, gy (∇W_ij in the i − j direction,
/// without the mass) in slices of kTableSlice particles (sliced ELLPACK): slice s holds the
/// lists of particles [8s, 8s + 8) side by side, entry k of lane l at begin[s] + 8k + l for
/// k < width[s] (the longest of the 8 lists); a lane whose list is shorter repeats particle 8s
/// with ∇W = 0. A pass then runs over 8 particles at once with unit-stride loads and no
/// horizontal sums. Blocks claim their ranges in whatever order threads finish, so the layout
/// varies but each particle's list (and every sum over it) does not. Not part of the copyable
/// state: every step rebuilds it.
inline constexpr std::uint32_t kTableSlice = 8;
struct NeighbourTable {
  std::vector<std::uint32_t> j;
  std::vector<float> gx, gy;
  std::vector<std::uint32_t> begin, width;  // per slice
  std::size_t used = 0;  ///< entries in use after the last build

  NeighbourTable() = default;
  NeighbourTable(const NeighbourTable&) {}
  NeighbourTable& operator=(const NeighbourTable&) { return *this; }
  NeighbourTable(NeighbourTable&&) = default;
  NeighbourTable& operator=(NeighbourTable&&) = default;
};

/// DFSPH neighbour lists (see SolverOptions::dfsph_neighbour_lists): `cap` slots per particle.
/// Not part of the copyable state: a copied Solver starts without lists and rebuilds them
/// (bit-identically, from the same positions) before its next pressure solve.
struct NeighbourLists {
  // Particle i's neighbours are [i·stride, i·stride + count[i]) of j (index), gx, gy (∇W_ij in
  // the i − j direction, without the mass); stride = cap + 8, room for one 8-lane store past
  // the last.
  std::vector<std::uint32_t> j;
  std::vector<float> gx, gy;
  std::vector<std::uint32_t> count;  // > cap: overflow, that particle scans the grid
  std::vector<float> gbx, gby;     // Σ_b ∇W_ib over boundary particles
  std::uint32_t cap = 0;
  bool valid = false;

  NeighbourLists() = default;
  NeighbourLists(const NeighbourLists&) {}
  NeighbourLists& operator=(const NeighbourLists&) {
    valid = false;
    return *this;
  }
  NeighbourLists(NeighbourLists&&) = default;
  NeighbourLists& operator=(NeighbourLists&&) = default;
};

/// Pressure-solver iterations (velocity updates) summed over all steps (DFSPH, IISPH).
struct SolverIterations {
  std::uint64_t density = 0, divergence = 0;
  std::uint64_t viscosity = 0;    ///< implicit viscosity CG iterations
  std::uint64_t viscous_steps = 0;  ///< steps that ran the implicit viscosity solve
};

/// What an external-force hook sees: the particles in the solver's current order, and the
/// acceleration arrays it adds to [m/s²] (force per unit mass: F_externals / ρ of [seed000 eq.1]).
struct ForceContext {
  std::uint32_t count;
  /// The solver's neighbour grid: particle k of a cell c lies in [cell_begin(c), cell_end(c)).
  /// Valid for the positions below (cell size = kernel support 2h).
  const core::UniformGrid* grid;
  float particle_mass;  ///< m [kg per metre of depth]
  const float* x;
  const float* y;
  const float* vx;
  const float* vy;
  const float* density;  ///< ρ [kg/m³]
  const std::uint32_t* id;
  float* ax;
  float* ay;
  double time;  ///< simulated time [s]
};
using ExternalForce = std::function<void(const ForceContext&)>;

/// Wall time spent in each phase of step() since construction [s] (for the benchmark).
struct PhaseTimes {
  double sort = 0, density = 0, forces = 0, integrate = 0;
  double pressure = 0;  ///< implicit pressure solves (0 for WCSPH: its pressure is in `forces`)
};

/// Per-block partial sums of the conjugate-gradient solves (IISPH's pressure, iisph.cpp; the
/// implicit viscosity, viscosity.cpp), combined in block order (sum_blocks, blocks.hpp).
struct SolveSums {
  double dot = 0;         ///< d·Kd, or r·z
  double error = 0;       ///< Σ |r_i| over the unknowns (viscosity: Σ |ρ_i r_i|²)
  double source = 0;      ///< Σ |b_i| over the unknowns (IISPH: the error without pressure)
  float compression = 0;  ///< largest r_i
  void add(const SolveSums& s) {
    dot += s.dot, error += s.error, source += s.source;
    compression = compression < s.compression ? s.compression : compression;  // std::max
  }
};

struct KernelCtx;  // solver.cpp: what the neighbour kernels read
struct ViscosityCtx;  // viscosity.cpp: the same for the implicit viscosity passes
struct IisphCtx;   // iisph.cpp: the same for the IISPH passes

class Solver {
 public:
  /// Builds the particles of a validated scene (see validate()).
  explicit Solver(const SceneDesc& scene, SolverOptions options = {});

  /// Advances by one adaptive substep of at most max_dt [s]; returns the dt taken.
  double step(double max_dt);
  /// Substeps until the simulated time reaches t_end exactly. The substep sizes are decided from
  /// the state (CFL, viscosity and force conditions), never from wall time.
  void advance_to(double t_end);

  /// Prepares a resting initial condition: runs `seconds` of simulation with strong velocity
  /// damping (time constant tau [s]) so the fluid settles into hydrostatic equilibrium, then
  /// zeroes velocities and restarts the clock at t = 0. Scenes ask for it with "settle".
  void settle(double seconds, double tau = 0.01);

  /// Adds an external force hook ([seed000 eq.1], F_externals); returns its handle for removal.
  int add_external_force(ExternalForce f);
  void remove_external_force(int handle);

  /// A moving solid (the hand outline of [seed000 §4.6], touching fluid): from the next step on,
  /// no particle ends a step inside `outline` (≥ 3 vertices [m]); particles it sweeps over are
  /// pushed to its surface and take its velocity [m/s] along the surface normal.
  /// There is one per `slot` (a hand id: each hand its
  /// own outline), kept in slot order; setting a slot replaces only that slot's outline.
  void set_moving_obstacle(std::vector<Vec2> outline, Vec2 velocity, std::size_t slot = 0);
  void clear_moving_obstacle(std::size_t slot = 0);
  bool has_moving_obstacle() const { return !moving_slots_.empty(); }

  /// Adds fluid particles at `positions` [m] with velocity `velocity` [m/s] and colour `rgba`
  /// (packed Rgba8), e.g. from an emitter. Positions outside the container or inside an
  /// obstacle are skipped; at most `max_total` particles exist afterwards. New particles get
  /// the next ids, zero pressure and the rest density until the next step computes theirs.
  /// Returns how many were added.
  std::uint32_t add_particles(std::span<const Vec2> positions, Vec2 velocity, std::uint32_t rgba,
                              std::uint32_t max_total);

  /// Sets every particle's velocity to v(x) [m/s] of its position (an initial condition).
  void set_velocities(const std::function<Vec2(Vec2)>& v);

  /// Live physical parameters (viscosity may change between steps).
  Physics& physics() { return physics_; }
  const Physics& physics() const { return physics_; }

  // --- read-only state -----------------------------------------------------------------------
  std::uint32_t count() const { return n_; }
  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  std::span<const float> x() const { return {x_.data(), n_}; }
  std::span<const float> y() const { return {y_.data(), n_}; }
  std::span<const float> vx() const { return {vx_.data(), n_}; }
  std::span<const float> vy() const { return {vy_.data(), n_}; }
  /// Density [kg/m³] computed in the last step (before its position update).
  std::span<const float> density() const { return {rho_.data(), n_}; }
  std::span<const std::uint32_t> rgba() const { return {rgba_.data(), n_}; }
  std::span<const std::uint32_t> id() const { return {id_.data(), n_}; }
  /// Pressure of particle i [Pa]: WCSPH from the Tait equation; DFSPH from the last
  /// constant-density solve (p_i = ρ_i² Σ κ_i/ρ_i over its iterations).
  float pressure(std::uint32_t i) const;
  std::span<const float> boundary_x() const { return {bx_.data(), nb_}; }
  std::span<const float> boundary_y() const { return {by_.data(), nb_}; }

  const SceneDesc& scene() const { return scene_; }
  const CubicSpline2D& kernel() const { return kernel_; }
  float particle_mass() const { return mass_; }
  /// WCSPH's sound speed c = 10 v_ref [m/s], v_ref = max(√(2|g|H), expected speed, 0.1) with H
  /// the initial fluid height; WCSPH follows live changes of gravity (its density error is
  /// (v/c)²: at a fixed c, gravity turned up 100× compressed the liquid many times over).
  float sound_speed() const { return c_; }
  /// ν [m²/s]: the user's viscosity plus the artificial viscosity α h c / 8 (Monaghan).
  float kinematic_viscosity() const;
  /// The smallest substep [s] any condition may ask for (see solver.cpp): the CFL step at the
  /// speed cap. A frame of length T takes at most ceil(T / min_dt()) substeps.
  double min_dt() const;
  /// Whether a step of at most max_dt [s] integrates the viscosity implicitly
  /// (SolverOptions::viscosity).
  bool viscosity_is_implicit(double max_dt = std::numeric_limits<double>::infinity()) const;
  /// The fastest any particle may be after a step [m/s] (see solver.cpp).
  float speed_cap() const;
  /// Largest particle speed after the last step [m/s].
  float max_speed() const { return max_speed_; }
  float spacing() const { return scene_.spacing; }
  const PhaseTimes& phase_times() const { return times_; }
  const SolverIterations& iterations() const { return iterations_; }

  core::ParticleView2D view() const;
  core::SolidsView2D solids() const;

  /// FNV-1a hash of positions, velocities, colours, ids and time: equal hashes mean equal state.
  std::uint64_t state_hash() const;
  /// Bytes of per-particle solver state (all arrays that step() touches, incl. grid and scratch).
  std::size_t bytes_per_particle() const;

 private:
  void build_boundary();
  void seed_fluid();
  void sort_particles();
  void compute_density();
  void compute_forces();
  /// After a force pass: the external-force hooks add to (ax, acc_y); max_accel_ from both.
  void finish_forces(float* acc_y);
  double choose_dt(double max_dt) const;
  double flow_dt() const;
  double flow_dt(float speed) const;
  double explicit_viscosity_dt(float nu) const;
  void decide_viscosity(double max_dt);  // implicit_viscosity_ for this step
  /// dt from every condition but max_dt, with or without the explicit viscosity limit, the
  /// force condition for at least gravity when with_gravity.
  double step_limit(bool explicit_viscosity, bool with_gravity) const;
  void set_sound_speed();
  static void cap_speed(float& vx, float& vy, float cap2);
  void integrate(float dt, bool kick);
  double step_wcsph(double max_dt);
  double step_dfsph(double max_dt);
  KernelCtx pressure_ctx(float dt, float density_weight);
  void compute_density_factor();
  int pressure_solve(float dt, float density_weight, float tolerance, int min_updates);
  /// Caps every particle's speed at speed_cap() and stores the largest in max_speed_.
  void cap_and_measure_speed();
  /// v ← (v + dt a) · (the settling damping when `damp`), a = (ax, ay).
  void kick(float dt, const float* ax, const float* ay, bool damp);
  // IISPH (iisph.cpp)
  double step_iisph(double max_dt);
  IisphCtx iisph_ctx(float dt);
  void build_neighbours();
  void iisph_forces();
  void iisph_pass(const IisphCtx& c, int pass);  // one pass of iisph.cpp's Pass enum
  int iisph_solve(float dt);
  void write_padding();
  // Implicit viscosity (viscosity.cpp)
  ViscosityCtx viscosity_ctx(float dt);
  int viscosity_solve(float dt);

  SceneDesc scene_;
  SolverOptions options_;
  Physics physics_;
  CubicSpline2D kernel_;
  float mass_ = 0, c_ = 0, tait_b_ = 0;
  float den_min_ = 0;  // DFSPH: smallest factor denominator used
  std::uint32_t n_ = 0, nb_ = 0;
  double time_ = 0;
  std::uint64_t steps_ = 0;
  double last_dt_ = 0;
  float max_speed_ = 0, max_accel_ = 0;
  float fluid_height_ = 0;   // the initial fluid height H of the sound speed
  float sound_gravity_ = 0;  // the |g| the sound speed was set for
  bool implicit_viscosity_ = false;  // this step's viscosity is the implicit solve
  float damping_tau_ = 0;  // > 0 only while settling

  // Fluid particles (hot: x..pr; cold: rgba, id). Each array has kPad extra entries.
  std::vector<float> x_, y_, vx_, vy_, ax_, ay_, rho_, pr_;
  // DFSPH only: the non-pressure y acceleration (x goes to ax_), so that β in pr_ survives the
  // force pass and the step reuses the β of the previous step's end (same positions).
  std::vector<float> fy_;
  std::vector<std::uint32_t> rgba_, id_, scratch_u32_;
  // Boundary particles, sorted once by cell.
  std::vector<float> bx_, by_;
  core::UniformGrid grid_, bgrid_;

  // Static obstacles, then the moving obstacles (hand outlines) in slot order: the last
  // moving_slots_.size() entries, entry static + k being slot moving_slots_[k].
  std::vector<std::vector<Vec2>> obstacle_polys_;
  std::vector<Box2> obstacle_bounds_;
  std::vector<Vec2> obstacle_velocity_;  // per entry; 0 for the static ones
  std::vector<std::size_t> moving_slots_;
  std::vector<float> block_max_;  // per-block reductions, combined in block order
  std::vector<float> block_peak_;
  NeighbourLists nbs_;  // DFSPH, valid from a density/factor pass to the next position update
  // IISPH: per-step arrays (pr_ holds the pressure p [Pa], kept for the next step's warm
  // start): q = p/ρ², the next iterate of p and q, the source ρ0 − ρ*, the diagonal a_ii (the
  // build stores the factor's denominator there), Σ_b ∇W_ib and the wall-friction tensor
  // Σ_b (dW/dr)/r x_ib x_ibᵀ/(r² + ε²) (xx, xy, yy) over boundary particles.
  std::vector<float> res_, dir_, kdir_, adx_, ady_, diag_, gbx_, gby_, wxx_, wxy_, wyy_;
  NeighbourTable table_;
  CoarseLevel coarse_;  // IISPH's coarse level, rebuilt every solve
  std::uint32_t next_id_ = 0;  // the id the next added particle gets
  std::vector<SolveSums> solve_sums_;  // IISPH: per-block sums of the solve
  // Implicit viscosity: the last solve's velocity change (the next warm start; sorted with the
  // particles, empty until the first solve), then scratch: residual, search direction, A d,
  // the block preconditioner (xx, xy, yy) and, for WCSPH and DFSPH, the wall-friction tensor
  // that IISPH's grid scan stores in wxx_ .. wyy_.
  std::vector<float> vdx_, vdy_;
  bool viscosity_warm_ = false;
  std::vector<float> vrx_, vry_, vpx_, vpy_, vqx_, vqy_, vmxx_, vmxy_, vmyy_;

  PhaseTimes times_;
  SolverIterations iterations_;
  std::vector<std::pair<int, ExternalForce>> forces_;
  int next_force_handle_ = 1;
};

}  // namespace flowsculpt::sph2d
