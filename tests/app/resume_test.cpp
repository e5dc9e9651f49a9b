// Checkpoints and --resume through the real binary: a run killed with SIGKILL after a
// checkpoint and resumed ends with the same bytes as a run that was never interrupted; what
// --resume refuses (no checkpoint, a corrupt one, another scene) it refuses with status 2.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/checkpoint.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using pancake::testing::contains;
using pancake::testing::read_file;
using pancake::testing::run_pancake;
using pancake::testing::shell_quote;
using pancake::testing::TempDir;
using pancake::testing::test_scene;
using pancake::testing::write_file;

namespace {

std::string run_args(const std::string& scene, const fs::path& out, const std::string& extra = "") {
  return "run " + shell_quote(scene) + " -o " + shell_quote(out) + " -q " + extra;
}

// the files the contract promises to be the same for a resumed run, by name relative to the
// run folder: everything but run.json (wall time) and the checkpoint itself
std::vector<std::string> result_files(const fs::path& run) {
  std::vector<std::string> files{"series.csv", "snapshots/index.csv", "floes.pvd", "profile.csv"};
  std::istringstream index(read_file(run / "snapshots/index.csv"));
  std::string line;
  std::getline(index, line);  // header
  while (std::getline(index, line)) {
    const std::string csv = line.substr(line.rfind(',') + 1);
    files.push_back("snapshots/" + csv);
    files.push_back("snapshots/" + csv.substr(0, csv.size() - 4) + ".vtp");
  }
  return files;
}

void expect_same_results(const fs::path& reference, const fs::path& resumed) {
  const std::vector<std::string> files = result_files(reference);
  ASSERT_GT(files.size(), 6u);
  EXPECT_EQ(files, result_files(resumed));
  for (const std::string& f : files) {
    ASSERT_TRUE(fs::exists(resumed / f)) << f;
    EXPECT_TRUE(read_file(reference / f) == read_file(resumed / f)) << f << " differs";
  }
}

// starts `pancake run`, waits for its first checkpoint, then kills it with SIGKILL a moment
// later; returns whether it was killed (rather than finished first)
bool run_and_kill_after_a_checkpoint(const std::string& scene, const fs::path& out, int delay_ms) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string o = out.string();
    const int null = ::open("/dev/null", O_RDWR);
    if (null < 0 || ::dup2(null, 0) < 0 || ::dup2(null, 1) < 0) ::_exit(126);
    ::execl(PANCAKE_BINARY, PANCAKE_BINARY, "run", scene.c_str(), "-o", o.c_str(), "-q",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  while (!fs::exists(out / "checkpoint/state.bin")) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;  // ended before a checkpoint
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

TEST(Resume, KilledRunResumedGivesTheSameBytesAsAnUninterruptedOne) {
  TempDir dir;
  const std::string scene = test_scene("resume_layer.toml");
  const fs::path reference = dir / "reference";
  const auto r = run_pancake(run_args(scene, reference));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(reference / "checkpoint/state.bin"));  // the final checkpoint

  // killed at two moments: just after the first checkpoint appears, and a while later
  for (const int delay_ms : {0, 1000}) {
    SCOPED_TRACE("killed " + std::to_string(delay_ms) + " ms after the first checkpoint");
    const fs::path killed = dir / ("killed-" + std::to_string(delay_ms));
    ASSERT_TRUE(run_and_kill_after_a_checkpoint(scene, killed, delay_ms)) << "the run ended before the kill";
    const pancake::CheckpointState c = pancake::read_checkpoint(killed);
    EXPECT_GT(c.world.time, 0.0);
    EXPECT_LT(c.world.time, 20.0 - 0.01) << "the kill came after the end: nothing is left to resume";

    const auto resumed = run_pancake(run_args(scene, killed, "--resume"));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    expect_same_results(reference, killed);
    EXPECT_TRUE(contains(read_file(killed / "run.json"), "\"completed\""));
  }
}

TEST(Resume, ResumingAFinishedRunRewritesTheSameBytes) {
  TempDir dir;
  const std::string scene = test_scene("pile.toml");
  const fs::path a = dir / "a", b = dir / "b";
  ASSERT_EQ(run_pancake(run_args(scene, a, "--set output.checkpoint_interval=0.05")).exit_code, 0);
  ASSERT_EQ(run_pancake(run_args(scene, b, "--set output.checkpoint_interval=0.05")).exit_code, 0);
  const auto r = run_pancake(run_args(scene, b, "--set output.checkpoint_interval=0.05 --resume"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_results(a, b);
}

TEST(Resume, NoCheckpointsWithIntervalZero) {
  TempDir dir;
  const fs::path out = dir / "out";
  ASSERT_EQ(run_pancake(run_args(test_scene("pile.toml"), out, "--set output.checkpoint_interval=0")).exit_code, 0);
  EXPECT_FALSE(fs::exists(out / "checkpoint"));
  const auto r = run_pancake(run_args(test_scene("pile.toml"), out, "--resume"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST(Resume, FolderWithoutACheckpointExits2) {
  TempDir dir;
  write_file(dir / "out/series.csv", "t\n");
  const auto r = run_pancake(run_args(test_scene("pile.toml"), dir / "out", "--resume"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "checkpoint")) << r.output;
  EXPECT_EQ(read_file(dir / "out/series.csv"), "t\n");
  const auto missing = run_pancake(run_args(test_scene("pile.toml"), dir / "nowhere", "--resume"));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
}

TEST(Resume, CorruptCheckpointIsRefused) {
  TempDir dir;
  const fs::path out = dir / "out";
  ASSERT_EQ(run_pancake(run_args(test_scene("pile.toml"), out, "--set output.checkpoint_interval=0.1")).exit_code, 0);
  const std::string good = read_file(out / "checkpoint/state.bin");
  const std::string series = read_file(out / "series.csv");

  write_file(out / "checkpoint/state.bin", good.substr(0, good.size() / 2));
  auto r = run_pancake(run_args(test_scene("pile.toml"), out, "--resume"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "state.bin")) << r.output;
  EXPECT_TRUE(contains(r.output, "truncated")) << r.output;

  std::string flipped = good;
  flipped[flipped.size() / 3] = static_cast<char>(flipped[flipped.size() / 3] ^ 0x40);
  write_file(out / "checkpoint/state.bin", flipped);
  r = run_pancake(run_args(test_scene("pile.toml"), out, "--resume"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "corrupt")) << r.output;
  EXPECT_EQ(read_file(out / "series.csv"), series);  // nothing was touched
}

TEST(Resume, ChangedSceneIsRefusedNamingIt) {
  TempDir dir;
  const fs::path scene = dir / "pile.toml";
  write_file(scene, read_file(test_scene("pile.toml")) + "\n");
  const fs::path out = dir / "out";
  ASSERT_EQ(run_pancake(run_args(scene.string(), out, "--set output.checkpoint_interval=0.1")).exit_code, 0);
  const std::string series = read_file(out / "series.csv");
  write_file(scene, read_file(test_scene("pile.toml")) + "\n# changed\n");
  const auto r = run_pancake(run_args(scene.string(), out, "--set output.checkpoint_interval=0.1 --resume"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, scene.string())) << r.output;
  EXPECT_TRUE(contains(r.output, "sha256")) << r.output;
  EXPECT_EQ(read_file(out / "series.csv"), series);
}

TEST(Resume, ChangedOverridesAreRefused) {
  // a different --set (here one that also changes the time step) is a different run
  TempDir dir;
  const fs::path out = dir / "out";
  const std::string scene = test_scene("pile.toml");
  ASSERT_EQ(run_pancake(run_args(scene, out, "--set output.checkpoint_interval=0.1")).exit_code, 0);
  const std::string series = read_file(out / "series.csv");
  const auto r = run_pancake(
      run_args(scene, out, "--set output.checkpoint_interval=0.1 --set contact.stiffness=200e3 --resume"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--set overrides")) << r.output;
  EXPECT_EQ(read_file(out / "series.csv"), series);
}

}  // namespace
