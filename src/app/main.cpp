// pancake: pancake ice in a wave field, simulated and rendered headless.
#include <cstdio>
#include <exception>
#include <vector>

#include "app/commands.hpp"
#include "core/errors.hpp"

int main(int argc, char** argv) {
  using namespace pancake::app;
  CLI::App cli{
      "pancake: a three-dimensional discrete element model of pancake ice floes on waves,\n"
      "drifting toward a barrier, piling up and rafting; rendered headless with OpenGL.\n"
      "Units are SI (m, kg, s, N). Exit status: 0 success, 2 bad input, 3 numerical failure,\n"
      "1 anything else.",
      "pancake"};
  cli.set_version_flag("--version", PANCAKE_VERSION);
  cli.require_subcommand(1);
  cli.fallthrough(false);

  std::vector<std::pair<CLI::App*, CommandAction>> commands;
  auto add = [&](CommandAction (*adder)(CLI::App&)) {
    CommandAction action = adder(cli);
    commands.emplace_back(cli.get_subcommands({}).back(), std::move(action));
  };
  add(add_run_command);
  add(add_check_command);
  add(add_render_command);
  add(add_plot_command);
  add(add_figure_command);
  add(add_sweep_command);
  add(add_study_command);
  add(add_diff_command);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    // --help and --version are successes; every other parse error is bad input
    return rc == 0 ? exit_ok : exit_bad_input;
  }

  try {
    for (auto& [sub, action] : commands)
      if (sub->parsed()) return action();
  } catch (const pancake::InputError& e) {
    std::fprintf(stderr, "pancake: error: %s\n", e.what());
    return exit_bad_input;
  } catch (const pancake::NumericalFailure& e) {
    std::fprintf(stderr, "pancake: numerical failure: %s\n", e.what());
    return exit_numerical;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pancake: %s\n", e.what());
    return exit_other;
  }
  return exit_other;
}
