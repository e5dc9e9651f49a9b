// pancake run: simulate a scene into an output folder.
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/runner.hpp"
#include "core/errors.hpp"
#include "scene/scene_file.hpp"

namespace pancake::app {

namespace {
struct RunCommandOptions {
  std::string scene;
  std::string out;
  std::vector<std::string> overrides;
  int threads = -1;
  bool resume = false;
  bool force = false;
  bool quiet = false;
};
}  // namespace

CommandAction add_run_command(CLI::App& cli) {
  auto opt = std::make_shared<RunCommandOptions>();
  auto* sub = cli.add_subcommand("run", "Simulate a scene and write its outputs (series.csv, snapshots/, run.json) to a folder");
  sub->add_option("SCENE", opt->scene, "scene file (TOML, see the README for every key)")->required();
  sub->add_option("-o,--output", opt->out, "output folder; refused when not empty unless --force or --resume")->required();
  sub->add_option("--set", opt->overrides, "override a scene key, e.g. --set waves.height=4.5 (repeatable)");
  sub->add_option("--threads", opt->threads, "worker threads (0: automatic, the count that steps fastest now among all the usable cores and their halves, tried again every ~15 s); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--resume", opt->resume, "continue from the output folder's last checkpoint");
  sub->add_flag("--force", opt->force, "delete the output folder's contents and start over");
  sub->add_flag("-q,--quiet", opt->quiet, "no progress and no summary");
  return [opt] {
    if (opt->resume && opt->force) throw InputError("--resume and --force exclude each other");
    const Scene scene = load_scene(opt->scene, opt->overrides);
    RunOptions ro;
    ro.out = opt->out;
    ro.mode = opt->resume ? FolderMode::resume : opt->force ? FolderMode::force : FolderMode::fresh;
    ro.threads = opt->threads;
    ro.quiet = opt->quiet;
    return run_scene(scene, ro);
  };
}

}  // namespace pancake::app
