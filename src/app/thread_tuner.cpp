#include "app/thread_tuner.hpp"

#include <algorithm>
#include <thread>

#ifdef __linux__
#include <sched.h>
#endif

namespace pancake::app {

namespace {

// a window needs a few steps as well as its wall time: the first step on a new count pays for
// waking its threads
constexpr std::uint64_t min_window_steps = 5;

}  // namespace

int usable_cpus() {
#ifdef __linux__
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadTuner::ThreadTuner(int max_threads, double window_seconds, int hold_windows)
    : window_(window_seconds), hold_windows_(std::max(1, hold_windows)) {
  for (int t = std::max(1, max_threads);; t /= 2) {
    candidates_.push_back(t);
    if (t == 1) break;
  }
  rate_.assign(candidates_.size(), 0.0);
  if (candidates_.size() > 1) start_trials();
}

void ThreadTuner::start_trials() {
  trying_ = true;
  trial_ = 0;
  current_ = 0;
}

bool ThreadTuner::add_step(double seconds, std::size_t floes) {
  ++steps_by_threads_[threads()];
  if (candidates_.size() == 1) return false;
  seconds_ += seconds;
  floe_steps_ += static_cast<double>(floes);
  ++steps_;
  if (seconds_ < window_ || steps_ < min_window_steps) return false;

  const double rate = seconds_ > 0.0 ? floe_steps_ / seconds_ : 0.0;
  seconds_ = floe_steps_ = 0.0;
  steps_ = 0;
  const std::size_t before = current_;
  if (trying_) {
    rate_[trial_] = rate;
    if (++trial_ < candidates_.size()) {
      current_ = trial_;
    } else {
      // the fastest; a tie keeps the larger count (listed first)
      current_ = static_cast<std::size_t>(std::max_element(rate_.begin(), rate_.end()) - rate_.begin());
      trying_ = false;
      held_ = 0;
    }
  } else if (++held_ >= hold_windows_) {
    start_trials();
  }
  return current_ != before;
}

}  // namespace pancake::app
