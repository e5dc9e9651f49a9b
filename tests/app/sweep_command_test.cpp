// pancake sweep: one run per value, in parallel processes, each in DIR/KEY=VALUE.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fs = std::filesystem;
using pancake::testing::contains;
using pancake::testing::read_file;
using pancake::testing::run_pancake;
using pancake::testing::shell_quote;
using pancake::testing::TempDir;
using pancake::testing::test_scene;
using pancake::testing::split;

namespace {

TEST(SweepCommand, RunsEveryValueInItsOwnFolder) {
  TempDir dir("pancake-sweep");
  const auto r = run_pancake("sweep " + shell_quote(test_scene("two_floes.toml")) +
                             " --vary contact.restitution=0.25,0.5,0.75 -j 2 -o " + shell_quote(dir / "s"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* v : {"0.25", "0.5", "0.75"}) {
    const fs::path run = dir / "s" / (std::string("contact.restitution=") + v);
    const std::string json = read_file(run / "run.json");
    EXPECT_TRUE(contains(json, "\"status\": \"completed\"")) << run;
    EXPECT_TRUE(fs::exists(run / "series.csv"));
  }
  // each run saw its own value: the final kinetic energies differ
  EXPECT_NE(read_file(dir / "s" / "contact.restitution=0.25" / "series.csv"),
            read_file(dir / "s" / "contact.restitution=0.75" / "series.csv"));
}

// --threads 0: each run picks its own thread count as it goes (run.json says so), with the
// same bits as on one thread
TEST(SweepCommand, AutomaticThreadsGiveTheSameRunsAsOneThread) {
  TempDir dir("pancake-sweep-threads");
  const std::string common =
      "sweep " + shell_quote(test_scene("two_floes.toml")) + " --vary contact.restitution=0.25,0.5 -j 2 -o ";
  ASSERT_EQ(run_pancake(common + shell_quote(dir / "one") + " --threads 1").exit_code, 0);
  const auto r = run_pancake(common + shell_quote(dir / "auto") + " --threads 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* v : {"contact.restitution=0.25", "contact.restitution=0.5"}) {
    EXPECT_EQ(read_file(dir / "auto" / v / "series.csv"), read_file(dir / "one" / v / "series.csv")) << v;
    EXPECT_TRUE(contains(read_file(dir / "auto" / v / "run.json"), "\"threads_automatic\": true")) << v;
    EXPECT_TRUE(contains(read_file(dir / "one" / v / "run.json"), "\"threads_automatic\": false")) << v;
  }
  // a negative count is bad input
  EXPECT_EQ(run_pancake(common + shell_quote(dir / "bad") + " --threads -1").exit_code, 2);
}

// --resume after an interrupted sweep: a completed run is kept as it is, one that stopped
// with a checkpoint (its run.json still says "running", as a killed run's does) is resumed
// and ends with the same bytes, one not started yet starts, one with output but no checkpoint
// is left alone and reported
TEST(SweepCommand, ResumeContinuesAnInterruptedSweep) {
  TempDir dir("pancake-sweep-resume");
  const std::string common = "sweep " + shell_quote(test_scene("two_floes.toml")) +
                             " --set output.checkpoint_interval=0.05 -j 2 -o " + shell_quote(dir / "s");
  ASSERT_EQ(run_pancake(common + " --vary contact.restitution=0.25,0.5").exit_code, 0);
  const fs::path done = dir / "s" / "contact.restitution=0.25", killed = dir / "s" / "contact.restitution=0.5";
  const std::string done_json = read_file(done / "run.json"), killed_series = read_file(killed / "series.csv");
  std::string json = read_file(killed / "run.json");
  const std::string completed = "\"status\": \"completed\"";
  ASSERT_TRUE(contains(json, completed));
  json.replace(json.find(completed), completed.size(), "\"status\": \"running\"");
  pancake::testing::write_file(killed / "run.json", json);
  // a folder with output and no checkpoint
  const fs::path stuck = dir / "s" / "contact.restitution=0.9";
  pancake::testing::write_file(stuck / "series.csv", "t\n");

  const auto r = run_pancake(common + " --resume --vary contact.restitution=0.25,0.5,0.75,0.9");
  EXPECT_NE(r.exit_code, 0) << r.output;  // the stuck one is not completed
  EXPECT_TRUE(contains(r.output, "contact.restitution=0.25 already completed")) << r.output;
  EXPECT_TRUE(contains(r.output, "resuming contact.restitution=0.5")) << r.output;
  EXPECT_TRUE(contains(r.output, "starting contact.restitution=0.75")) << r.output;
  EXPECT_TRUE(contains(r.output, "contact.restitution=0.9 has output but no checkpoint")) << r.output;
  EXPECT_TRUE(contains(r.output, "3 of 4 runs completed")) << r.output;
  EXPECT_EQ(read_file(done / "run.json"), done_json);
  EXPECT_TRUE(contains(read_file(killed / "run.json"), completed));
  EXPECT_EQ(read_file(killed / "series.csv"), killed_series);
  EXPECT_TRUE(contains(read_file(dir / "s" / "contact.restitution=0.75" / "run.json"), completed));
  EXPECT_EQ(read_file(stuck / "series.csv"), "t\n");
  // --resume and --force together are refused
  EXPECT_EQ(run_pancake(common + " --resume --force --vary contact.restitution=0.25").exit_code, 2);
}

// a long sweep says how far each run has got, from its run.json (written at each checkpoint)
TEST(SweepCommand, PrintsTheRunsSimulatedTimeAsItGoes) {
  TempDir dir("pancake-sweep-status");
  const std::string scene = std::string(PANCAKE_SCENES) + "/paper/short-H3.5.toml";
  // 8 s of the shortened paper scene take seconds of wall time; a status line every 0.5 s
  const auto r = run_pancake("sweep " + shell_quote(scene) + " --vary waves.height=3,4 -j 2 --status-every 0.5" +
                             " --set run.duration=8 --set output.checkpoint_interval=1 -o " + shell_quote(dir / "s"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "sweep: running waves.height=3 t = ")) << r.output;
  EXPECT_TRUE(contains(r.output, "/8 s")) << r.output;
}

TEST(SweepCommand, AnInvalidValueIsRefusedBeforeAnythingRuns) {
  TempDir dir("pancake-sweep-bad");
  const auto r = run_pancake("sweep " + shell_quote(test_scene("two_floes.toml")) +
                             " --vary contact.restitution=0.5,1.5 -o " + shell_quote(dir / "s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "contact.restitution")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "s"));
}

TEST(SweepCommand, MalformedVaryIsBadInput) {
  TempDir dir("pancake-sweep-malformed");
  const auto r = run_pancake("sweep " + shell_quote(test_scene("two_floes.toml")) + " --vary contact.restitution -o " +
                             shell_quote(dir / "s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// mean of barrier_force over rows with t in [from, to]
double mean_barrier_force(const fs::path& run, double from, double to) {
  const std::string text = read_file(run / "series.csv");
  std::vector<std::string> lines;
  for (std::size_t at = 0, next; at < text.size(); at = next + 1) {
    next = text.find('\n', at);
    if (next == std::string::npos) next = text.size();
    if (next > at) lines.push_back(text.substr(at, next - at));
  }
  const auto header = split(lines.at(0));
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i]);
    const double t = std::stod(cells.at(col("t")));
    if (t < from || t > to) continue;
    sum += std::stod(cells.at(col("barrier_force")));
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

// The paper's result in small (SPEC §6): on the shortened paper scene (100 m domain) the late
// mean force on the barrier grows with the wave height, and strongly: the drift that carries
// the floes to the barrier goes as the wave slope squared (Stokes, a^2 k omega), so each metre
// of H adds more than the last. Measured by this test: 3, 241 and 1668 N for H = 3, 4, 5 m; it
// asks for the order and for growth faster than linear.
TEST(SweepCommand, ShortenedPaperSweepLateForceGrowsWithWaveHeight) {
  TempDir dir("pancake-sweep-paper");
  const std::string scene = std::string(PANCAKE_SCENES) + "/paper/short-H3.5.toml";
  const auto r = run_pancake("sweep " + shell_quote(scene) +
                             " --vary waves.height=3,4,5 --set run.duration=80 --set output.snapshot_interval=0"
                             " --set output.checkpoint_interval=0 -j 2 -o " + shell_quote(dir / "s"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double f3 = mean_barrier_force(dir / "s" / "waves.height=3", 40.0, 80.0);
  const double f4 = mean_barrier_force(dir / "s" / "waves.height=4", 40.0, 80.0);
  const double f5 = mean_barrier_force(dir / "s" / "waves.height=5", 40.0, 80.0);
  std::printf("late mean barrier force (40-80 s): H = 3 m %.1f N, 4 m %.1f N, 5 m %.1f N\n", f3, f4, f5);
  EXPECT_LT(f3, f4) << "H = 3 m: " << f3 << " N, H = 4 m: " << f4 << " N";
  EXPECT_LT(f4, f5) << "H = 4 m: " << f4 << " N, H = 5 m: " << f5 << " N";
  EXPECT_GT(f5 - f4, f4 - f3) << "the force grows no faster than linearly: " << f3 << ", " << f4 << ", " << f5 << " N";
}

}  // namespace
