// pancake plot: force on the barrier against time for one or more runs (the paper's Figure 3).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "core/errors.hpp"
#include "plot/force_plot.hpp"

namespace pancake::app {

namespace {
struct PlotOptions {
  std::vector<std::string> runs;
  std::string output;
  double smooth = 0.0;
  std::string title = "Force on the barrier";
  std::vector<std::string> labels;  // one legend entry per run, in order (empty: from each run)
};
}  // namespace

CommandAction add_plot_command(CLI::App& cli) {
  auto opt = std::make_shared<PlotOptions>();
  auto* sub = cli.add_subcommand("plot", "Plot the force on the barrier (kN) against time (s) for one or more runs in one figure");
  sub->add_option("OUT", opt->runs, "run folders written by 'pancake run' (or by 'pancake sweep')")->required();
  sub->add_option("-o,--output", opt->output, "figure file: .pdf, .svg (vector) or .png")->required();
  sub->add_option("--smooth", opt->smooth, "moving average over this many seconds (e.g. one wave period, 8 s)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--title", opt->title, "title above the plot");
  sub->add_option("--label", opt->labels,
                  "legend entry of each run, in the order of the runs: give it once per run (default: H = ... m "
                  "from a sweep's folder name or the run's scene)")
      ->allow_extra_args(false);
  return [opt] {
    if (!opt->labels.empty() && opt->labels.size() != opt->runs.size()) {
      std::string msg = "--label given " + std::to_string(opt->labels.size()) + " time(s) for " +
                        std::to_string(opt->runs.size()) + " run(s): give one per run, in the order of the runs";
      throw InputError(msg);
    }
    std::vector<ForceSeries> series;
    for (const auto& dir : opt->runs) {
      ForceSeries s = smoothed(read_force_series(dir), opt->smooth);
      if (s.t.empty()) {
        std::string msg = dir;
        msg += ": the run is shorter than the --smooth window (";
        msg += std::to_string(opt->smooth);
        msg += " s)";
        throw InputError(msg);
      }
      if (!opt->labels.empty()) s.label = opt->labels[series.size()];
      series.push_back(std::move(s));
    }
    plot_barrier_force(series, opt->output, opt->title);
    std::printf("wrote %s (%zu runs)\n", opt->output.c_str(), series.size());
    return exit_ok;
  };
}

}  // namespace pancake::app
