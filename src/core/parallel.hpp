#pragma once
/// Thread control. The engines parallelize with OpenMP over fixed blocks of particles; results do
/// not depend on the thread count because every reduction runs in a fixed order.
#include <omp.h>

namespace flowsculpt::core {

/// Number of worker threads used by the engines (default: all cores).
inline int thread_count() { return omp_get_max_threads(); }
/// Sets the number of worker threads; n <= 0 restores all cores.
inline void set_thread_count(int n) { omp_set_num_threads(n > 0 ? n : omp_get_num_procs()); }

}  // namespace flowsculpt::core
