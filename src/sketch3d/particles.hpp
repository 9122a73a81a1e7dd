#pragma once
/// The particle population of the 3D sketch engine ([seed001 §3.1]), as a structure of arrays.
///
/// Each particle carries what [seed001 §3.1] lists — position, the velocity of the previous
/// step, colour (with alpha), the normalized damping k_d of [seed001 eq.4], a freeze state and its age —
/// plus the active and settled flags ([seed001 §3.1] inactive outside the interaction volume, [seed001 §4.3]
/// settling). Arrays are indexed together; an inactive particle keeps its slot until
/// `compact()` so indices stay stable within one step.
///
/// Memory: 3·4 (x) + 3·4 (v) + 4 (rgba) + 4 (k_d) + 4 (age) + 1 (flags) = 37 bytes per particle,
/// plus whatever scratch the engine keeps per particle (docs/performance.md counts both).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/math.hpp"

namespace flowsculpt::sketch3d {

/// Bits of Particles::flags.
enum ParticleFlag : std::uint8_t {
  kActive = 1u << 0,   ///< simulated and rendered; cleared outside the volume or by the eraser
  kFrozen = 1u << 1,   ///< excluded from simulation until woken by hand or blow ([seed001 §4.6])
  kSettled = 1u << 2,  ///< age exceeded the diffusion time; noise no longer moves it ([seed001 §4.3])
};

/// What a new particle starts with (the brush fixes these at emission, [seed001 §4.2]).
struct ParticleInit {
  core::Vec3 position{};
  core::Vec3 velocity{};  ///< initial speed along the pointing direction (spray), else zero
  core::Rgba8 color{};
  float damping = 0.0f;   ///< k_d in [0, 1] ([seed001 eq.4]): 0 water … 0.9 honey
};

struct Particles {
  std::vector<float> x, y, z;       ///< position [m]
  std::vector<float> vx, vy, vz;    ///< velocity of the previous step [m/s] (temporal smoothing)
  std::vector<std::uint32_t> rgba;  ///< core::Rgba8::packed(), straight alpha
  std::vector<float> kd;            ///< normalized damping k_d ([seed001 eq.4])
  std::vector<float> age;           ///< simulated seconds since emission
  std::vector<std::uint8_t> flags;  ///< ParticleFlag bits

  std::size_t size() const { return x.size(); }

  /// Appends one particle (active, not frozen, not settled, age 0). The caller checks capacity.
  void push(const ParticleInit& p) {
    x.push_back(p.position.x);
    y.push_back(p.position.y);
    z.push_back(p.position.z);
    vx.push_back(p.velocity.x);
    vy.push_back(p.velocity.y);
    vz.push_back(p.velocity.z);
    rgba.push_back(p.color.packed());
    kd.push_back(p.damping);
    age.push_back(0.0f);
    flags.push_back(kActive);
  }

  void reserve(std::size_t n) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &kd, &age}) v->reserve(n);
    rgba.reserve(n);
    flags.reserve(n);
  }

  void clear() {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &kd, &age}) v->clear();
    rgba.clear();
    flags.clear();
  }

  /// Drops inactive particles, keeping the order of the rest (stable, deterministic).
  void compact() {
    std::size_t w = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      if (!(flags[i] & kActive)) continue;
      if (w != i) {
        x[w] = x[i]; y[w] = y[i]; z[w] = z[i];
        vx[w] = vx[i]; vy[w] = vy[i]; vz[w] = vz[i];
        rgba[w] = rgba[i]; kd[w] = kd[i]; age[w] = age[i]; flags[w] = flags[i];
      }
      ++w;
    }
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &kd, &age}) v->resize(w);
    rgba.resize(w);
    flags.resize(w);
  }
};

}  // namespace flowsculpt::sketch3d
