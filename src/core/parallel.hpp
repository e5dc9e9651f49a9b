// The few OpenMP queries the core needs, with one-thread answers when built without OpenMP.
#pragma once

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pancake {

inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}
inline int thread_index() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
inline int thread_count() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

}  // namespace pancake
