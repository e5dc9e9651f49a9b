#include "app/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace pancake::app {

std::string format_duration(double s) {
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s / 60), int(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s / 3600), int(s / 60) % 60);
  return buf;
}

Progress::Progress(double total_sim_time, bool quiet)
    : total_(total_sim_time), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

void Progress::update(double sim_time, std::size_t floes) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (start_sim_ < 0) start_sim_ = sim_time;
  const double since_draw = std::chrono::duration<double>(now - last_draw_).count();
  if (since_draw < (tty_ ? 0.25 : 10.0)) return;
  last_draw_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double rate = wall > 0 ? (sim_time - start_sim_) / wall : 0.0;  // simulated s per wall s
  const double eta = rate > 0 ? (total_ - sim_time) / rate : NAN;
  const double frac = total_ > 0 ? std::min(1.0, sim_time / total_) : 1.0;
  if (tty_) {
    const int width = 30, filled = static_cast<int>(frac * width);
    std::string bar(filled, '#');
    bar.resize(width, '-');
    std::fprintf(stderr, "\r[%s] %5.1f%%  t=%.2f/%.2f s  %.3g sim-s/s  %zu floes  ETA %s   ", bar.c_str(),
                 100 * frac, sim_time, total_, rate, floes, format_duration(eta).c_str());
  } else {
    std::fprintf(stderr, "progress: %5.1f%%  t=%.2f/%.2f s  %.3g sim-s/s  %zu floes  ETA %s\n", 100 * frac,
                 sim_time, total_, rate, floes, format_duration(eta).c_str());
  }
  std::fflush(stderr);
}

void Progress::message(const std::string& line) {
  if (tty_ && !quiet_) std::fprintf(stderr, "\r%*s\r", 110, "");
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

void Progress::finish(double sim_time) {
  if (quiet_) return;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (tty_) std::fprintf(stderr, "\r%*s\r", 110, "");
  std::fprintf(stderr, "done: t=%.3f s simulated in %s\n", sim_time, format_duration(wall).c_str());
}

}  // namespace pancake::app
