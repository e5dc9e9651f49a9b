// Frames per second of the fig2 view with the paper's accumulation (about 3000 floes piled in
// front of the barrier), split into render (draw + finish), read-back and H.264 encode.
// Run by hand: ./pancake_bench --benchmark_filter=Fig2 --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <unistd.h>

#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "render/video_writer.hpp"
#include "scene/scene_file.hpp"

namespace pancake::render {
namespace {

Scene paper_scene() {
  return parse_scene_text(R"(
[run]
duration = 10.0
[domain]
length = 600.0
width = 8.75
[floes]
concentration = 0.5
[gravity]
[contact]
[water]
[waves]
height = 3.5
length = 100.0
[barrier]
position = 600.0
)",
                          "bench.toml");
}

// about `count` floes in layers over the 62 m in front of the barrier, thicker near it,
// jittered and tilted like a rafted pile; deterministic
std::vector<FloePose> pile(std::size_t count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<FloePose> out;
  const double width = 8.75;
  int layer = 0;
  while (out.size() < count) {
    // each layer 3 m shorter than the one under it: a wedge against the barrier
    const double x0 = std::min(595.0, 600.0 - 62.0 + 3.0 * layer);
    for (double x = x0; x < 599.5 && out.size() < count; x += 1.05)
      for (double y = 0.5; y < width && out.size() < count; y += 1.05) {
        const double tilt = 0.25 * (u(rng) - 0.5), yaw = 2.0 * std::numbers::pi * u(rng);
        const double s = std::sin(0.5 * tilt);
        out.push_back({x + 0.3 * (u(rng) - 0.5), y + 0.3 * (u(rng) - 0.5), 0.17 * layer + 0.03 * u(rng),
                       std::cos(0.5 * tilt), s * std::cos(yaw), s * std::sin(yaw), 0.0});
      }
    ++layer;
  }
  return out;
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// one frame per iteration: draw, read back, encode; the counters are seconds per frame of each
void BM_Fig2Frame(benchmark::State& state) {
  const int w = int(state.range(0)), h = int(state.range(1));
  const auto floe_count = std::size_t(state.range(2));
  const int msaa = int(state.range(3));
  const Scene scene = paper_scene();
  auto ctx = create_gl_context(default_gl_backend());
  Renderer renderer(*ctx, w, h, scene, msaa);
  const Camera camera = select_camera(scene, "fig2", double(w) / double(h));
  const auto floes = pile(floe_count);
  const std::filesystem::path video_file =
      std::filesystem::temp_directory_path() / ("pancake-bench-" + std::to_string(::getpid()) + ".mp4");
  VideoWriter video(video_file, w, h, 25);
  double t_render = 0, t_read = 0, t_encode = 0;
  double t = 0.0;
  for (auto _ : state) {
    auto t0 = Clock::now();
    renderer.draw(floes, t, camera);
    renderer.finish();
    t_render += since(t0);
    t0 = Clock::now();
    const Image image = renderer.read_pixels();
    t_read += since(t0);
    t0 = Clock::now();
    video.add(image);
    t_encode += since(t0);
    t += 0.04;
  }
  video.finish();
  std::filesystem::remove(video_file);
  const double n = double(state.iterations());
  state.counters["render_ms"] = 1e3 * t_render / n;
  state.counters["readback_ms"] = 1e3 * t_read / n;
  state.counters["encode_ms"] = 1e3 * t_encode / n;
  state.counters["fps"] = n / (t_render + t_read + t_encode);
  state.counters["fps_no_encode"] = n / (t_render + t_read);
  const auto& st = renderer.stats();
  state.counters["floes_drawn"] = double(st.drawn_near + st.drawn_far);
}
// {width, height, floes, MSAA samples}; 0 floes: what the water, barrier and sky cost alone
BENCHMARK(BM_Fig2Frame)
    ->ArgNames({"w", "h", "floes", "msaa"})
    ->Args({1280, 720, 3000, 0})
    ->Args({1280, 720, 3000, 4})
    ->Args({1920, 1080, 3000, 0})
    ->Args({1920, 1080, 3000, 4})
    ->Args({1280, 720, 0, 0})
    ->Unit(benchmark::kMillisecond)->UseRealTime()
    ->MinTime(2.0);

}  // namespace
}  // namespace pancake::render
