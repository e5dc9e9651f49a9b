// One file per command; each adds its subcommand to the CLI and returns what runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace pancake::app {

// exit status per CONTRACT.md
enum Exit : int { exit_ok = 0, exit_other = 1, exit_bad_input = 2, exit_numerical = 3 };

using CommandAction = std::function<int()>;

CommandAction add_run_command(CLI::App& cli);
CommandAction add_check_command(CLI::App& cli);
CommandAction add_render_command(CLI::App& cli);
CommandAction add_plot_command(CLI::App& cli);
CommandAction add_figure_command(CLI::App& cli);
CommandAction add_sweep_command(CLI::App& cli);
CommandAction add_study_command(CLI::App& cli);
CommandAction add_diff_command(CLI::App& cli);

}  // namespace pancake::app
