// The threading helpers: an ordered sum has a plain loop's bits on any thread count.
#include "core/parallel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"

namespace pancake {
namespace {

TEST(OrderedSum, HasThePlainLoopsBitsOnAnyThreadCount) {
  // terms spread over twelve orders of magnitude with both signs: a sum in any other order
  // (threads' partial sums, a reduction) rounds differently
  const std::size_t n = 20000;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = std::sin(0.37 * static_cast<double>(i)) * std::pow(10.0, static_cast<double>(i % 13) - 6.0);
  double plain = 0.0;
  for (double v : x) plain += v;
  double pairwise = 0.0;
  for (std::size_t i = 0; i < n; i += 2) pairwise += x[i] + x[i + 1];
  ASSERT_NE(pairwise, plain);  // the terms do tell orders apart
  for (int threads : {1, 2, 3, 7}) {
    if (!testing::ScopedThreads::runs(threads)) continue;
    const testing::ScopedThreads use(threads);
    EXPECT_EQ(ordered_sum(n, [&](std::size_t i) { return x[i]; }), plain) << threads << " threads";
    // below the parallel size, and none
    EXPECT_EQ(ordered_sum(100, [&](std::size_t i) { return x[i]; }),
              [&] { double s = 0.0; for (std::size_t i = 0; i < 100; ++i) s += x[i]; return s; }())
        << threads << " threads";
    EXPECT_EQ(ordered_sum(0, [&](std::size_t i) { return x[i]; }), 0.0);
  }
}

}  // namespace
}  // namespace pancake
