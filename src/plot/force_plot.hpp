// Force on the barrier against time for one or more runs in one figure (the paper's
// Figure 3), drawn by PLplot's cairo drivers: vector PDF and SVG, or PNG.
#pragma once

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

// the figure, its format from the file's extension (.pdf, .svg, .png); force in kN
void plot_barrier_force(const std::vector<ForceSeries>& runs, const std::filesystem::path& file,
                        const std::string& title);

}  // namespace pancake
