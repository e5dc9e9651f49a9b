// Force on the barrier against time for one or more runs in one figure (the paper's
// Figure 3), drawn by PLplot's cairo drivers: vector PDF and SVG, or PNG.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pancake {

struct ForceSeries {
  std::string label;      // legend entry, e.g. "H = 3.5 m"
  std::vector<double> t;  // s
  std::vector<double> force;  // N, mean over each series interval
};

// t and barrier_force of a run folder's series.csv; the label from its scene's wave height
// (or the folder's name). Throws InputError naming the file when it cannot be read.
ForceSeries read_force_series(const std::filesystem::path& run_dir);

// centred moving average over a window of `seconds` (0: unchanged)
std::vector<double> smooth(const std::vector<double>& t, const std::vector<double>& y, double seconds);

// the series smoothed over `seconds` and kept only where the whole window lies inside the run
// (the first and last half window are dropped): near the ends a centred window would average
// over fewer samples and bend the curve, e.g. pull it to the floor between the last force
// peaks of a wave-driven pile
ForceSeries smoothed(const ForceSeries& series, double seconds);

// the axes' extent: time 0..t_max, force 0..f_max (kN); from the runs when not given
struct ForcePlotRange {
  double t_max = 0.0;     // s; 0: the last time of the runs
  double force_max = 0.0; // kN; 0: 1.1 x the largest force of the runs
  double t_now = -1.0;    // s; >= 0: draw each run only up to this time (a movie's growing plot)
};

// the figure, its format from the file's extension (.pdf, .svg, .png); force in kN
void plot_barrier_force(const std::vector<ForceSeries>& runs, const std::filesystem::path& file,
                        const std::string& title);

// the same figure drawn into memory (PLplot's memcairo device) as RGBA8, top row first, of
// width x height pixels: what a movie frame shows beside the 3-D view
std::vector<std::uint8_t> plot_barrier_force_rgba(const std::vector<ForceSeries>& runs, const std::string& title,
                                                  int width, int height, const ForcePlotRange& range = {});

}  // namespace pancake
