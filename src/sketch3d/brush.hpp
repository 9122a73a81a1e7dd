#pragma once
/// The 3D brush of [seed001 §4.2]: turns the tracked tip of the input device (a Flystick2 in
/// the paper, any pen or controller here) into newly emitted particles.
///
/// A stroke is a sequence of tip samples (time, position, pointing direction, modulation
/// source values). Between consecutive samples the stroke path is a cubic Hermite curve
/// whose tangents come from the neighbouring samples (Catmull-Rom style, [seed001 §4.2] "cubic Hermite
/// spline interpolation"), so the path passes through every sample and is C¹ there. For each
/// segment the brush emits n = f_density³ · ‖p₁ − p₀‖ particles ([seed001 §4.2]), each uniformly
/// distributed in the volume of a sphere of diameter = brush size whose centre is a uniformly
/// random point of the segment's curve ([seed001 §4.2]: "shifted randomly between the previous and
/// current position"). Size, density and colour follow the source–target modulation of [seed001 §4.4]
/// (modulation.hpp), and so does the spray speed; viscosity k_d ([seed001 eq.4]), colour and the
/// optional spray velocity are fixed per particle at emission.
///
/// Units: lengths in metres, times in seconds, speeds in m/s. f_density is in
/// (particles/m)^(1/3): f³ is the number of particles per metre of stroke. Density 10 gives
/// 1000 particles/m (10 per cm, a grainy trail at a 2–5 cm brush), 20 gives 8000/m, 40 gives
/// 64000/m (640 per cm, a solid tube at 2–5 cm).
///
/// Latency: the tangent at a sample needs the next sample, so a segment is emitted when the
/// sample after its end arrives (one sample, 16.7 ms at 60 Hz); end_stroke() emits the last
/// segment with a one-sided end tangent.
///
/// Deterministic: the output depends only on the settings, the seed, the number of strokes
/// begun before and the samples, never on the platform's <random> (core::SplitMix64, core/random.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/math.hpp"
#include "sketch3d/modulation.hpp"
#include "core/random.hpp"
#include "sketch3d/particles.hpp"

namespace flowsculpt::sketch3d {

/// One tracked sample of the brush tip ([seed001 §4.1]: 60 Hz tracking).
struct TipSample {
  double time = 0.0;                        ///< [s]; strictly increasing within a stroke
  core::Vec3 position{};                    ///< tip position [m]
  core::Vec3 direction{0.0f, 0.0f, -1.0f};  ///< pointing direction (any length > 0; spray)
  float joystick_x = 0.0f;                  ///< modulation source, [-1, 1]
  float joystick_y = 0.0f;                  ///< modulation source, [-1, 1]
  float pressure = 0.0f;                    ///< modulation source, [0, 1] (pen pressure; 0 if none)
  float blow = 0.0f;                        ///< modulation source: the blow level, [0, 1]
  std::array<float, 4> audio{};             ///< modulation sources: microphone level, low, mid, high
};

/// The brush attributes of [seed001 §4.2] plus its modulations ([seed001 §4.4]). Valid ranges are those
/// of the preset format (preset.hpp, docs/presets.md); emission clamps modulated values.
struct BrushSettings {
  float size = 0.03f;                    ///< sphere diameter [m], (0, 1]
  core::Rgba8 color{60, 120, 216, 255};  ///< base colour C_b (sRGB, straight alpha)
  float damping = 0.1f;                  ///< viscosity as k_d of [seed001 eq.4], [0, 1]
  float density = 20.0f;                 ///< f_density [(particles/m)^(1/3)], [0, 200]
  float spray_speed = 0.0f;              ///< initial speed along the direction [m/s], ≥ 0
  float max_stroke_speed = 2.0f;         ///< stroke speed [m/s] at which the velocity source is 1
  std::vector<Modulation> modulations;   ///< at most kMaxModulations
  bool operator==(const BrushSettings&) const = default;
};

/// The most particles one segment may emit; more (a tracking glitch that jumps metres) are
/// dropped and counted in Brush::dropped().
inline constexpr std::size_t kMaxParticlesPerSegment = std::size_t{1} << 20;

/// Finite-difference (Catmull-Rom style) tangent dp/dt [m/s] at sample i:
/// (p[i+1] − p[i−1]) / (t[i+1] − t[i−1]) inside, one-sided (p[1] − p[0]) / (t[1] − t[0]) at
/// the first sample and (p[n−1] − p[n−2]) / (t[n−1] − t[n−2]) at the last. Needs ≥ 2 samples
/// with strictly increasing times.
core::Vec3 hermite_tangent(std::span<const TipSample> samples, std::size_t i);

/// The cubic Hermite curve between two samples, parameterized by time t ∈ [t0, t1]:
///   p(t) = h00(u) p0 + h10(u) Δt m0 + h01(u) p1 + h11(u) Δt m1,  u = (t − t0) / Δt,
/// with the tangents m0, m1 as velocities [m/s]. p(t0) = p0, p(t1) = p1, p'(t0) = m0,
/// p'(t1) = m1; consecutive segments share the sample and its tangent, so the path is C¹.
struct HermiteSegment {
  double t0 = 0.0, t1 = 1.0;  ///< [s], t1 > t0
  core::Vec3 p0{}, p1{};      ///< end positions [m]
  core::Vec3 m0{}, m1{};      ///< end tangents dp/dt [m/s]
  /// Position at time t [m] (evaluated in double, rounded to float).
  core::Vec3 position(double t) const;
  /// Velocity dp/dt at time t [m/s].
  core::Vec3 velocity(double t) const;
  /// The chord length ‖p1 − p0‖ [m] that [seed001 §4.2]'s count formula uses.
  float chord() const;
};

/// The segment between samples i and i+1 with tangents hermite_tangent(samples, i) and
/// hermite_tangent(samples, i + 1). This is exactly the curve Brush emits along.
HermiteSegment hermite_segment(std::span<const TipSample> samples, std::size_t i);

/// Turns tip samples into ParticleInits ([seed001 §4.2]). Not thread-safe; one per brush tip.
/// Usage: begin_stroke(first sample) when the trigger is pressed, add_sample() for each later
/// sample, end_stroke() when it is released. Output is appended to a caller-owned vector, so
/// reusing it allocates nothing after warm-up.
class Brush {
 public:
  explicit Brush(BrushSettings settings = {}, std::uint64_t seed = 1);

