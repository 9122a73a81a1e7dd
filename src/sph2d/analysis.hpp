#pragma once
/// Measurements on a Solver's state for validation tests and benchmarks: the dam-break front,
/// hydrostatic pressure probes, energy, and sanity checks (finite, inside the container).
#include <cstdint>
#include <span>
#include <vector>

#include "sph2d/solver.hpp"

namespace flowsculpt::sph2d {

/// Farthest x [m] of the largest connected body of fluid. Two particles are connected when they
/// are closer than `link` spacings (default 2, the kernel support). Lone splash particles and
/// detached droplets are separate, smaller bodies and are ignored.
float front_x(const Solver& s, float link = 2.0f);

/// Martin & Moyce (1952), 2D collapse of a water column of width a and height 2a: front
/// position Z = x_front / a against T = t √(2g/a).
struct MartinMoyce {
  static constexpr float T[13] = {0.41f, 0.84f, 1.19f, 1.43f, 1.63f, 1.83f, 1.98f,
                                  2.20f, 2.32f, 2.51f, 2.65f, 2.83f, 2.98f};
  static constexpr float Z[13] = {1.11f, 1.22f, 1.44f, 1.67f, 1.89f, 2.11f, 2.33f,
                                  2.56f, 2.78f, 3.00f, 3.22f, 3.44f, 3.67f};
};

/// The Martin & Moyce setup: a column a wide and 2a high at the left wall of a tank 5a x 3a,
/// at `per_a` particles across the column (2 per_a² particles in all).
SceneDesc martin_moyce_scene(float a, int per_a);

/// Result of comparing a simulated front curve with the experiment.
struct FrontError {
  float rms_relative = 0;  ///< sqrt(mean(((Z_sim − Z_exp)/Z_exp)²)) at the experiment's T
  float shift = 0;         ///< constant T shift applied to the simulation, in [0, max_shift]
};

/// Compares a simulated curve (T_sim ascending, Z_sim) with Martin & Moyce. The simulation is
/// shifted later in T by the constant in [0, max_shift] that minimizes the RMS error — the
/// gate-opening allowance used in published comparisons. Samples are interpolated linearly.
FrontError martin_moyce_error(std::span<const float> t_sim, std::span<const float> z_sim,
                              float max_shift = 0.2f);

/// Mean SPH pressure [Pa] of the particles whose y lies within half a spacing of `y` and whose
/// x lies in [x_lo, x_hi].
float mean_pressure_at(const Solver& s, float y, float x_lo, float x_hi);

/// Kinetic energy Σ ½ m |v|² [J per metre of depth].
double kinetic_energy(const Solver& s);

/// Fraction of fluid particles inside `outline` (winding number) or within `dilation` [m] of
/// it: how well a shape is filled (seed 000 fig. 9, the heart demo).
float fraction_inside(const Solver& s, std::span<const Vec2> outline, float dilation);

/// Intersection over union of the fluid and `outline` rasterized on a square grid of `pixel`
/// [m] over the container: a pixel is fluid when a particle centre lies within 0.75 spacing
/// of the pixel centre (the rendered splat), shape when its centre is inside the outline.
float raster_iou(const Solver& s, std::span<const Vec2> outline, float pixel);

/// Area [m²] of the largest void inside the fluid: on a raster of one spacing over the
/// container, a pixel is fluid when a particle centre lies within one spacing of its centre;
/// a void is a 4-connected region of empty pixels that does not reach the raster's border
/// (a hole in the fluid's filled outline). 0 when the fluid has no hole.
float largest_void_area(const Solver& s);

/// Compression (ρ_i − ρ0)/ρ0 of the last step's densities, expansion counted as 0: the largest
/// of any particle and the mean over the particles (the "density error" of a solver).
struct Compression {
  float largest = 0;
  float mean = 0;
};
Compression compression(const Solver& s);

/// Interior particles: those with a full neighbourhood. A particle is at the surface when its
/// kernel support (2h, fluid and boundary particles counted) holds fewer than 80% of the
/// median particle's neighbours; interior when neither it nor any particle within its support
/// is at the surface (so its density sum sees no missing mass). `interior[i]` per particle.
std::vector<bool> interior_particles(const Solver& s);

/// Mean relative density (ρ_i − ρ0)/ρ0 of the last step's densities over interior particles
/// (compression > 0, expansion < 0), and how many there are: whether confined fluid keeps its
/// volume.
struct InteriorDensity {
  float mean = 0;
  std::uint32_t count = 0;
};
InteriorDensity interior_density(const Solver& s);

/// Number of particles outside the container box or with non-finite position or velocity.
std::uint32_t count_escaped_or_invalid(const Solver& s);

}  // namespace flowsculpt::sph2d
