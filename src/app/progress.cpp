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

void RateWindow::add(double wall, double sim) {
  // the newest sample moves on until it is window/30 past the one before it
  if (samples_.size() >= 2 && wall - samples_[samples_.size() - 2].first < window_ / 30.0)
    samples_.back() = {wall, sim};
  else
    samples_.push_back({wall, sim});
  // keep the newest sample that is at least a window old, and everything after it
  while (samples_.size() > 2 && wall - samples_[1].first >= window_) samples_.pop_front();
}

double RateWindow::rate() const {
  if (samples_.size() < 2) return 0.0;
  const auto& [w0, s0] = samples_.front();
  const auto& [w1, s1] = samples_.back();
  return w1 > w0 ? (s1 - s0) / (w1 - w0) : 0.0;
}

Progress::Progress(double total_sim_time, bool quiet)
    : total_(total_sim_time), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

void Progress::update(double sim_time, std::size_t floes) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (start_sim_ < 0) {
    start_sim_ = sim_time;
    recent_.add(0.0, sim_time);
  }
  const double since_draw = std::chrono::duration<double>(now - last_draw_).count();
  if (since_draw < (tty_ ? 0.25 : 10.0)) return;
  last_draw_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  recent_.add(wall, sim_time);
  const double rate = recent_.rate();  // simulated s per wall s, over the last ten minutes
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
