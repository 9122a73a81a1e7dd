#pragma once
/// The engine-side description of a 2D liquid scene ([seed000 §4]–[seed000 §5]), in SI units. Plain data:
/// io/scene_json.hpp parses and validates it from files; tests and benches build it in code.
#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/math.hpp"

namespace flowsculpt::sph2d {

using core::Box2;
using core::Rgba8;
using core::Vec2;

/// Which pressure solver a scene uses.
enum class PressureSolver {
  kWcsph,  ///< weakly compressible SPH with the Tait equation ([seed000 §4], the paper's method)
  /// Divergence-free SPH (Bender & Koschier 2015): an iterative pressure solve keeps the density
  /// within 0.1% of ρ0 and the velocity field divergence-free, so the time step follows the flow
  /// speed instead of the speed of sound (about 10x fewer steps).
  kDfsph,
  /// Implicit incompressible SPH: the pressure Poisson equation of Ihmsen et al. (2014),
  /// solved by warm-started conjugate gradients with the free surface at p = 0, so confined
  /// fluid resists compression and expansion alike while a free surface stays free.
  /// Flow-speed time steps (docs/performance.md): the default.
  kIisph,
};

/// The name of a solver in scene files and on the command line: "wcsph", "dfsph", "iisph".
const char* solver_name(PressureSolver s);
/// The solver of a name (see solver_name); false when there is none.
bool solver_from_name(std::string_view name, PressureSolver& out);
/// What a scene file or a command line may say: "\"wcsph\", \"dfsph\" or \"iisph\"".
inline constexpr const char* kSolverNames = "\"wcsph\", \"dfsph\" or \"iisph\"";

/// A rectangle of fluid, filled on the particle lattice.
struct FluidBlock {
  Box2 box;              ///< [m], inside the container
  Rgba8 color{40, 110, 200, 255};
};

/// A polygon of fluid (any simple or self-intersecting outline; winding-number inside).
struct FluidPolygon {
  std::vector<Vec2> points;  ///< >= 3 vertices [m]
  Rgba8 color{40, 110, 200, 255};
};

/// A static solid polygon that the fluid flows around.
struct Obstacle {
  std::vector<Vec2> points;  ///< >= 3 vertices [m]
};

/// Horizontal colour stripes over the fluid ([seed000 §5]: makes mixing visible). When enabled,
/// overrides block colours: particle colour = colors[floor((y - container.lo.y) / width) % n].
struct Stripes {
  bool enabled = false;
  float width = 0.05f;  ///< stripe height [m], > 0
  std::vector<Rgba8> colors;
};

/// Physical parameters. Viscosity is live: Solver::params() may change it between steps.
struct Physics {
  float rest_density = 1000.0f;  ///< ρ0 [kg/m³], water = 1000
  Vec2 gravity{0.0f, -9.81f};    ///< g [m/s²]
  float viscosity = 1.0e-6f;     ///< kinematic viscosity ν [m²/s], water = 1e-6, 0..1
  /// Largest speed the user's tools are expected to impose [m/s] (0: gravity alone sets it).
  /// Together with the fluid height it sets the speed of sound; the user never tunes c itself.
  float expected_speed = 0.0f;
  /// Artificial viscosity α (Monaghan) for WCSPH stability, 0..1; adds ν_art = α h c / 8.
  float artificial_viscosity = 0.02f;
  /// Wall friction, 0 (free slip) .. 1 (no slip: the fluid's viscosity acts against the walls).
  float wall_friction = 1.0f;
  PressureSolver solver = PressureSolver::kIisph;
};

struct SceneDesc {
  std::string name;
  Box2 container{{0, 0}, {1, 1}};  ///< the closed box the fluid lives in [m]
  float spacing = 0.01f;           ///< initial particle spacing dx [m]
  Physics physics;
  std::vector<FluidBlock> blocks;
  std::vector<FluidPolygon> polygons;
  std::vector<Obstacle> obstacles;
  Stripes stripes;
  /// Seconds of damped settling before t = 0 (Solver::settle), 0..60: a tank that starts at rest.
  float settle = 0.0f;
  /// The most fluid particles an emitter may fill the scene up to (ShapeEngine, "emit"
  /// Commands), 1..kMaxParticlesLimit; 0: default_max_particles() of the initial count.
  std::uint32_t max_particles = 0;
};

/// The largest max_particles a scene may ask for.
inline constexpr std::uint32_t kMaxParticlesLimit = 10'000'000;

/// The emitters' particle cap of a scene without max_particles: 4 × its initial particle
/// count, at least 10000.
inline std::uint32_t default_max_particles(std::uint32_t initial_count) {
  const std::uint64_t n = 4 * std::uint64_t(initial_count);
  return std::uint32_t(std::clamp<std::uint64_t>(n, 10'000, kMaxParticlesLimit));
}

/// Checks the values an engine needs (positive spacing, fluid inside the container, ...).
/// Returns an error naming the field, e.g. "blocks[1].box: outside the container".
core::Status validate(const SceneDesc& scene);

}  // namespace flowsculpt::sph2d
