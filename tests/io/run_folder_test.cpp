// prepare_run_folder: fresh refuses a non-empty folder untouched, force starts over, resume
// needs a checkpoint.
#include "io/run_folder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using pancake::FolderMode;
using pancake::InputError;
using pancake::prepare_run_folder;
using pancake::testing::read_file;
using pancake::testing::TempDir;
using pancake::testing::write_file;

namespace {

std::vector<std::pair<std::string, std::string>> tree(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> entries;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    entries.emplace_back(fs::relative(e.path(), dir).string(),
                         e.is_symlink()        ? "<link>"
                         : e.is_regular_file() ? read_file(e.path())
                                               : std::string("<dir>"));
  std::sort(entries.begin(), entries.end());
  return entries;
}

std::string message_of(const fs::path& dir, FolderMode mode) {
  try {
    prepare_run_folder(dir, mode);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RunFolder, FreshCreatesAMissingFolderAndItsParents) {
  TempDir dir("pancake-runfolder");
  const fs::path out = dir / "a" / "b" / "out";
  prepare_run_folder(out, FolderMode::fresh);
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(fs::is_empty(out));
}

TEST(RunFolder, FreshAcceptsAnEmptyFolder) {
  TempDir dir("pancake-runfolder");
  fs::create_directories(dir / "out");
  EXPECT_NO_THROW(prepare_run_folder(dir / "out", FolderMode::fresh));
  EXPECT_TRUE(fs::is_directory(dir / "out"));
}

TEST(RunFolder, FreshRefusesANonEmptyFolderAndTouchesNothing) {
  TempDir dir("pancake-runfolder");
  const fs::path out = dir / "out";
  write_file(out / "run.json", "{\"status\": \"completed\"}\n");
  write_file(out / "snapshots" / "snap_000000.csv", "id\n");
  fs::create_directories(out / "empty_sub");
  const auto before = tree(dir.path());
  const std::string msg = message_of(out, FolderMode::fresh);
  ASSERT_FALSE(msg.empty()) << "a non-empty folder was accepted";
  EXPECT_NE(msg.find(out.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("not empty"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
  EXPECT_EQ(tree(dir.path()), before);
}

TEST(RunFolder, FreshRefusesAFolderHoldingOnlyAHiddenFile) {
  TempDir dir("pancake-runfolder");
  write_file(dir / "out" / ".hidden", "x");
  EXPECT_THROW(prepare_run_folder(dir / "out", FolderMode::fresh), InputError);
  EXPECT_EQ(read_file(dir / "out" / ".hidden"), "x");
}

TEST(RunFolder, ForceEmptiesTheFolder) {
  TempDir dir("pancake-runfolder");
  const fs::path out = dir / "out";
  write_file(out / "run.json", "{}\n");
  write_file(out / ".hidden", "x");
  write_file(out / "snapshots" / "deep" / "snap.csv", "id\n");
  prepare_run_folder(out, FolderMode::force);
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(fs::is_empty(out));
}

TEST(RunFolder, ForceCreatesAMissingFolder) {
  TempDir dir("pancake-runfolder");
  prepare_run_folder(dir / "new", FolderMode::force);
  EXPECT_TRUE(fs::is_directory(dir / "new"));
}

TEST(RunFolder, ForceRemovesLinksNotWhatTheyPointTo) {
  TempDir dir("pancake-runfolder");
  const fs::path out = dir / "out";
  write_file(dir / "elsewhere" / "precious.txt", "keep me\n");
  fs::create_directories(out);
  fs::create_directory_symlink(dir / "elsewhere", out / "link_to_dir");
  fs::create_symlink(dir / "elsewhere" / "precious.txt", out / "link_to_file");
  prepare_run_folder(out, FolderMode::force);
  EXPECT_TRUE(fs::is_empty(out));
  EXPECT_EQ(read_file(dir / "elsewhere" / "precious.txt"), "keep me\n") << "--force followed a link";
}

TEST(RunFolder, ForceLeavesSiblingsAlone) {
  TempDir dir("pancake-runfolder");
  write_file(dir / "out" / "x.csv", "x\n");
  write_file(dir / "other" / "y.csv", "y\n");
  write_file(dir / "out.txt", "z\n");
  prepare_run_folder(dir / "out", FolderMode::force);
  EXPECT_EQ(read_file(dir / "other" / "y.csv"), "y\n");
  EXPECT_EQ(read_file(dir / "out.txt"), "z\n");
}

TEST(RunFolder, AFileIsRefusedInEveryMode) {
  TempDir dir("pancake-runfolder");
  const fs::path file = write_file(dir / "out", "not a folder\n");
  for (FolderMode mode : {FolderMode::fresh, FolderMode::force, FolderMode::resume}) {
    const std::string msg = message_of(file, mode);
    EXPECT_FALSE(msg.empty()) << "mode " << static_cast<int>(mode);
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_EQ(read_file(file), "not a folder\n");
  }
}

TEST(RunFolder, ResumeNeedsACheckpoint) {
  TempDir dir("pancake-runfolder");
  // missing folder: refused, and not created
  const std::string missing = message_of(dir / "absent", FolderMode::resume);
  EXPECT_FALSE(missing.empty());
  EXPECT_NE(missing.find("checkpoint"), std::string::npos) << missing;
  EXPECT_FALSE(fs::exists(dir / "absent"));

  // a run folder without a checkpoint: refused, untouched
  const fs::path out = dir / "out";
  write_file(out / "run.json", "{}\n");
  const auto before = tree(dir.path());
  EXPECT_THROW(prepare_run_folder(out, FolderMode::resume), InputError);
  EXPECT_EQ(tree(dir.path()), before);
}

TEST(RunFolder, ResumeKeepsEverythingOfAFolderWithACheckpoint) {
  TempDir dir("pancake-runfolder");
  const fs::path out = dir / "out";
  write_file(out / "run.json", "{}\n");
  write_file(out / "series.csv", "t\n0\n");
  write_file(out / "checkpoint" / "state.bin", std::string("\0\1\2", 3));
  const auto before = tree(dir.path());
  EXPECT_NO_THROW(prepare_run_folder(out, FolderMode::resume));
  EXPECT_EQ(tree(dir.path()), before);
}

}  // namespace
