// Rendering during `pancake run` when the scene's [render] asks: frames and a video in the run
// folder, one frame per snapshot, and bad [render] keys refused before anything is written.
#include "render/run_recorder.hpp"

#include <gtest/gtest.h>

#include "io/snapshot_reader.hpp"
#include "render/image_diff.hpp"
#include "render/png_writer.hpp"
#include "test_support.hpp"

namespace pancake::render {
namespace {

using pancake::testing::contains;
using pancake::testing::read_file;
using pancake::testing::run_pancake;
using pancake::testing::shell_quote;
using pancake::testing::test_scene;
namespace fs = std::filesystem;

TEST(RunRecorder, WritesOneFramePerSnapshotAndAVideo) {
  pancake::testing::TempDir dir("pancake-run-render");
  const auto r = run_pancake("run " + shell_quote(test_scene("render_during_run.toml")) + " -o " +
                             shell_quote(dir / "out") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto entries = read_snapshot_index(dir / "out");
  ASSERT_EQ(entries.size(), 5u);
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "out" / "frames"))
    if (e.path().extension() == ".png") ++frames;
  EXPECT_EQ(frames, entries.size());
  const PngFile last = read_png(dir / "out" / "frames" / "frame_000004.png");
  EXPECT_EQ(last.image.width, 160);
  EXPECT_EQ(last.image.height, 90);
  EXPECT_NEAR(std::stod(last.text.at("Simulated time")), 0.2, 0.002) << last.text.at("Simulated time");
  const std::string video = read_file(dir / "out" / "movie.mp4");
  EXPECT_GT(video.size(), 500u);
  EXPECT_LT(video.find("moov"), video.find("mdat"));

  // the same frames as `pancake render` draws afterwards from the snapshots
  const auto again = run_pancake("render " + shell_quote(dir / "out") + " --frames " + shell_quote(dir / "later") +
                                 " --size 160x90 --color speed --quiet");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  // (up to the rounding of the snapshot files)
  const DiffResult d = compare_images(read_png(dir / "later" / "frame_000004.png").image, last.image, 16);
  EXPECT_TRUE(d.within({})) << describe(d, {});
}

TEST(RunRecorder, AResumedRunRendersTheWholeRunAgain) {
  pancake::testing::TempDir dir("pancake-run-render-resume");
  const std::string run = "run " + shell_quote(test_scene("render_during_run.toml")) + " -o " +
                          shell_quote(dir / "out") + " --quiet";
  ASSERT_EQ(run_pancake(run).exit_code, 0);
  const std::string first = read_file(dir / "out" / "frames" / "frame_000004.png");
  fs::remove_all(dir / "out" / "frames");
  fs::remove(dir / "out" / "movie.mp4");
  // resuming the finished run from its final checkpoint: nothing left to simulate, but the
  // frames and the video of the snapshots already there are rendered again
  const auto r = run_pancake(run + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "out" / "frames"))
    if (e.path().extension() == ".png") ++frames;
  EXPECT_EQ(frames, 5u);
  EXPECT_EQ(read_file(dir / "out" / "frames" / "frame_000004.png"), first);
  EXPECT_GT(read_file(dir / "out" / "movie.mp4").size(), 500u);
}

TEST(RunRecorder, BadRenderKeysAreRefusedBeforeAnythingIsWritten) {
  pancake::testing::TempDir dir("pancake-run-render-bad");
  auto run_with = [&](const std::string& set) {
    return run_pancake("run " + shell_quote(test_scene("render_during_run.toml")) + " -o " +
                       shell_quote(dir / "out") + " --quiet --set " + set);
  };
  auto r = run_with("'render.size=[161, 90]'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "render.size")) << r.output;
  EXPECT_TRUE(contains(r.output, "even")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  r = run_with("'render.color=\"pink\"'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "height, speed or layer")) << r.output;
  r = run_with("'render.camera=\"nope\"'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "close")) << r.output;
  r = run_with("render.fps=0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace pancake::render
