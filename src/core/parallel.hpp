// The few OpenMP queries the core needs, with one-thread answers when built without OpenMP,
// and its per-floe loops' threading.
#pragma once

#include <cstddef>
#include <vector>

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

// a value on cache lines of its own, for what each thread writes in a vector of them: side by
// side, two threads' containers would share a line, and every push_back writes the
// container's end pointer (between the two cores of the machine this was measured on, a line
// takes ~250 ns to move; in a pile's step the threads' pushes went back and forth ~10^5 times)
template <class T>
struct alignas(64) Padded {
  T value;
};

// below this many floes a per-floe loop runs on one thread: starting threads would cost more
// than the loop (results never depend on it: each floe is computed on its own)
inline constexpr std::size_t parallel_min_floes = 256;

// whether a per-floe loop over n floes opens an OpenMP region: enough floes, and more than one
// thread to share them
inline bool parallel_loop(std::size_t n) { return n >= parallel_min_floes && max_threads() > 1; }

// for (std::size_t i = 0; i < count; ++i) BODY, on the threads in static blocks when
// `parallel`, else as a plain loop. An OpenMP `if` clause that is false still starts a team of
// one, and ends it in a barrier whose release is a futex system call: about 10% of a sphere's
// step on one thread, over the six loops. Each i must be computed on its own, so the bits do
// not depend on the thread count. BODY is a braced block (`continue` works as in any loop); a
// macro and not a function taking a lambda, as a lambda's captures are reloaded after each of
// Eigen's stores, which may alias anything, and a body called from two loops is not inlined.
#define PANCAKE_FOR_EACH_INDEX(parallel, i, count, ...)                 \
  do {                                                                 \
    const std::size_t pancake_count_ = (count);                        \
    if (parallel) {                                                    \
      _Pragma("omp parallel for schedule(static)")                     \
      for (std::size_t i = 0; i < pancake_count_; ++i) __VA_ARGS__     \
    } else {                                                           \
      for (std::size_t i = 0; i < pancake_count_; ++i) __VA_ARGS__     \
    }                                                                  \
  } while (false)

// the sum over i < n of term(i), in order from i = 0: the same bits as a plain loop's sum.
// Where the loop is parallel the terms are computed on the threads, each for the floes its
// static block holds, and only they (8 bytes a floe) come to this thread to be summed: a
// whole-array pass here would move each floe's lines from the other core's cache and back.
// The terms go to one scratch array per calling thread, whoever calls
inline std::vector<double>& ordered_sum_terms() {
  thread_local std::vector<double> terms;
  return terms;
}
template <class Term>
double ordered_sum(std::size_t n, const Term& term) {
  double sum = 0.0;
  if (!parallel_loop(n)) {
    for (std::size_t i = 0; i < n; ++i) sum += term(i);
    return sum;
  }
  std::vector<double>& terms = ordered_sum_terms();
  terms.resize(n);
  double* t = terms.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) t[i] = term(i);
  for (std::size_t i = 0; i < n; ++i) sum += t[i];
  return sum;
}

// PANCAKE_FOR_EACH_INDEX whose BODY also ORs into the std::uint64_t `bits` (the caller's),
// which the threads' parts are ORed into at the end (an OpenMP reduction). (The first
// parameter is not named `parallel`: the pragma's word would be replaced by it.)
#define PANCAKE_PRAGMA(...) _Pragma(#__VA_ARGS__)
#define PANCAKE_FOR_EACH_INDEX_OR(threaded, i, count, bits, ...)                        \
  do {                                                                                 \
    const std::size_t pancake_count_ = (count);                                        \
    if (threaded) {                                                                    \
      PANCAKE_PRAGMA(omp parallel for schedule(static) reduction(| : bits))            \
      for (std::size_t i = 0; i < pancake_count_; ++i) __VA_ARGS__                     \
    } else {                                                                           \
      for (std::size_t i = 0; i < pancake_count_; ++i) __VA_ARGS__                     \
    }                                                                                  \
  } while (false)

}  // namespace pancake
