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
// places (one a thread, any cut). Each block adds its terms in order: the chunks it holds
// whole are summed as they come, into chunks[c], and the terms of the chunks its two ends cut
// (fewer than sum_chunk at each end) are kept, for one thread to total them all after
// (chunked_total). No pass over stored terms: on one thread a pile's sums cost what summing
// them straight did.
template <std::size_t N>
class ChunkedBlock {
 public:
  using Term = std::array<double, N>;
  // the block's places are [first, first + count) of [0, total); chunks: sum_chunks(total)
  void start(std::size_t first, std::size_t count, std::size_t total, Term* chunks) {
    first_ = first;
    end_ = first + count;
    total_ = total;
    chunks_ = chunks;
    place_ = first;
    carry_ = Term{};
    head_.clear();
    tail_.clear();
    // the chunks lying wholly in the block, [begin, end) (the last one may be short)
    const std::size_t begin = (first + sum_chunk - 1) / sum_chunk;
    const std::size_t whole_end = end_ == total ? sum_chunks(total) : end_ / sum_chunk;
    if (whole_end > begin) {
      head_end_ = begin * sum_chunk;
      tail_start_ = end_ == total ? end_ : whole_end * sum_chunk;
    } else {
      head_end_ = tail_start_ = end_;  // all in the head
    }
  }
  void add(const Term& term) {
    if (place_ < head_end_) {
      head_.push_back(term);
    } else if (place_ >= tail_start_) {
      tail_.push_back(term);
    } else {
      for (std::size_t v = 0; v < N; ++v) carry_[v] += term[v];
      if ((place_ + 1) % sum_chunk == 0 || place_ + 1 == total_) {
        chunks_[place_ / sum_chunk] = carry_;
        carry_ = Term{};
      }
    }
    ++place_;
  }
  std::size_t first() const { return first_; }
  std::size_t end() const { return end_; }
  std::size_t head_end() const { return head_end_; }
  std::size_t tail_start() const { return tail_start_; }
  const std::vector<Term>& head() const { return head_; }
  const std::vector<Term>& tail() const { return tail_; }

 private:
  std::size_t first_ = 0, end_ = 0, total_ = 0, place_ = 0, head_end_ = 0, tail_start_ = 0;
  Term* chunks_ = nullptr;
  Term carry_{};
  std::vector<Term> head_, tail_;  // the terms at [first_, head_end_) and [tail_start_, end_)
};

// blocks 0 .. blocks - 1 started one after another, block(b) (its ChunkedBlock) with count(b)
// terms, and chunks sized for all of them; returns the terms' total count
template <std::size_t N, class Count, class Block>
std::size_t start_chunked_blocks(std::size_t blocks, const Count& count, const Block& block,
                                 std::vector<std::array<double, N>>& chunks) {
  std::size_t total = 0;
  for (std::size_t b = 0; b < blocks; ++b) total += count(b);
  chunks.resize(sum_chunks(total));
  for (std::size_t b = 0, first = 0; b < blocks; ++b) {
    block(b).start(first, count(b), total, chunks.data());
    first += count(b);
  }
  return total;
}

// the total of the blocks' terms in chunks: block(b) is block b's ChunkedBlock, the blocks in
// order of their places, every place of [0, total) in one of them
template <std::size_t N, class Block>
std::array<double, N> chunked_total(std::size_t blocks, const Block& block, std::size_t total,
                                    const std::array<double, N>* chunks) {
  std::array<double, N> sum{}, carry{};
  std::size_t p = 0;
  // a term of a chunk the blocks' ends cut, into its chunk's sum, which is added once whole
  auto add = [&](const std::array<double, N>& term) {
    for (std::size_t v = 0; v < N; ++v) carry[v] += term[v];
    if (++p % sum_chunk == 0 || p == total) {
      for (std::size_t v = 0; v < N; ++v) sum[v] += carry[v];
      carry = {};
    }
  };
  for (std::size_t b = 0; b < blocks; ++b) {
    const ChunkedBlock<N>& x = block(b);
    for (const std::array<double, N>& term : x.head()) add(term);
    if (x.head_end() < x.tail_start()) {  // (then both at chunks' starts, or the tail at the end)
      for (std::size_t c = x.head_end() / sum_chunk; c * sum_chunk < x.tail_start(); ++c)
        for (std::size_t v = 0; v < N; ++v) sum[v] += chunks[c][v];
      p = x.tail_start();
    }
    for (const std::array<double, N>& term : x.tail()) add(term);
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
