// The few OpenMP queries the core needs, with one-thread answers when built without OpenMP,
// and its per-floe loops' threading.
#pragma once

#include <algorithm>
#include <array>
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

// Sums in chunks, whose bits do not depend on how the terms are shared among threads: the
// terms, in order, summed sum_chunk at a time (each chunk from zero, in order), and then the
// chunks' sums in order from zero. The chunks are fixed by the terms' places alone, so a
// thread can sum the chunks of its own terms where they lie, and only the chunks' sums (one
// number for sum_chunk terms) come to one thread to be totalled: summed term by term there,
// the terms of a pile's contacts and floes were about 3% of its step on two threads, all of
// it with the other thread waiting. sum_chunk floes are within a few lines of memory, so a
// thread's chunks of a per-floe sum hold nearly the floes its static block of the loops
// holds.
inline constexpr std::size_t sum_chunk = 16;

// chunks of `total` terms
inline std::size_t sum_chunks(std::size_t total) { return (total + sum_chunk - 1) / sum_chunk; }

// the sum over i < n of term(i) in chunks (above); where the loop is parallel each thread
// sums its static block of the chunks
inline std::vector<double>& chunked_sum_scratch() {
  thread_local std::vector<double> chunks;
  return chunks;
}
template <class Term>
double chunked_sum(std::size_t n, const Term& term) {
  const std::size_t nc = sum_chunks(n);
  auto chunk = [&](std::size_t c) {
    double s = 0.0;
    const std::size_t end = std::min(n, (c + 1) * sum_chunk);
    for (std::size_t i = c * sum_chunk; i < end; ++i) s += term(i);
    return s;
  };
  double sum = 0.0;
  if (!parallel_loop(n)) {
    for (std::size_t c = 0; c < nc; ++c) sum += chunk(c);
    return sum;
  }
  std::vector<double>& chunks = chunked_sum_scratch();
  chunks.resize(nc);
  double* out = chunks.data();
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < nc; ++c) out[c] = chunk(c);
  for (std::size_t c = 0; c < nc; ++c) sum += out[c];
  return sum;
}

// The same over a sequence of `total` terms of N numbers each, cut into blocks of consecutive
// places (one a thread, any cut). A block holding places [first, first + count) sums the
// chunks lying wholly in it into chunks[c] ...
template <std::size_t N>
void sum_whole_chunks(const std::array<double, N>* terms, std::size_t first, std::size_t count, std::size_t total,
                      std::array<double, N>* chunks) {
  const std::size_t end = first + count;
  for (std::size_t c = (first + sum_chunk - 1) / sum_chunk; c * sum_chunk < end; ++c) {
    const std::size_t chunk_end = std::min(total, (c + 1) * sum_chunk);
    if (chunk_end > end) break;
    std::array<double, N> s{};
    for (std::size_t p = c * sum_chunk; p < chunk_end; ++p)
      for (std::size_t v = 0; v < N; ++v) s[v] += terms[p - first][v];
    chunks[c] = s;
  }
}
// ... and then one thread totals them, block by block in order: block(b) gives block b's
// terms and count; the chunks cut by the blocks' ends are summed here, term by term
template <std::size_t N, class Block>
std::array<double, N> chunked_total(std::size_t blocks, const Block& block, std::size_t total,
                                    const std::array<double, N>* chunks) {
  std::array<double, N> sum{}, carry{};
  std::size_t first = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const auto [terms, count] = block(b);
    const std::size_t end = first + count;
    std::size_t p = first;
    while (p < end) {
      const std::size_t c = p / sum_chunk;
      const std::size_t chunk_end = std::min(total, (c + 1) * sum_chunk);
      if (p == c * sum_chunk && chunk_end <= end) {
        for (std::size_t v = 0; v < N; ++v) sum[v] += chunks[c][v];
        p = chunk_end;
        continue;
      }
      if (p == c * sum_chunk) carry = {};
      for (; p < std::min(chunk_end, end); ++p)
        for (std::size_t v = 0; v < N; ++v) carry[v] += terms[p - first][v];
      if (p == chunk_end)
        for (std::size_t v = 0; v < N; ++v) sum[v] += carry[v];
    }
    first = end;
  }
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
