// pancake render from the command line: a tiny run, then its frames and a video.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/snapshot_reader.hpp"
#include "render/png_writer.hpp"
#include "test_support.hpp"

namespace pancake {
namespace {

using testing::contains;
using testing::run_pancake;
using testing::shell_quote;
namespace fs = std::filesystem;

class RenderCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("pancake-render-cli");
    const auto r = run_pancake("run " + shell_quote(testing::test_scene("two_floes.toml")) + " -o " +
                               shell_quote(*dir_ / "run") + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path run_dir() { return *dir_ / "run"; }
  static testing::TempDir* dir_;
};
testing::TempDir* RenderCommand::dir_ = nullptr;

std::size_t count_files(const fs::path& dir, const std::string& ext) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) ++n;
  return n;
}

TEST_F(RenderCommand, SnapshotIndexReadsBack) {
  const auto entries = read_snapshot_index(run_dir());
  ASSERT_GE(entries.size(), 2u);
  EXPECT_DOUBLE_EQ(entries.front().t, 0.0);
  const auto floes = read_snapshot(entries.back().file);
  ASSERT_EQ(floes.size(), 2u);
  EXPECT_EQ(floes[0].id, 0);
  EXPECT_EQ(read_run_scene_path(run_dir()), testing::test_scene("two_floes.toml"));
}

TEST_F(RenderCommand, FramesWritesOnePngPerSnapshot) {
  const fs::path frames = *dir_ / "frames";
  const auto r = run_pancake("render " + shell_quote(run_dir()) + " --frames " + shell_quote(frames) +
                             " --size 160x90");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto entries = read_snapshot_index(run_dir());
  EXPECT_EQ(count_files(frames, ".png"), entries.size());
  const auto png = render::read_png(frames / "frame_000001.png");
  EXPECT_EQ(png.image.width, 160);
  EXPECT_EQ(png.image.height, 90);
  EXPECT_EQ(png.text.at("Scene"), testing::test_scene("two_floes.toml"));
  EXPECT_TRUE(contains(png.text.at("Simulated time"), " s"));
}

TEST_F(RenderCommand, FromAndToSelectSnapshots) {
  const fs::path frames = *dir_ / "some";
  const auto r = run_pancake("render " + shell_quote(run_dir()) + " --frames " + shell_quote(frames) +
                             " --size 64x48 --from 0.04 --to 0.11 --gl egl");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::size_t want = 0;
  for (const auto& e : read_snapshot_index(run_dir()))
    if (e.t >= 0.04 && e.t <= 0.11) ++want;
  EXPECT_EQ(count_files(frames, ".png"), want);
  EXPECT_EQ(want, 2u);
}

TEST_F(RenderCommand, OddSizeIsRefusedWithExitTwo) {
  const auto r = run_pancake("render " + shell_quote(run_dir()) + " --frames " + shell_quote(*dir_ / "odd") +
                             " --size 161x90");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "even")) << r.output;
  EXPECT_FALSE(fs::exists(*dir_ / "odd"));
}

TEST_F(RenderCommand, UnknownCameraAndNoOutputAreBadInput) {
  auto r = run_pancake("render " + shell_quote(run_dir()) + " --frames " + shell_quote(*dir_ / "cam") +
                       " --camera nope");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "fig2")) << r.output;
  r = run_pancake("render " + shell_quote(run_dir()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST_F(RenderCommand, VideoWritesAnMp4) {
  const fs::path video = *dir_ / "movie.mp4";
  const auto r = run_pancake("render " + shell_quote(run_dir()) + " --video " + shell_quote(video) +
                             " --size 128x72 --fps 10");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(video));
  const std::string bytes = testing::read_file(video);
  EXPECT_GT(bytes.size(), 1000u);
  // faststart: the moov atom comes before the media data
  EXPECT_LT(bytes.find("moov"), bytes.find("mdat"));
}

TEST_F(RenderCommand, WithPlotDrawsTheForcePlotBesideTheView) {
  const fs::path frames = *dir_ / "plot";
  const auto r = run_pancake("render " + shell_quote(run_dir()) + " --frames " + shell_quote(frames) +
                             " --size 320x120 --with-plot --color layer");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto png = render::read_png(frames / "frame_000004.png");
  ASSERT_EQ(png.image.width, 320);
  // the right 40 % is the plot: mostly white paper with dark axes and labels
  std::size_t white = 0, dark = 0, total = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 192; x < 320; ++x) {
      const auto* p = png.image.rgba.data() + (std::size_t(y) * 320 + std::size_t(x)) * 4;
      ++total;
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) ++white;
      if (p[0] < 80 && p[1] < 80 && p[2] < 80) ++dark;
    }
  EXPECT_GT(white, total / 2);
  EXPECT_GT(dark, 100u);
  // the left is the 3-D view: sky, not paper, in its top right corner
  const auto* sky = png.image.rgba.data() + (std::size_t(60) * 320 + 100) * 4;
  EXPECT_FALSE(sky[0] == 255 && sky[1] == 255 && sky[2] == 255);
}

TEST_F(RenderCommand, UnknownColourVariableIsBadInput) {
  const auto r = run_pancake("render " + shell_quote(run_dir()) + " --frames " + shell_quote(*dir_ / "c") +
                             " --color pink");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "height, speed or layer")) << r.output;
}

}  // namespace
}  // namespace pancake
