#pragma once
/// The one random number generator of flowsculpt: seeded, the same sequence on every platform
/// and standard library (never <random>'s distributions, whose output differs between them).
#include <cstdint>

namespace flowsculpt::core {

/// SplitMix64 (Steele, Lea & Flood 2014; Vigna's reference constants): a tiny, well-mixed
/// 64-bit generator whose output is the same on every platform and standard library.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed = 0) : state_(seed) {}
  constexpr std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1) with 24 random bits (every value exactly representable as float).
  constexpr float uniform() { return float(next() >> 40) * 0x1.0p-24f; }
  /// Uniform in [lo, hi).
  constexpr float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform in [0, 1) with 53 random bits.
  constexpr double uniform_double() { return double(next() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below 2⁻³² for n < 2³²).
  constexpr std::uint32_t below(std::uint32_t n) {
    return std::uint32_t(((next() >> 32) * std::uint64_t(n)) >> 32);
  }

 private:
  std::uint64_t state_;
};

}  // namespace flowsculpt::core