  /// Replaces the settings; takes effect from the next segment emitted.
  void set_settings(BrushSettings settings) { settings_ = std::move(settings); }
  const BrushSettings& settings() const { return settings_; }

  /// Starts a stroke at `first` (ends a stroke in progress first, appending its last segment
  /// to `out`). Resets the fractional carry and re-seeds the generator from (seed, stroke
  /// number), so stroke k is reproducible by itself. Returns the number appended.
  std::size_t begin_stroke(const TipSample& first, std::vector<ParticleInit>& out);

  /// Adds the next sample of the stroke in progress (starts one if none is) and appends the
  /// particles of the segment that became final. A sample whose time is not after the
  /// previous one, or that holds a non-finite number, is ignored (counted in
  /// ignored_samples()). Returns the number appended.
  std::size_t add_sample(const TipSample& s, std::vector<ParticleInit>& out);

  /// Ends the stroke in progress, appending the particles of its last segment. Returns the
  /// number appended (0 when no stroke is in progress).
  std::size_t end_stroke(std::vector<ParticleInit>& out);

  bool in_stroke() const { return count_ > 0; }
  /// The velocity source now: the tip's speed at the newest sample (the one-sided tangent of
  /// hermite_tangent()) / max_stroke_speed; 0 outside a stroke or at its first sample.
  float tip_velocity() const;
  /// Particles emitted since construction.
  std::uint64_t emitted() const { return emitted_; }
  /// Particles not emitted because a segment exceeded kMaxParticlesPerSegment.
  std::uint64_t dropped() const { return dropped_; }
  /// Samples refused by add_sample() (time not increasing or non-finite values).
  std::uint64_t ignored_samples() const { return ignored_; }

  /// The modulation sources at time t on `seg`: joystick, pressure, blow and audio
  /// interpolated linearly between the samples a and b that bound it, velocity =
  /// ‖p'(t)‖ / max_stroke_speed.
  SourceValues sources_at(const HermiteSegment& seg, const TipSample& a, const TipSample& b,
                          double t) const;

 private:
  std::size_t emit_segment(std::size_t i, std::vector<ParticleInit>& out);

  BrushSettings settings_;
  std::uint64_t seed_;
  core::SplitMix64 rng_;
  std::array<TipSample, 4> window_{};  ///< the last ≤ 4 samples of the stroke, oldest first
  std::size_t count_ = 0;              ///< samples in window_
  double carry_ = 0.0;                 ///< fractional particle count carried to the next segment
  std::uint64_t strokes_ = 0;
  std::uint64_t emitted_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t ignored_ = 0;
};

}  // namespace flowsculpt::sketch3d
