// One movie frame from one snapshot: the 3-D view (coloured by the chosen variable) with its
// overlays, and optionally the force-on-barrier plot growing beside it (PLplot into memory,
// the same drawing as `pancake plot`). Shared by `pancake render`, `pancake figure` and the
// rendering during `pancake run`.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "io/snapshot_reader.hpp"
#include "plot/force_plot.hpp"
#include "render/camera.hpp"
#include "render/color_map.hpp"
#include "render/gl_context.hpp"
#include "render/overlay.hpp"
#include "render/renderer.hpp"

namespace pancake::render {

struct FrameOptions {
  int width = 1280, height = 720;  // the whole frame, even
  std::string camera = "fig2";
  ColorBy color = ColorBy::height;
  bool overlay = true;
  OverlayOptions overlay_options;  // which overlays, when overlay is on
  // the force plot on the right of the frame, over the whole series (t up to the frame's time)
  std::optional<ForceSeries> force_plot;
  double plot_fraction = 0.4;      // of the frame's width given to the plot
  int msaa_samples = -1;           // 0, 2, 4, 8; -1: default_msaa_samples of the 3-D view's size
};

// the scene a run folder was made with (run.json's scene path and --set overrides), and that
// path; pancake::InputError when the folder or the scene cannot be read
Scene load_run_scene(const std::filesystem::path& run_dir, std::string* scene_path = nullptr);

// copies `src` into `dst` with its top-left corner at (x, y), clipped
void blit(Image& dst, const Image& src, int x, int y);

class FrameMaker {
 public:
  // throws pancake::InputError for an unknown camera or a bad size
  FrameMaker(GlContext& context, const Scene& scene, const FrameOptions& options);

  Image frame(const std::vector<SnapshotFloe>& floes, double t);
  void set_overlay_options(const OverlayOptions& o) { options_.overlay_options = o; }

  const Camera& camera() const { return camera_; }
  const Renderer& renderer() const { return renderer_; }
  int view_width() const { return view_width_; }
  // seconds spent so far: drawing and reading back the 3-D view, and everything else
  // (colour values, overlays, plot)
  double view_seconds = 0.0, compose_seconds = 0.0;

 private:
  static int view_width_for(const FrameOptions& options);
  Scene scene_;
  FrameOptions options_;
  int view_width_;
  Camera camera_;
  ColorScale scale_;
  Renderer renderer_;
};

}  // namespace pancake::render
