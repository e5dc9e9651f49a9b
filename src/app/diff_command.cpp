// pancake diff: image comparison for visual regression tests.
#include <memory>
#include <string>

#include "app/commands.hpp"

namespace pancake::app {

namespace {
struct DiffOptions {
  std::string a, b, out;
  double max_mean = 0.5;
  double pixel_threshold = 16;
  double max_fraction = 0.001;
};
}  // namespace

CommandAction add_diff_command(CLI::App& cli) {
  auto opt = std::make_shared<DiffOptions>();
  auto* sub = cli.add_subcommand("diff", "Compare two PNG images: exit 0 within tolerance, 1 outside, 2 on bad input");
  sub->add_option("A", opt->a, "first image (PNG)")->required();
  sub->add_option("B", opt->b, "second image (PNG)")->required();
  sub->add_option("--out", opt->out, "write an amplified difference image here");
  sub->add_option("--max-mean", opt->max_mean, "largest mean absolute difference allowed, in 8-bit levels");
  sub->add_option("--threshold", opt->pixel_threshold, "a pixel differs when a channel differs by more than this (8-bit levels)");
  sub->add_option("--max-fraction", opt->max_fraction, "largest fraction of differing pixels allowed");
  // the options must outlive parsing: the action owns them
  return [opt] { return not_available_yet("diff", "the image comparison"); };
}

}  // namespace pancake::app
