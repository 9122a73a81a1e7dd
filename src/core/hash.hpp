#pragma once
/// State hashing for determinism and replay tests.
#include <cstddef>
#include <cstdint>
#include <span>

namespace flowsculpt::core {

/// FNV-1a 64-bit hash, incremental: feed byte ranges in a fixed order.
class Hasher {
 public:
  void bytes(const void* data, std::size_t n);
  template <class T>
  void span(std::span<const T> s) { bytes(s.data(), s.size_bytes()); }
  template <class T>
  void value(const T& v) { bytes(&v, sizeof v); }
  std::uint64_t digest() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

}  // namespace flowsculpt::core
