// Progress of a long run: a bar with simulated time, rate and ETA on a terminal, plain
// periodic lines otherwise, nothing with --quiet. The rate and the ETA are those of the last
// ten minutes.
#pragma once

#include <chrono>
#include <deque>
#include <string>
#include <utility>

namespace pancake::app {

// The rate of simulated time over the last `window` seconds of wall time (all of it while the
// run is younger): a pile slows a run as it grows, and a paused or resumed run's early rate
// says little about the next hour. Samples are kept at most every window/30 s.
class RateWindow {
 public:
  explicit RateWindow(double window_seconds = 600.0) : window_(window_seconds) {}
  void add(double wall, double sim);
  // simulated s per wall s, 0 until two samples span some time
  double rate() const;

 private:
  double window_;
  std::deque<std::pair<double, double>> samples_;  // (wall, sim), oldest first
};

class Progress {
 public:
  Progress(double total_sim_time, bool quiet);
  // call often; draws at most a few times a second (terminal) or every 10 s (log)
  void update(double sim_time, std::size_t floes);
  void finish(double sim_time);
  // a line for the user (a warning) between progress lines, even with quiet
  void message(const std::string& line);

 private:
  double total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  double start_sim_ = -1.0;
  RateWindow recent_;
};

std::string format_duration(double seconds);

}  // namespace pancake::app
