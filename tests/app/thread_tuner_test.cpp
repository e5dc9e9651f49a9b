#include "app/thread_tuner.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace pancake::app {
namespace {

// steps of `floes` floes whose wall time is cost(threads) per floe-step, until `steps` have run;
// returns the thread count of each step
std::vector<int> drive(ThreadTuner& tuner, int steps, std::size_t floes, const std::function<double(int)>& cost) {
  std::vector<int> used;
  for (int k = 0; k < steps; ++k) {
    const int t = tuner.threads();
    used.push_back(t);
    tuner.add_step(cost(t) * static_cast<double>(floes), floes);
  }
  return used;
}

TEST(ThreadTuner, CandidatesAreTheUsableCoresAndTheirHalves) {
  EXPECT_EQ(ThreadTuner(8).candidates(), (std::vector<int>{8, 4, 2, 1}));
  EXPECT_EQ(ThreadTuner(6).candidates(), (std::vector<int>{6, 3, 1}));
  EXPECT_EQ(ThreadTuner(2).candidates(), (std::vector<int>{2, 1}));
  EXPECT_EQ(ThreadTuner(1).candidates(), (std::vector<int>{1}));
  EXPECT_EQ(ThreadTuner(0).candidates(), (std::vector<int>{1}));
  EXPECT_GE(usable_cpus(), 1);
}

TEST(ThreadTuner, OneUsableCoreNeverSwitches) {
  ThreadTuner tuner(1, 0.01, 2);
  const std::vector<int> used = drive(tuner, 1000, 100, [](int) { return 1e-6; });
  for (int t : used) ASSERT_EQ(t, 1);
  EXPECT_EQ(tuner.steps_by_threads().at(1), 1000u);
}

// A loaded machine: each step on 2 threads costs 6 times what it costs on one (the shortened
// paper scene with two other runs going). After one window on each, the tuner steps on one.
TEST(ThreadTuner, PicksOneThreadWhenTwoAreSlower) {
  // windows of 10 ms; 100 floes at 1 us (one thread) or 6 us (two) per floe-step: 0.1 or
  // 0.6 ms a step, so a window is 100 steps on one thread and 17 on two
  ThreadTuner tuner(2, 0.01, 1000);
  const std::vector<int> used = drive(tuner, 400, 100, [](int t) { return t == 1 ? 1e-6 : 6e-6; });
  EXPECT_EQ(used.front(), 2);  // all the usable cores first
  // the trial of 2 threads lasts one window (17 steps), then one of one thread, then it stays
  int switches = 0;
  for (std::size_t k = 1; k < used.size(); ++k) switches += used[k] != used[k - 1];
  EXPECT_EQ(switches, 1);
  EXPECT_EQ(used.back(), 1);
  EXPECT_EQ(tuner.steps_by_threads().at(2), 17u);
  EXPECT_EQ(tuner.steps_by_threads().at(1), 383u);
}

// An idle machine with many floes: two threads are faster, and stay after their trial against one.
TEST(ThreadTuner, KeepsAllCoresWhenTheyAreFaster) {
  ThreadTuner tuner(2, 0.01, 1000);
  const std::vector<int> used = drive(tuner, 400, 1000, [](int t) { return t == 1 ? 1.05e-6 : 0.55e-6; });
  EXPECT_EQ(used.front(), 2);
  EXPECT_EQ(used.back(), 2);
  // one window of 2 (19 steps of 0.55 ms), one of 1 (10 steps of 1.05 ms), then 2 again
  EXPECT_EQ(tuner.steps_by_threads().at(1), 10u);
}

// The machine's load changes: once two threads become the faster, the next trials find it.
TEST(ThreadTuner, TriesAgainAfterHolding) {
  ThreadTuner tuner(2, 0.01, 5);  // trials again after 5 windows held
  bool loaded = true;
  auto cost = [&](int t) { return t == 1 ? 1e-6 : (loaded ? 6e-6 : 0.5e-6); };
  drive(tuner, 300, 100, cost);
  EXPECT_EQ(tuner.threads(), 1);
  loaded = false;
  const std::vector<int> after = drive(tuner, 2000, 100, cost);
  EXPECT_EQ(after.back(), 2);
  // and back when the load returns
  loaded = true;
  const std::vector<int> again = drive(tuner, 2000, 100, cost);
  EXPECT_EQ(again.back(), 1);
}

// A window needs its few steps as well as its time: a step that alone outlasts the window
// (the first on a new thread count, waking its threads) does not decide on its own.
TEST(ThreadTuner, AWindowHoldsAtLeastFiveSteps) {
  ThreadTuner tuner(2, 1e-9, 1000);
  const std::vector<int> used = drive(tuner, 12, 10, [](int t) { return t == 1 ? 1e-6 : 2e-6; });
  for (int k = 0; k < 5; ++k) EXPECT_EQ(used[k], 2) << k;
  for (int k = 5; k < 10; ++k) EXPECT_EQ(used[k], 1) << k;
  EXPECT_EQ(used[10], 1);  // one thread was faster
}

}  // namespace
}  // namespace pancake::app
