#pragma once
/// A lock-free single-producer single-consumer ring of samples: the audio callback pushes,
/// the worker thread pops. push() and pop() never allocate, lock or wait.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace flowsculpt::input::audio {

class SpscRing {
 public:
  /// Holds `capacity` samples (rounded up to a power of two, ≥ 2). Allocates here only.
  explicit SpscRing(std::size_t capacity) {
    std::size_t c = 2;
    while (c < capacity) c *= 2;
    size_ = c;
    data_ = std::make_unique<float[]>(c);
  }

  /// Producer: writes up to n samples (as many as fit), returns how many; the rest are
  /// counted in dropped() (the consumer fell behind).
  std::size_t push(const float* samples, std::size_t n) {
    const std::uint64_t w = write_.load(std::memory_order_relaxed);
    const std::uint64_t r = read_.load(std::memory_order_acquire);
    const std::size_t space = size_ - std::size_t(w - r);
    const std::size_t k = n < space ? n : space;
    for (std::size_t i = 0; i < k; ++i) data_[std::size_t(w + i) & (size_ - 1)] = samples[i];
    write_.store(w + k, std::memory_order_release);
    if (k < n) dropped_.fetch_add(n - k, std::memory_order_relaxed);
    return k;
  }

  /// Consumer: reads up to n samples, returns how many.
  std::size_t pop(float* out, std::size_t n) {
    const std::uint64_t r = read_.load(std::memory_order_relaxed);
    const std::uint64_t w = write_.load(std::memory_order_acquire);
    const std::size_t have = std::size_t(w - r);
    const std::size_t k = n < have ? n : have;
    for (std::size_t i = 0; i < k; ++i) out[i] = data_[std::size_t(r + i) & (size_ - 1)];
    read_.store(r + k, std::memory_order_release);
    return k;
  }

  /// Samples ready for the consumer.
  std::size_t available() const {
    return std::size_t(write_.load(std::memory_order_acquire) -
                       read_.load(std::memory_order_acquire));
  }
  std::size_t capacity() const { return size_; }
  /// Samples the producer could not write since construction.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::size_t size_ = 0;
  std::unique_ptr<float[]> data_;
  alignas(64) std::atomic<std::uint64_t> write_{0};
  alignas(64) std::atomic<std::uint64_t> read_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace flowsculpt::input::audio
