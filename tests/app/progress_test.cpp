// The progress line's rate: that of the last ten minutes of wall time.
#include <gtest/gtest.h>

#include "app/progress.hpp"

namespace {

using pancake::app::RateWindow;

TEST(RateWindow, NoRateBeforeTwoSamples) {
  RateWindow w(600.0);
  EXPECT_EQ(w.rate(), 0.0);
  w.add(0.0, 5.0);
  EXPECT_EQ(w.rate(), 0.0);
  w.add(10.0, 7.0);
  EXPECT_DOUBLE_EQ(w.rate(), 0.2);
}

// 1 simulated s per wall s for 600 s, then 0.5: the rate follows the new speed once the
// window has passed, to within the spacing of the samples (window/30 = 20 s: the oldest
// sample kept is 600-620 s old, so at most 20 s of the old speed remain in 600-620 s)
TEST(RateWindow, FollowsTheRecentSpeed) {
  RateWindow w(600.0);
  double sim = 0.0;
  w.add(0.0, sim);
  for (int t = 1; t <= 1300; ++t) {
    sim += t <= 600 ? 1.0 : 0.5;
    w.add(t, sim);
    if (t == 300) {
      EXPECT_DOUBLE_EQ(w.rate(), 1.0);
    }
    if (t == 900) {
      EXPECT_NEAR(w.rate(), 0.75, 0.02);  // half of each, over the last 600 s
    }
  }
  EXPECT_NEAR(w.rate(), 0.5, 20.0 * 0.5 / 600.0 + 1e-12);
  EXPECT_GE(w.rate(), 0.5);
}

}  // namespace
