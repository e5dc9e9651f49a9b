#include "render/frame_maker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/errors.hpp"
#include "scene/scene_file.hpp"

namespace pancake::render {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

Scene load_run_scene(const std::filesystem::path& run_dir, std::string* scene_path) {
  if (!std::filesystem::is_directory(run_dir)) throw InputError(run_dir.string() + ": not a folder");
  const std::string path = read_run_scene_path(run_dir);
  if (!std::filesystem::exists(path)) {
    std::string msg = run_dir.string();
    msg += "/run.json names the scene '";
    msg += path;
    msg += "', which cannot be found from here (run this from the folder pancake run ran in)";
    throw InputError(msg);
  }
  if (scene_path) *scene_path = path;
  return load_scene(path, read_run_overrides(run_dir));
}

void blit(Image& dst, const Image& src, int x, int y) {
  const int x0 = std::max(0, x), x1 = std::min(dst.width, x + src.width);
  if (x1 <= x0) return;
  for (int j = std::max(0, y); j < std::min(dst.height, y + src.height); ++j)
    std::copy_n(src.rgba.data() + (std::size_t(j - y) * std::size_t(src.width) + std::size_t(x0 - x)) * 4,
                std::size_t(x1 - x0) * 4, dst.rgba.data() + (std::size_t(j) * std::size_t(dst.width) + std::size_t(x0)) * 4);
}

int FrameMaker::view_width_for(const FrameOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width % 2 || o.height % 2)
    throw InputError("frame size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     ": width and height must be positive and even");
  if (!o.force_plot) return o.width;
  const int plot = 2 * int(std::lround(0.5 * o.plot_fraction * o.width));
  if (plot < 64 || o.width - plot < 64) throw InputError("frame too narrow for the 3-D view and the force plot");
  return o.width - plot;
}

FrameMaker::FrameMaker(GlContext& context, const Scene& scene, const FrameOptions& options)
    : scene_(scene),
      options_(options),
      view_width_(view_width_for(options)),
      camera_(select_camera(scene, options.camera, double(view_width_) / double(options.height))),
      scale_(color_scale(options.color, scene)),
      renderer_(context, view_width_, options.height, scene, options.msaa_samples) {
  renderer_.set_color_range(scale_.min, scale_.max);
}

Image FrameMaker::frame(const std::vector<SnapshotFloe>& floes, double t) {
  auto t0 = Clock::now();
  const std::vector<FloePose> poses = floe_poses(floes, options_.color, scene_);
  compose_seconds += since(t0);
  t0 = Clock::now();
  Image view = renderer_.render(poses, t, camera_);
  view_seconds += since(t0);
  t0 = Clock::now();
  if (options_.overlay) draw_overlay(view, scene_, t, camera_, scale_, options_.overlay_options);
  if (!options_.force_plot) {
    compose_seconds += since(t0);
    return view;
  }
  Image out;
  out.width = options_.width;
  out.height = options_.height;
  out.rgba.assign(std::size_t(out.width) * std::size_t(out.height) * 4, 255);
  blit(out, view, 0, 0);
  Image plot;
  plot.width = options_.width - view_width_;
  plot.height = options_.height;
  ForcePlotRange range;
  range.t_now = t;
  plot.rgba = plot_barrier_force_rgba({*options_.force_plot}, "Force on the barrier", plot.width, plot.height, range);
  blit(out, plot, view_width_, 0);
  compose_seconds += since(t0);
  return out;
}

}  // namespace pancake::render
