// pancake plot: force on the barrier against time for one or more runs (the paper's Figure 3).
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"

namespace pancake::app {

namespace {
struct PlotOptions {
  std::vector<std::string> runs;
  std::string output;
  double smooth = 0.0;
};
}  // namespace

CommandAction add_plot_command(CLI::App& cli) {
  auto opt = std::make_shared<PlotOptions>();
  auto* sub = cli.add_subcommand("plot", "Plot the force on the barrier (N) against time (s) for one or more runs");
  sub->add_option("OUT", opt->runs, "run folders written by 'pancake run'")->required();
  sub->add_option("-o,--output", opt->output, "figure file: .pdf, .svg (vector) or .png")->required();
  sub->add_option("--smooth", opt->smooth, "smooth over this many seconds (e.g. one wave period, 8 s)");
  // the options must outlive parsing: the action owns them
  return [opt] { return not_available_yet("plot", "the PLplot figures"); };
}

}  // namespace pancake::app
