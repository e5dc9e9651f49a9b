// pancake sweep: one run per value, in parallel processes, each in DIR/KEY=VALUE.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.hpp"

namespace fs = std::filesystem;
using pancake::testing::contains;
using pancake::testing::read_file;
using pancake::testing::run_pancake;
using pancake::testing::shell_quote;
using pancake::testing::TempDir;
using pancake::testing::test_scene;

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

}  // namespace
