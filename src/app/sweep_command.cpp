// pancake sweep: one run per value of a key, several at a time, each in its own subfolder.
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"

namespace pancake::app {

namespace {
struct SweepOptions {
  std::string scene;
  std::string vary;
  std::string out;
  int jobs = 0;
};
}  // namespace

CommandAction add_sweep_command(CLI::App& cli) {
  auto opt = std::make_shared<SweepOptions>();
  auto* sub = cli.add_subcommand("sweep", "Run a scene once per value of a key, N runs at a time, each in DIR/KEY=VALUE");
  sub->add_option("SCENE", opt->scene, "scene file (TOML)")->required();
  sub->add_option("--vary", opt->vary, "KEY=V1,V2,... e.g. waves.height=3,3.5,4")->required();
  sub->add_option("-o,--output", opt->out, "folder for the runs")->required();
  sub->add_option("-j,--jobs", opt->jobs, "runs at a time (0: one per core)");
  // the options must outlive parsing: the action owns them
  return [opt] { return not_available_yet("sweep", "the parallel sweep"); };
}

}  // namespace pancake::app
