#pragma once
/// A lock-free triple buffer: one writer thread publishes whole values, one reader thread
/// takes the latest one, and neither ever waits for the other (the studio's simulation thread
/// publishes frames this way; the UI draws the newest and never blocks on the simulation).
#include <array>
#include <atomic>

namespace flowsculpt::core {

template <class T>
class TripleBuffer {
 public:
  /// Writer only: the slot to fill next. It stays the writer's until publish().
  T& back() { return slots_[back_]; }

  /// Writer only: makes back() the newest value and hands the writer a free slot (which holds
  /// an older value: the writer overwrites what it needs).
  void publish() { back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex; }

  /// Reader only: takes the newest published value, if one came since the last call. Returns
  /// true when front() changed.
  bool acquire() {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return true;
  }

  /// Reader only: the value taken by the last acquire() (a default T before the first).
  const T& front() const { return slots_[front_]; }

 private:
  static constexpr unsigned kIndex = 3, kFresh = 4;
  std::array<T, 3> slots_{};
  unsigned back_ = 0, front_ = 1;
  std::atomic<unsigned> middle_{2};
};

}  // namespace flowsculpt::core
