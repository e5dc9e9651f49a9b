// pancake figure fig2: the paper's Figure 2, four snapshots 2 s apart in front of the barrier.
#include <memory>
#include <string>

#include "app/commands.hpp"

namespace pancake::app {

namespace {
struct FigureOptions {
  std::string name;
  std::string run_dir;
  std::string output;
};
}  // namespace

CommandAction add_figure_command(CLI::App& cli) {
  auto opt = std::make_shared<FigureOptions>();
  auto* sub = cli.add_subcommand("figure", "Make one of the paper's figures from a run (fig2: four snapshots 2 s apart)");
  sub->add_option("NAME", opt->name, "figure name: fig2")->required()->check(CLI::IsMember({"fig2"}));
  sub->add_option("OUT", opt->run_dir, "run folder written by 'pancake run'")->required();
  sub->add_option("-o,--output", opt->output, "image file (.png)")->required();
  // the options must outlive parsing: the action owns them
  return [opt] { return not_available_yet("figure", "the OpenGL renderer"); };
}

}  // namespace pancake::app
