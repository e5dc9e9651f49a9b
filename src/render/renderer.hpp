// The headless renderer: draws a snapshot of floes (one instanced sphero-disk mesh, two levels
// of detail by distance, frustum culled), the water surface displaced by the simulation's own
// Wave::elevation, the barrier and a sky gradient into its own 4x multisampled framebuffer,
// resolves it and reads back RGBA8 pixels. Knows nothing of the solver.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "render/camera.hpp"
#include "render/gl_context.hpp"

namespace pancake::render {

// one floe to draw: centre (m) and orientation quaternion body -> world (w, x, y, z)
struct FloePose {
  double x = 0, y = 0, z = 0;
  double qw = 1, qx = 0, qy = 0, qz = 0;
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

struct RenderStats {
  std::size_t drawn_near = 0;  // floes drawn with the detailed mesh
  std::size_t drawn_far = 0;   // with the coarse mesh
  std::size_t culled = 0;      // outside the view
};

class Renderer {
 public:
  // width and height even and positive; the scene gives the floe size, domain, water, waves
  // and barrier
  Renderer(GlContext& context, int width, int height, const Scene& scene,
           const std::filesystem::path& shader_dir = find_shader_dir());
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // draws the floes at simulated time t (for the waves) and leaves the resolved frame in the
  // renderer's framebuffer
  void draw(const std::vector<FloePose>& floes, double t, const Camera& camera);
  // reads the last drawn frame back
  Image read_pixels();
  Image render(const std::vector<FloePose>& floes, double t, const Camera& camera) {
    draw(floes, t, camera);
    return read_pixels();
  }

  const RenderStats& stats() const { return stats_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // colours of the sky gradient, linear 0..1 (bottom row, top row)
  static constexpr float horizon_rgb[3] = {0.85f, 0.90f, 0.95f};
  static constexpr float zenith_rgb[3] = {0.30f, 0.50f, 0.80f};

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_;
  int height_;
  RenderStats stats_;
};

}  // namespace pancake::render
