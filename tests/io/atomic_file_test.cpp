// write_file_atomic: whole or nothing, no temporary left behind, errors name the path.
#include "io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fs = std::filesystem;
using pancake::write_file_atomic;
using pancake::testing::read_file;
using pancake::testing::TempDir;
using pancake::testing::write_file;

namespace {

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicFile, WritesTheContentsAndLeavesNoTemporary) {
  TempDir dir("pancake-atomic");
  write_file_atomic(dir / "series.csv", "t,floes\n0,2\n");
  EXPECT_EQ(read_file(dir / "series.csv"), "t,floes\n0,2\n");
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"series.csv"});
}

TEST(AtomicFile, ReplacesExistingContentWhole) {
  TempDir dir("pancake-atomic");
  const std::string longer(10000, 'x');
  write_file(dir / "run.json", longer);
  write_file_atomic(dir / "run.json", "{}\n");
  EXPECT_EQ(read_file(dir / "run.json"), "{}\n") << "old bytes survived past the new end";
  write_file_atomic(dir / "run.json", longer + "y");
  EXPECT_EQ(read_file(dir / "run.json"), longer + "y");
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"run.json"});
}

TEST(AtomicFile, EmptyContentsMakeAnEmptyFile) {
  TempDir dir("pancake-atomic");
  write_file(dir / "f.txt", "old");
  write_file_atomic(dir / "f.txt", "");
  EXPECT_TRUE(fs::exists(dir / "f.txt"));
  EXPECT_EQ(fs::file_size(dir / "f.txt"), 0u);
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"f.txt"});
}

TEST(AtomicFile, LargeAndBinaryContentsAreWrittenExactly) {
  TempDir dir("pancake-atomic");
  std::string bytes;
  bytes.reserve(3u << 20);
  for (std::size_t i = 0; i < (3u << 20); ++i) bytes += static_cast<char>((i * 7919u) % 256u);
  write_file_atomic(dir / "state.bin", bytes);
  EXPECT_EQ(read_file(dir / "state.bin"), bytes);
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"state.bin"});
}

TEST(AtomicFile, ManyRewritesLeaveOneFile) {
  TempDir dir("pancake-atomic");
  for (int i = 0; i < 50; ++i) write_file_atomic(dir / "index.csv", "row " + std::to_string(i) + "\n");
  EXPECT_EQ(read_file(dir / "index.csv"), "row 49\n");
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"index.csv"});
}

TEST(AtomicFile, IsNotWrittenThroughAnotherHardLink) {
  // the new file replaces the name; a file opened or linked elsewhere keeps the old bytes,
  // which is what a reader in the middle of reading sees
  TempDir dir("pancake-atomic");
  write_file(dir / "a.csv", "old\n");
  fs::create_hard_link(dir / "a.csv", dir / "reader.csv");
  write_file_atomic(dir / "a.csv", "new\n");
  EXPECT_EQ(read_file(dir / "a.csv"), "new\n");
  EXPECT_EQ(read_file(dir / "reader.csv"), "old\n");
}

TEST(AtomicFile, MissingFolderThrowsNamingThePath) {
  TempDir dir("pancake-atomic");
  const fs::path folder = dir / "no" / "such" / "folder";
  try {
    write_file_atomic(folder / "run.json", "{}\n");
    FAIL() << "no exception for a missing folder";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(folder.string()), std::string::npos) << what;
    EXPECT_NE(what.find("run.json"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(dir / "no"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(AtomicFile, ReadOnlyFolderThrowsAndKeepsTheOldFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
  TempDir dir("pancake-atomic");
  const fs::path folder = dir / "ro";
  write_file(folder / "run.json", "old\n");
  fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
  bool threw = false;
  std::string what;
  try {
    write_file_atomic(folder / "run.json", "new\n");
  } catch (const std::runtime_error& e) {
    threw = true;
    what = e.what();
  }
  fs::permissions(folder, fs::perms::owner_all);
  EXPECT_TRUE(threw);
  EXPECT_NE(what.find(folder.string()), std::string::npos) << what;
  EXPECT_EQ(read_file(folder / "run.json"), "old\n");
  EXPECT_EQ(names_in(folder), std::vector<std::string>{"run.json"});
}

TEST(AtomicFile, TargetThatIsAFolderThrowsAndLeavesNoTemporary) {
  TempDir dir("pancake-atomic");
  fs::create_directories(dir / "snapshots");
  write_file(dir / "snapshots" / "keep.csv", "x\n");
  EXPECT_THROW(write_file_atomic(dir / "snapshots", "data"), std::runtime_error);
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"snapshots"}) << "a temporary was left behind";
  EXPECT_EQ(read_file(dir / "snapshots" / "keep.csv"), "x\n");
}

}  // namespace
