// pancake figure fig2: the paper's Figure 2, four snapshots 2 s apart in front of the barrier.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "core/errors.hpp"
#include "render/figure.hpp"
#include "render/png_writer.hpp"

namespace pancake::app {

namespace {
struct FigureOptions {
  std::string name;
  std::string run_dir;
  std::string output;
  std::string size = "960x540";
  std::string color = "height";
  std::string camera = "fig2";
  std::string gl;
  double spacing = 2.0;
  int msaa = 4;
  double at = NAN;
};

int make_figure(const FigureOptions& opt) {
  namespace fs = std::filesystem;
  if (fs::path(opt.output).extension() != ".png") throw InputError("-o " + opt.output + ": the figure is a .png");
  const auto [w, h] = render::parse_frame_size(opt.size);
  render::Fig2Options fo;
  fo.panel_width = w;
  fo.panel_height = h;
  fo.color = render::parse_color_by(opt.color);
  fo.camera = opt.camera;
  fo.spacing = opt.spacing;
  fo.msaa_samples = opt.msaa;
  if (!std::isnan(opt.at)) fo.at = opt.at;
  const render::GlBackend backend = opt.gl.empty() ? render::default_gl_backend() : render::parse_gl_backend(opt.gl);
  std::string scene_path;
  const Scene scene = render::load_run_scene(opt.run_dir, &scene_path);
  const auto entries = read_snapshot_index(opt.run_dir);
  // the snapshots are chosen (and a run without four is refused) before the GL starts
  const auto picked = render::pick_fig2_snapshots(entries, fo.spacing, fo.at);
  auto context = render::create_gl_context(backend);
  const render::Image image = render::make_fig2(*context, scene, entries, fo);
  std::string times;
  for (const auto& e : picked) {
    char t[32];
    std::snprintf(t, sizeof t, "%s%g s", times.empty() ? "" : ", ", e.t);
    times += t;
  }
  render::write_png(opt.output, image,
                    {{"Title", "pancake figure fig2"},
                     {"Scene", scene_path},
                     {"Simulated time", times},
                     {"Software", std::string("pancake ") + PANCAKE_VERSION}});
  std::printf("wrote %s (%dx%d; a-d at t = %s)\n", opt.output.c_str(), image.width, image.height, times.c_str());
  return exit_ok;
}
}  // namespace

CommandAction add_figure_command(CLI::App& cli) {
  auto opt = std::make_shared<FigureOptions>();
  auto* sub = cli.add_subcommand("figure", "Make one of the paper's figures from a run (fig2: four snapshots 2 s apart)");
  sub->add_option("NAME", opt->name, "figure name: fig2")->required()->check(CLI::IsMember({"fig2"}));
  sub->add_option("OUT", opt->run_dir, "run folder written by 'pancake run'")->required();
  sub->add_option("-o,--output", opt->output, "image file (.png)")->required();
  sub->add_option("--at", opt->at, "time of the first panel, s (default: the last four snapshots so spaced)");
  sub->add_option("--spacing", opt->spacing, "seconds between the panels")->capture_default_str();
  sub->add_option("--size", opt->size, "size of each of the four panels, WxH, even")->capture_default_str();
  sub->add_option("--color", opt->color, "colour the floes by: height, speed or layer")->capture_default_str();
  sub->add_option("--camera", opt->camera, "camera preset")->capture_default_str();
  sub->add_option("--msaa", opt->msaa, "multisample anti-aliasing: 0 (off), 2, 4 or 8 samples")->capture_default_str();
  sub->add_option("--gl", opt->gl, "OpenGL backend: osmesa or egl (default: $PANCAKE_GL, else osmesa)");
  // the options must outlive parsing: the action owns them
  return [opt] { return make_figure(*opt); };
}

}  // namespace pancake::app
