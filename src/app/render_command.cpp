// pancake render: PNG frames or a video from a finished run's snapshots, without simulating.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "core/errors.hpp"
#include "io/snapshot_reader.hpp"
#include "plot/force_plot.hpp"
#include "render/camera.hpp"
#include "render/color_map.hpp"
#include "render/frame_maker.hpp"
#include "render/gl_context.hpp"
#include "render/png_writer.hpp"
#include "render/renderer.hpp"
#include "render/video_writer.hpp"
#include "scene/scene_file.hpp"

namespace pancake::app {

namespace {
struct RenderOptions {
  std::string run_dir;
  std::string camera = "fig2";
  std::string frames_dir;
  std::string video;
  std::string size = "1280x720";
  std::string gl;
  std::string color = "height";
  bool no_overlay = false;
  bool with_plot = false;
  int msaa = -1;
  int fps = 25;
  int crf = 20;
  double from = 0.0;
  double to = -1.0;
  bool quiet = false;
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int render_run(const RenderOptions& opt, bool camera_given) {
  namespace fs = std::filesystem;
  const auto [width, height] = render::parse_frame_size(opt.size);
  if (opt.frames_dir.empty() && opt.video.empty())
    throw InputError("nothing to write: give --frames DIR and/or --video FILE.mp4");
  if (opt.fps <= 0) throw InputError("--fps " + std::to_string(opt.fps) + ": must be positive");
  if (opt.to >= 0 && opt.to < opt.from) throw InputError("--to must not be before --from");
  const render::GlBackend backend = opt.gl.empty() ? render::default_gl_backend() : render::parse_gl_backend(opt.gl);
  const render::ColorBy color = render::parse_color_by(opt.color);

  const fs::path run_dir = opt.run_dir;
  std::string scene_path;
  const Scene scene = render::load_run_scene(run_dir, &scene_path);

  std::vector<SnapshotEntry> entries;
  for (const auto& e : read_snapshot_index(run_dir))
    if (e.t >= opt.from - 1e-9 && (opt.to < 0 || e.t <= opt.to + 1e-9)) entries.push_back(e);
  if (entries.empty()) throw InputError(run_dir.string() + ": no snapshot between --from and --to");

  render::FrameOptions frame_options;
  frame_options.width = width;
  frame_options.height = height;
  frame_options.camera = opt.camera;
  if (!camera_given && scene.render) frame_options.camera = scene.render->camera;
  frame_options.color = color;
  frame_options.overlay = !opt.no_overlay;
  frame_options.msaa_samples = opt.msaa;
  if (opt.with_plot) frame_options.force_plot = read_force_series(run_dir);

  if (!opt.frames_dir.empty()) fs::create_directories(opt.frames_dir);
  auto context = render::create_gl_context(backend);
  render::FrameMaker maker(*context, scene, frame_options);
  const std::string& camera_name = frame_options.camera;
  std::unique_ptr<render::VideoWriter> video;
  if (!opt.video.empty()) {
    video = std::make_unique<render::VideoWriter>(opt.video, width, height, opt.fps, opt.crf);
    if (video->fell_back())
      std::fprintf(stderr, "pancake render: libx264 is not available: writing MPEG-4 Part 2 (%s) instead of H.264\n",
                   video->codec_name().c_str());
  }
  if (!opt.quiet)
    std::fprintf(stderr, "pancake render: %zu snapshots, %dx%d, camera %s, colour by %s, MSAA %d, %s (%s)\n",
                 entries.size(), width, height, camera_name.c_str(), render::to_string(color),
                 maker.renderer().msaa_samples(), render::to_string(backend), context->description().c_str());

  double t_read = 0, t_png = 0, t_encode = 0;
  const auto start = Clock::now();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    auto t0 = Clock::now();
    const auto floes = read_snapshot(entries[i].file);
    t_read += seconds_since(t0);
    const render::Image image = maker.frame(floes, entries[i].t);
    if (!opt.frames_dir.empty()) {
      t0 = Clock::now();
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06zu.png", i);
      char time_text[32];
      std::snprintf(time_text, sizeof time_text, "%.6g s", entries[i].t);
      render::write_png(fs::path(opt.frames_dir) / name, image,
                        {{"Scene", scene_path},
                         {"Simulated time", time_text},
                         {"Colour", render::to_string(color)},
                         {"Software", std::string("pancake ") + PANCAKE_VERSION}});
      t_png += seconds_since(t0);
    }
    if (video) {
      t0 = Clock::now();
      video->add(image);
      t_encode += seconds_since(t0);
    }
  }
  if (video) {
    const auto t0 = Clock::now();
    video->finish();
    t_encode += seconds_since(t0);
  }
  const double total = seconds_since(start);
  if (!opt.quiet) {
    std::fprintf(stderr,
                 "pancake render: %zu frames in %.2f s (%.1f frames/s): read %.2f s, draw and read-back %.2f s, "
                 "colour/overlay/plot %.2f s, png %.2f s, encode %.2f s\n",
                 entries.size(), total, double(entries.size()) / total, t_read, maker.view_seconds,
                 maker.compose_seconds, t_png, t_encode);
    const auto& st = maker.renderer().stats();
    std::fprintf(stderr, "pancake render: last frame: %zu floes detailed, %zu coarse, %zu outside the view\n",
                 st.drawn_near, st.drawn_far, st.culled);
    if (!opt.frames_dir.empty()) std::fprintf(stderr, "pancake render: frames in %s\n", opt.frames_dir.c_str());
    if (video) std::fprintf(stderr, "pancake render: video %s (%s)\n", opt.video.c_str(), video->codec_name().c_str());
  }
  return exit_ok;
}
}  // namespace

CommandAction add_render_command(CLI::App& cli) {
  auto opt = std::make_shared<RenderOptions>();
  auto* sub = cli.add_subcommand("render", "Render a run's snapshots to PNG frames or a video, without simulating");
  sub->add_option("OUT", opt->run_dir, "run folder written by 'pancake run'")->required();
  auto* camera = sub->add_option("--camera", opt->camera,
                                 "camera preset: fig2 or a [render.cameras.NAME] of the scene (default: the scene's "
                                 "[render] camera, else fig2)");
  sub->add_option("--frames", opt->frames_dir, "write one PNG per snapshot into this folder");
  sub->add_option("--video", opt->video, "write an H.264 MP4 video to this file");
  sub->add_option("--size", opt->size, "frame size WxH in pixels, both even")->capture_default_str();
  sub->add_option("--fps", opt->fps, "video frames per second")->capture_default_str();
  sub->add_option("--crf", opt->crf, "H.264 constant rate factor (lower: better, larger)")->capture_default_str();
  sub->add_option("--from", opt->from, "first simulated time to render, s");
  sub->add_option("--to", opt->to, "last simulated time to render, s (default: the end)");
  sub->add_option("--color", opt->color,
                  "colour the floes by: height (above the still water), speed, or layer (1 + floes under the "
                  "centre)")
      ->capture_default_str();
  sub->add_flag("--no-overlay", opt->no_overlay, "no time, wave height, scale bar or colour legend on the frames");
  sub->add_flag("--with-plot", opt->with_plot,
                "draw the force on the barrier (OUT/series.csv) growing beside the 3-D view");
  sub->add_option("--msaa", opt->msaa,
                  "multisample anti-aliasing: 0 (off), 2, 4 or 8 samples (default: 4 below 1280x720, else off)");
  sub->add_option("--gl", opt->gl, "OpenGL backend: osmesa or egl (default: $PANCAKE_GL, else osmesa)");
  sub->add_flag("-q,--quiet", opt->quiet, "no summary");
  // the options must outlive parsing: the action owns them
  return [opt, camera] { return render_run(*opt, camera->count() > 0); };
}

}  // namespace pancake::app
