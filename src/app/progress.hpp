// Progress of a long run: a bar with simulated time, rate and ETA on a terminal, plain
// periodic lines otherwise, nothing with --quiet.
#pragma once

#include <chrono>
#include <string>

namespace pancake::app {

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
};

std::string format_duration(double seconds);

}  // namespace pancake::app
