// The threading helpers: a sum in chunks has the same bits on any thread count and for any cut
// of its terms into blocks.
#include "core/parallel.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "test_support.hpp"

namespace pancake {
namespace {

// terms spread over twelve orders of magnitude with both signs: sums in different orders
// (a plain loop, threads' partial sums, a reduction) round differently
double term(std::size_t i) {
  return std::sin(0.37 * static_cast<double>(i)) * std::pow(10.0, static_cast<double>(i % 13) - 6.0);
}

// the definition, written out: each run of sum_chunk terms from the first summed from zero,
// then the runs' sums
double in_chunks(const std::vector<double>& x) {
  double sum = 0.0;
  for (std::size_t c = 0; c < x.size(); c += sum_chunk) {
    double s = 0.0;
    for (std::size_t i = c; i < std::min(x.size(), c + sum_chunk); ++i) s += x[i];
    sum += s;
  }
  return sum;
}

TEST(ChunkedSum, HasTheSameBitsOnAnyThreadCount) {
  for (const std::size_t n : {std::size_t{20003}, std::size_t{100}, std::size_t{0}}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = term(i);
    double plain = 0.0;
    for (double v : x) plain += v;
    if (n > 1000) {
      ASSERT_NE(in_chunks(x), plain);  // the terms do tell the orders apart
    }
    for (int threads : {1, 2, 3, 7}) {
      if (!testing::ScopedThreads::runs(threads)) continue;
      const testing::ScopedThreads use(threads);
      EXPECT_EQ(chunked_sum(n, [&](std::size_t i) { return x[i]; }), in_chunks(x)) << n << " terms, " << threads << " threads";
    }
  }
}

TEST(ChunkedSum, BlocksCutAnywhereGiveTheSameBits) {
  // 1000 terms of two numbers cut into blocks: none, whole chunks, single terms, empty
  // blocks, blocks within one chunk, a pseudo-random cut. Each block sums the chunks it holds
  // whole, the total the rest: always the definition's bits
  const std::size_t n = 1000;
  std::vector<std::array<double, 2>> x(n);
  std::vector<double> first(n), second(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = {term(i), -3.0 * term(i + 7)};
    first[i] = x[i][0];
    second[i] = x[i][1];
  }
  std::vector<std::vector<std::size_t>> cuts;  // each block's count
  cuts.push_back({n});
  cuts.push_back({0, n, 0});
  cuts.push_back(std::vector<std::size_t>(n / sum_chunk, sum_chunk));
  cuts.back().push_back(n % sum_chunk);
  cuts.push_back(std::vector<std::size_t>(n, 1));
  cuts.push_back({3, 0, 5, 1, n - 9});
  std::vector<std::size_t> random;
  for (std::size_t left = n, k = 1; left > 0; ++k) {
    const std::size_t c = std::min(left, (k * 7919) % 37);
    random.push_back(c);
    left -= c;
  }
  cuts.push_back(random);
  for (std::size_t cut = 0; cut < cuts.size(); ++cut) {
    std::vector<std::array<double, 2>> chunks(sum_chunks(n), {1e300, 1e300});  // to be written
    std::vector<ChunkedBlock<2>> blocks(cuts[cut].size());
    std::size_t at = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      blocks[b].start(at, cuts[cut][b], n, chunks.data());
      for (std::size_t i = at; i < at + cuts[cut][b]; ++i) blocks[b].add(x[i]);
      at += cuts[cut][b];
    }
    ASSERT_EQ(at, n);
    const std::array<double, 2> total =
        chunked_total(blocks.size(), [&](std::size_t b) -> const ChunkedBlock<2>& { return blocks[b]; }, n, chunks.data());
    EXPECT_EQ(total[0], in_chunks(first)) << "cut " << cut;
    EXPECT_EQ(total[1], in_chunks(second)) << "cut " << cut;
  }
}

}  // namespace
}  // namespace pancake
