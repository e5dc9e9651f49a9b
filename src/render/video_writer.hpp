// MP4 video through libavcodec/libavformat/libswscale: H.264 (libx264, yuv420p, constant
// quality, faststart), or MPEG-4 Part 2 when this libavcodec has no libx264.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "render/renderer.hpp"

namespace pancake::render {

class VideoWriter {
 public:
  // width and height even; crf: x264 constant rate factor (lower is better, 18-23 typical)
  VideoWriter(const std::filesystem::path& file, int width, int height, int fps, int crf = 20);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // appends one frame (RGBA8, top row first, of the writer's size)
  void add(const Image& frame);
  // flushes the encoder and writes the trailer; the destructor does it if not called
  void finish();

  // "libx264" or "mpeg4"
  const std::string& codec_name() const { return codec_name_; }
  bool fell_back() const { return codec_name_ != "libx264"; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string codec_name_;
};

}  // namespace pancake::render
