// The thread count of a run with run.threads = 0 (automatic): the one that steps fastest now.
//
// All the cores a process may use are fastest on an idle machine with many floes, but a step
// ends each of its parallel loops in a barrier, and on a machine whose cores are busy with
// other work a descheduled thread makes the others wait: on the 2-core machine with two other
// runs going, the shortened paper scene stepped 6x slower on 2 threads than on 1. So the run
// times its steps, tries each candidate count (all the usable cores, then halves down to one)
// for a window of wall time, keeps the fastest per floe-step, and tries again after a while,
// since the machine's load and the scene's cost both change. The results never depend on it:
// a step gives the same bits on any thread count, whenever the count changes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace pancake::app {

// the CPUs this process may run on (its affinity mask; taskset narrows it), at least 1
int usable_cpus();

class ThreadTuner {
 public:
  // max_threads: the most to use (>= 1); window_seconds: the wall time each trial and each
  // stretch between decisions lasts; hold_windows: windows the chosen count keeps before the
  // candidates are tried again
  explicit ThreadTuner(int max_threads, double window_seconds = 0.5, int hold_windows = 30);

  // the count to step with now
  int threads() const { return candidates_[current_]; }
  // one step took `seconds` of wall time with `floes` floes, on threads(); true when threads()
  // changed for the next step
  bool add_step(double seconds, std::size_t floes);

  const std::vector<int>& candidates() const { return candidates_; }
  // steps taken on each thread count so far
  const std::map<int, std::uint64_t>& steps_by_threads() const { return steps_by_threads_; }

 private:
  void start_trials();

  std::vector<int> candidates_;   // max, max/2, ..., 1
  std::vector<double> rate_;      // floe-steps per second of each in the latest trials
  double window_;
  int hold_windows_;
  std::size_t current_ = 0;       // index into candidates_
  bool trying_ = false;           // in trials (else holding the best)
  std::size_t trial_ = 0;         // which candidate is on trial
  int held_ = 0;                  // windows held since the last trials
  double seconds_ = 0.0;          // this window so far
  double floe_steps_ = 0.0;
  std::uint64_t steps_ = 0;
  std::map<int, std::uint64_t> steps_by_threads_;
};

}  // namespace pancake::app
