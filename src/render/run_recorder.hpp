// Rendering during `pancake run`, when the scene's [render] table asks for it (`video` and/or
// `frames`): one frame per snapshot, written into the run folder as the run goes. The runner
// calls it; the simulation core knows nothing of it.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "core/scene.hpp"
#include "core/state.hpp"

namespace pancake::render {

class GlContext;
struct Image;
class FrameMaker;
class VideoWriter;

class RunRecorder {
 public:
  // true when the scene's [render] asks for a video or frames
  static bool wanted(const Scene& scene);

  // checks [render] (size even, camera known, colour variable known) and starts the GL, before
  // anything is written: pancake::InputError naming the key otherwise. Files are opened with
  // the first frame.
  RunRecorder(const Scene& scene, const std::filesystem::path& run_dir);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  // a resumed run: renders the snapshots already in the folder up to time t first, so that the
  // video is the whole run's
  void catch_up(double t);
  // one frame of the state at simulated time t
  void add(double t, const FloeArrays& floes);
  // closes the video; the destructor does it if not called
  void finish();

  std::size_t frames() const { return count_; }
  // where the frames and the video go ("" when not asked for)
  std::filesystem::path frames_dir() const;
  std::filesystem::path video_file() const;

 private:
  void write(const Image& image, double t);
  Scene scene_;
  std::filesystem::path run_dir_;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<FrameMaker> maker_;
  std::unique_ptr<VideoWriter> video_;
  std::size_t count_ = 0;
};

}  // namespace pancake::render
