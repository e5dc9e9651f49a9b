// The headless renderer: draws a snapshot of floes (one instanced sphero-disk mesh, two levels
// of detail by distance, frustum culled), the water surface displaced by the simulation's own
// Wave::elevation, the barrier and a sky gradient into its own framebuffer (multisampled and
// resolved when MSAA is on), and reads back RGBA8 pixels. Knows nothing of the solver.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "render/camera.hpp"
#include "render/gl_context.hpp"

namespace pancake::render {

// one floe to draw: centre (m), orientation quaternion body -> world (w, x, y, z), and the
// value the colour map shows (NaN: the height z above the still water)
struct FloePose {
  double x = 0, y = 0, z = 0;
  double qw = 1, qx = 0, qy = 0, qz = 0;
  double value = std::numeric_limits<double>::quiet_NaN();
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, top row first
};

// "WxH", both positive and even (video encoders need even sizes); else pancake::InputError
std::pair<int, int> parse_frame_size(const std::string& text);

// the shaders/ folder: next to the running binary, else $PANCAKE_SOURCE_DIR/shaders, else the
// source tree this was built from; std::runtime_error when none holds floe.vert
std::filesystem::path find_shader_dir();

// compiles and links a program from two files; errors read `FILE:LINE: message`
// (std::runtime_error). Returns the GL program name.
unsigned compile_program(const GlContext& context, const std::filesystem::path& vertex_file,
                         const std::filesystem::path& fragment_file);

// MSAA where it pays on llvmpipe: 4x below 1280x720, where a floe edge spans several pixels
// and the cost is small; off from 1280x720 up, where 4x costs about three times the frame time
// (see tests/bench/render_bench.cpp) and an edge pixel is small
int default_msaa_samples(int width, int height);

struct RenderStats {
  std::size_t drawn_near = 0;  // floes drawn with the detailed mesh
  std::size_t drawn_far = 0;   // with the coarse mesh
  std::size_t culled = 0;      // outside the view
};

class Renderer {
 public:
  // width and height even and positive; the scene gives the floe size, domain, water, waves
  // and barrier. msaa_samples: 0 (off), 2, 4 or 8; -1: default_msaa_samples
  Renderer(GlContext& context, int width, int height, const Scene& scene, int msaa_samples = -1,
           const std::filesystem::path& shader_dir = find_shader_dir());
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // draws the floes at simulated time t (for the waves) and leaves the resolved frame in the
  // renderer's framebuffer
  void draw(const std::vector<FloePose>& floes, double t, const Camera& camera);
  // waits until the GL has finished drawing (llvmpipe draws lazily: for timing draw apart from
  // read-back)
  void finish();
  // reads the last drawn frame back
  Image read_pixels();
  Image render(const std::vector<FloePose>& floes, double t, const Camera& camera) {
    draw(floes, t, camera);
    return read_pixels();
  }

  // the values at the two ends of the colour map (default: from half a thickness under the
  // still water to six thicknesses above; FrameMaker sets color_map.hpp's color_scale)
  void set_color_range(double min, double max);

  const RenderStats& stats() const { return stats_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int msaa_samples() const { return samples_; }

  // colours of the sky gradient, linear 0..1 (bottom row, top row)
  static constexpr float horizon_rgb[3] = {0.85f, 0.90f, 0.95f};
  static constexpr float zenith_rgb[3] = {0.30f, 0.50f, 0.80f};

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_;
  int height_;
  int samples_ = 0;
  RenderStats stats_;
};

}  // namespace pancake::render
