#include "render/run_recorder.hpp"

#include <cstdio>

#include "core/errors.hpp"
#include "io/snapshot_reader.hpp"
#include "render/frame_maker.hpp"
#include "render/gl_context.hpp"
#include "render/png_writer.hpp"
#include "render/video_writer.hpp"

namespace pancake::render {

namespace fs = std::filesystem;

bool RunRecorder::wanted(const Scene& scene) {
  return scene.render && (scene.render->frames || !scene.render->video.empty());
}

RunRecorder::RunRecorder(const Scene& scene, const fs::path& run_dir) : scene_(scene), run_dir_(run_dir) {
  if (!wanted(scene)) throw std::logic_error("RunRecorder: the scene asks for no rendering");
  const RenderConfig& cfg = *scene.render;
  const auto [w, h] = cfg.size;
  if (w % 2 || h % 2)
    throw InputError(scene.path + ": render.size = [" + std::to_string(w) + ", " + std::to_string(h) +
                     "]: width and height must both be even (video needs yuv420p)");
  if (cfg.fps <= 0) throw InputError(scene.path + ": render.fps must be positive");
  if (!cfg.video.empty() && fs::path(cfg.video).extension() != ".mp4")
    throw InputError(scene.path + ": render.video = \"" + cfg.video + "\": the video is an .mp4 file");
  FrameOptions fo;
  fo.width = w;
  fo.height = h;
  fo.camera = cfg.camera;
  fo.overlay = cfg.overlay;
  try {
    fo.color = parse_color_by(cfg.color);
    select_camera(scene, cfg.camera, double(w) / double(h));
  } catch (const InputError& e) {
    throw InputError(scene.path + ": [render]: " + e.what());
  }
  context_ = create_gl_context(default_gl_backend());
  maker_ = std::make_unique<FrameMaker>(*context_, scene, fo);
}

RunRecorder::~RunRecorder() {
  try {
    finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pancake: the video could not be finished: %s\n", e.what());
  }
}

fs::path RunRecorder::frames_dir() const { return scene_.render->frames ? run_dir_ / "frames" : fs::path(); }
fs::path RunRecorder::video_file() const {
  return scene_.render->video.empty() ? fs::path() : run_dir_ / scene_.render->video;
}

void RunRecorder::write(const Image& image, double t) {
  const RenderConfig& cfg = *scene_.render;
  if (cfg.frames) {
    if (count_ == 0) fs::create_directories(frames_dir());
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06zu.png", count_);
    char time_text[32];
    std::snprintf(time_text, sizeof time_text, "%.6g s", t);
    write_png(frames_dir() / name, image,
              {{"Scene", scene_.path}, {"Simulated time", time_text}, {"Software", std::string("pancake ") + PANCAKE_VERSION}});
  }
  if (!cfg.video.empty()) {
    if (!video_) video_ = std::make_unique<VideoWriter>(video_file(), image.width, image.height, cfg.fps);
    video_->add(image);
  }
  ++count_;
}

void RunRecorder::catch_up(double t) {
  for (const SnapshotEntry& e : read_snapshot_index(run_dir_))
    if (e.t <= t + 1e-9) write(maker_->frame(read_snapshot(e.file), e.t), e.t);
}

void RunRecorder::add(double t, const FloeArrays& floes) {
  std::vector<SnapshotFloe> view(floes.size());
  for (std::size_t i = 0; i < floes.size(); ++i) {
    SnapshotFloe& f = view[i];
    f.id = floes.id[i];
    for (int k = 0; k < 3; ++k) {
      f.position[std::size_t(k)] = floes.position[i][k];
      f.velocity[std::size_t(k)] = floes.velocity[i][k];
      f.angular_velocity[std::size_t(k)] = floes.angular_velocity[i][k];
    }
    const auto& q = floes.orientation[i];
    f.orientation = {q.w(), q.x(), q.y(), q.z()};
  }
  write(maker_->frame(view, t), t);
}

void RunRecorder::finish() {
  if (video_) {
    video_->finish();
    video_.reset();
  }
}

}  // namespace pancake::render
