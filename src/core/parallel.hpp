#pragma once
/// Thread control. The engines parallelize with OpenMP over fixed blocks of particles; results do
/// not depend on the thread count because every reduction runs in a fixed order.
#include <omp.h>

#include <atomic>
#include <thread>

namespace flowsculpt::core {

/// Number of worker threads used by the engines (default: all cores).
inline int thread_count() { return omp_get_max_threads(); }
/// Sets the number of worker threads; n <= 0 restores all cores.
inline void set_thread_count(int n) { omp_set_num_threads(n > 0 ? n : omp_get_num_procs()); }

/// A barrier for the threads of one OpenMP team that spins briefly, then yields its core.
/// A loop of many short phases (an iterative solve) pays a fork and join per phase with
/// OpenMP's own regions: with OMP_WAIT_POLICY=passive — what a machine shared with a renderer
/// needs — each is a futex sleep and wake, tens of µs on a VM (measured: a quarter of the 2D
/// solver's time). One region with this barrier between the phases costs about 100 ns per
/// phase while both threads run, and gives the core away within microseconds when a thread
/// waits on one that the system has descheduled.
class SpinBarrier {
 public:
  explicit SpinBarrier(int threads) : threads_(threads) {}
  void wait() {
    if (threads_ == 1) return;
    const unsigned gen = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
      return;
    }
    for (int spin = 0; generation_.load(std::memory_order_acquire) == gen; ++spin) {
      if (spin < kSpins) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  static constexpr int kSpins = 2000;  // ~10–50 µs of pause before yielding
  const int threads_;
  std::atomic<int> arrived_{0};
  std::atomic<unsigned> generation_{0};
};

}  // namespace flowsculpt::core
