// pancake diff: image comparison for visual regression (the comparison the golden tests use).
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "core/errors.hpp"
#include "render/image_diff.hpp"
#include "render/png_writer.hpp"

namespace pancake::app {

namespace {
struct DiffOptions {
  std::string a, b, out;
  render::DiffTolerance tolerance;
  double gain = 8.0;
};

int diff_images(const DiffOptions& opt) {
  const render::DiffTolerance& tol = opt.tolerance;
  if (!(tol.threshold >= 0.0 && tol.threshold <= 255.0))
    throw InputError("--threshold " + std::to_string(tol.threshold) + ": must be in [0, 255] (8-bit levels)");
  if (!(tol.max_mean >= 0.0)) throw InputError("--max-mean must not be negative");
  if (!(tol.max_fraction >= 0.0 && tol.max_fraction <= 1.0)) throw InputError("--max-fraction must be in [0, 1]");
  if (!(opt.gain > 0.0)) throw InputError("--gain must be positive");
  const render::Image a = render::read_png(opt.a).image;
  const render::Image b = render::read_png(opt.b).image;
  if (a.width != b.width || a.height != b.height) {
    std::string msg = opt.a;
    msg += " is ";
    msg += std::to_string(a.width) + "x" + std::to_string(a.height);
    msg += " but ";
    msg += opt.b;
    msg += " is ";
    msg += std::to_string(b.width) + "x" + std::to_string(b.height);
    msg += ": only images of one size can be compared";
    throw InputError(msg);
  }
  const render::DiffResult r = render::compare_images(a, b, tol.threshold);
  const bool ok = r.within(tol);
  std::printf("%s: %s\n", ok ? "same within tolerance" : "DIFFERENT", render::describe(r, tol).c_str());
  if (!opt.out.empty()) {
    render::write_png(opt.out, render::difference_image(a, b, tol.threshold, opt.gain),
                      {{"Comment", "pancake diff " + opt.a + " " + opt.b}});
    std::printf("difference image (x%g, magenta past the threshold): %s\n", opt.gain, opt.out.c_str());
  }
  return ok ? exit_ok : exit_other;
}
}  // namespace

CommandAction add_diff_command(CLI::App& cli) {
  auto opt = std::make_shared<DiffOptions>();
  auto* sub = cli.add_subcommand("diff", "Compare two PNG images: exit 0 within tolerance, 1 outside, 2 on bad input");
  sub->add_option("A", opt->a, "first image (PNG)")->required();
  sub->add_option("B", opt->b, "second image (PNG), same size")->required();
  sub->add_option("--out", opt->out, "write the difference image here (PNG; |A-B| x gain, magenta past the threshold)");
  sub->add_option("--threshold", opt->tolerance.threshold,
                  "a pixel differs when a channel differs by more than this (8-bit levels)")
      ->capture_default_str();
  sub->add_option("--max-mean", opt->tolerance.max_mean, "largest mean absolute channel error allowed (8-bit levels)")
      ->capture_default_str();
  sub->add_option("--max-fraction", opt->tolerance.max_fraction, "largest fraction of differing pixels allowed (0..1)")
      ->capture_default_str();
  sub->add_option("--gain", opt->gain, "amplification of the difference image")->capture_default_str();
  // the options must outlive parsing: the action owns them
  return [opt] { return diff_images(*opt); };
}

}  // namespace pancake::app
