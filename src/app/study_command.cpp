// pancake study accuracy: what each approximation's accuracy costs in run time.
#include <memory>
#include <string>

#include "app/commands.hpp"

namespace pancake::app {

namespace {
struct StudyOptions {
  std::string name;
  std::string output = "media";
};
}  // namespace

CommandAction add_study_command(CLI::App& cli) {
  auto opt = std::make_shared<StudyOptions>();
  auto* sub = cli.add_subcommand("study", "Measure error against run time for each accuracy knob (time step, buoyancy, rotation, contact manifold)");
  sub->add_option("NAME", opt->name, "study name: accuracy")->required()->check(CLI::IsMember({"accuracy"}));
  sub->add_option("-o,--output", opt->output, "folder for the CSV, Markdown table and plots");
  // the options must outlive parsing: the action owns them
  return [opt] { return not_available_yet("study", "the accuracy study"); };
}

}  // namespace pancake::app
