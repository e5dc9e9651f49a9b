// series.csv: one row per output.series_interval with the barrier force (mean over the
// interval, and its peak) and the energy ledger.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/world.hpp"

namespace pancake {

class SeriesRecorder {
 public:
  static const char* header();

  // called after every step with the world as it is now
  void add_step(const World& world);
  // a row for the interval that just ended; resets the interval sums
  void add_row(const World& world);

  // the whole file so far (header and rows)
  const std::string& text() const { return text_; }
  void set_text(std::string t) { text_ = std::move(t); }
  void write(const std::filesystem::path& file) const;

  // interval sums, saved in checkpoints
  double force_time = 0.0;   // N s
  double interval_time = 0.0;  // s
  double peak_force = 0.0;   // N

 private:
  std::string text_ = std::string(header()) + "\n";
};

}  // namespace pancake
