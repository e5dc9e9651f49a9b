// pancake study accuracy: what each approximation's accuracy costs in run time.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "app/commands.hpp"
#include "core/errors.hpp"
#include "study/accuracy.hpp"

namespace pancake::app {

namespace {
struct StudyOptions {
  std::string name;
  std::string output = "media/study";
  bool quick = false;
};

// the output folder, created if absent; a path that is a file, or cannot be made, is bad input
void prepare_output(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    std::string msg = "-o ";
    msg += dir.string();
    msg += ": exists and is not a folder";
    throw InputError(msg);
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::string msg = "-o ";
    msg += dir.string();
    msg += ": cannot create the folder (";
    msg += ec.message();
    msg += ")";
    throw InputError(msg);
  }
}
}  // namespace

CommandAction add_study_command(CLI::App& cli) {
  auto opt = std::make_shared<StudyOptions>();
  auto* sub = cli.add_subcommand("study", "Measure error against run time for each accuracy knob (time step, buoyancy, rotation, contact manifold)");
  sub->add_option("NAME", opt->name, "study name: accuracy")->required()->check(CLI::IsMember({"accuracy"}));
  sub->add_option("-o,--output", opt->output, "folder for the CSV, Markdown table and plots (default media/study)");
  sub->add_flag("--quick", opt->quick, "a reduced set of settings and shorter problems (under 30 s; for the tests)");
  // the options must outlive parsing: the action owns them
  return [opt] {
    const std::filesystem::path dir = opt->output;
    prepare_output(dir);
    // one thread: the wall times compare settings, not the machine's cores
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    study::StudyConfig config;
    config.quick = opt->quick;
    config.short_paper_scene = std::filesystem::path(PANCAKE_SOURCE_DIR) / "scenes/paper/short-H3.5.toml";
    if (!std::filesystem::exists(config.short_paper_scene)) {
      std::fprintf(stderr, "pancake study: %s not found: the energy-balance problem is left out\n",
                   config.short_paper_scene.c_str());
      config.short_paper_scene.clear();
    }
    config.on_row = [](const study::Measurement& m) {
      std::printf("%-10s %-34s %-44s error %-10.3g %s %.4g %s\n", m.knob.c_str(), m.problem.c_str(), m.setting.c_str(),
                  m.error, m.steps == 0 ? "cost" : "wall", m.steps == 0 ? m.wall_seconds * 1e6 : m.wall_seconds,
                  m.steps == 0 ? "us/call" : "s");
      std::fflush(stdout);
    };
    const study::StudyResult result = study::run_accuracy_study(config);
    study::write_csv(result, dir / "accuracy.csv");
    study::write_markdown(result, dir / "accuracy.md");
    const auto plots = study::write_plots(result, dir);
    for (const auto& r : result.references)
      std::printf("reference %s: changes by %.3g at half its step (smallest error reported %.3g)\n", r.problem.c_str(),
                  r.change, r.smallest_error);
    std::printf("wrote %s, %s and %zu plots in %.1f s\n", (dir / "accuracy.csv").c_str(), (dir / "accuracy.md").c_str(),
                plots.size(), result.wall_seconds);
    return exit_ok;
  };
}

}  // namespace pancake::app
