// The command line through the real binary: --help on every command, exit statuses for a
// missing or unknown command, the commands not built yet, and `pancake check`.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fs = std::filesystem;
using pancake::testing::tree;
using pancake::testing::CommandResult;
using pancake::testing::read_file;
using pancake::testing::run_pancake;
using pancake::testing::TempDir;
using pancake::testing::write_file;
using pancake::testing::contains;
using pancake::testing::shell_quote;
using pancake::testing::test_scene;

namespace {


// the 1-based line of the first line of a file containing `part` (0: none)
int line_of(const fs::path& file, const std::string& part) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (contains(line, part)) return n;
  return 0;
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
}


// ---- --help ----

struct HelpCase {
  std::string command;
  std::vector<std::string> options;
};

void PrintTo(const HelpCase& c, std::ostream* os) { *os << "pancake " << c.command << " --help"; }

class CommandHelp : public ::testing::TestWithParam<HelpCase> {};

TEST_P(CommandHelp, ExitsZeroAndNamesEveryOption) {
  const HelpCase& c = GetParam();
  const CommandResult r = run_pancake(c.command + " --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const std::string& option : c.options)
    EXPECT_TRUE(contains(r.output, option)) << "`pancake " << c.command << " --help` does not name " << option
                                            << ":\n"
                                            << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    EveryCommand, CommandHelp,
    ::testing::Values(
        HelpCase{"run", {"SCENE", "--output", "--set", "--threads", "--resume", "--force", "--quiet"}},
        HelpCase{"check", {"SCENE", "--set"}},
        HelpCase{"render", {"OUT", "--camera", "--frames", "--video", "--size", "--fps", "--from", "--to"}},
        HelpCase{"plot", {"OUT", "--output", "--smooth", "--title", "--label"}},
        HelpCase{"figure", {"NAME", "OUT", "--output"}},
        HelpCase{"sweep", {"SCENE", "--vary", "--output", "--jobs"}},
        HelpCase{"study", {"NAME", "--output"}},
        HelpCase{"diff", {"A", "B", "--out", "--max-mean", "--threshold", "--max-fraction"}}),
    [](const ::testing::TestParamInfo<HelpCase>& info) { return info.param.command; });

TEST(Cli, TopLevelHelpListsEveryCommand) {
  const CommandResult r = run_pancake("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* command : {"run", "check", "render", "plot", "figure", "sweep", "study", "diff"})
    EXPECT_TRUE(contains(r.output, command)) << "pancake --help does not list " << command << ":\n" << r.output;
}

TEST(Cli, VersionExitsZero) {
  const CommandResult r = run_pancake("--version");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, PANCAKE_VERSION)) << r.output;
}

// ---- bad command lines: exit 2 ----

TEST(Cli, NoCommandIsBadInput) {
  const CommandResult r = run_pancake("");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(r.output.empty()) << "a missing command should say what is wrong";
}

TEST(Cli, UnknownCommandIsBadInput) {
  const CommandResult r = run_pancake("frobnicate");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(r.output.empty()) << "an unknown command should say what is wrong";
}

TEST(Cli, UnknownOptionIsBadInput) {
  const CommandResult r = run_pancake("check " + test_scene("two_floes.toml") + " --no-such-option");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST(Cli, MissingRequiredArgumentIsBadInput) {
  const CommandResult r = run_pancake("run " + test_scene("two_floes.toml"));  // no -o
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "output")) << r.output;
}

// ---- commands pointed at bad input: exit 2, say what is wrong, write nothing ----

struct CommandCase {
  std::string name;
  // arguments with {D} standing for a fresh temporary folder
  std::string args;
};

void PrintTo(const CommandCase& c, std::ostream* os) { *os << "pancake " << c.args; }

// the case's arguments with {D} the folder and {S} a valid scene
std::string command_args(const CommandCase& c, const fs::path& dir) {
  std::string args = c.args;
  replace_all(args, "{D}", shell_quote(dir));
  replace_all(args, "{S}", shell_quote(test_scene("two_floes.toml")));
  return args;
}

// a finished-looking run folder and two images for the commands to be pointed at
void bad_input_fixture(const TempDir& dir) {
  write_file(dir / "run" / "run.json", "{}\n");
  write_file(dir / "a.png", "not really a png");
  write_file(dir / "b.png", "not really a png either");
}

class BadInput : public ::testing::TestWithParam<CommandCase> {};

TEST_P(BadInput, BadInputExitsTwoAndWritesNothing) {
  TempDir dir("pancake-cli-badinput");
  bad_input_fixture(dir);
  const auto before = tree(dir.path());
  const std::string args = command_args(GetParam(), dir.path());

  const CommandResult r = run_pancake(args);
  EXPECT_LT(r.exit_code, 128)
      << "pancake " << args << " crashed (signal " << r.exit_code - 128 << "). Likely cause (seen before): "
      << "src/app/" << GetParam().name << "_command.cpp returns an action that does not own `opt`, so the "
      << "options struct CLI11 writes into is freed before parsing (use after free); `return [opt] { ... };`.";
  EXPECT_EQ(r.exit_code, 2) << "pancake " << args << "\n" << r.output;
  EXPECT_TRUE(contains(r.output, "error")) << r.output;
  EXPECT_EQ(tree(dir.path()), before) << "pancake " << args << " wrote something";
}

// a run folder without snapshots, files that are not PNGs, an output that is a file
const auto kCommandCases = ::testing::Values(CommandCase{"figure", "figure fig2 {D}/run -o {D}/fig2.png"},
                                              CommandCase{"diff", "diff {D}/a.png {D}/b.png --out {D}/diff.png"},
                                              CommandCase{"study", "study accuracy -o {D}/a.png"});
std::string command_case_name(const ::testing::TestParamInfo<CommandCase>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Commands, BadInput, kCommandCases, command_case_name);

// why valgrind cannot check the binary here ("" when it can): not installed, or unable to
// run it at all (libavcodec pulls in libhwy, whose start-up uses instructions some valgrind
// builds do not know, SIGILL before main)
std::string valgrind_unusable() {
  static const std::string why = [] {
    if (pancake::testing::run_command("command -v valgrind >/dev/null").exit_code != 0)
      return std::string("valgrind is not installed");
    const auto r = pancake::testing::run_command("valgrind -q --error-exitcode=99 '" + std::string(PANCAKE_BINARY) +
                                                 "' --version </dev/null");
    if (r.exit_code != 0) return "valgrind cannot run pancake here (exit " + std::to_string(r.exit_code) + ")";
    return std::string();
  }();
  return why;
}

// the same under valgrind, which sees a use after free whether or not it happens to crash
class BadInputMemcheck : public ::testing::TestWithParam<CommandCase> {};

TEST_P(BadInputMemcheck, ParsesItsOptionsWithoutMemoryErrors) {
  if (const std::string why = valgrind_unusable(); !why.empty()) GTEST_SKIP() << why;
  TempDir dir("pancake-cli-memcheck");
  bad_input_fixture(dir);
  const std::string args = command_args(GetParam(), dir.path());
  const CommandResult r = pancake::testing::run_command(
      "valgrind -q --error-exitcode=99 '" + std::string(PANCAKE_BINARY) + "' " + args + " </dev/null");
  EXPECT_NE(r.exit_code, 99)
      << "valgrind found memory errors in `pancake " << args << "`. Likely cause (seen before): src/app/"
      << GetParam().name << "_command.cpp returns an action that does not own `opt`; the options struct "
      << "CLI11 writes into is freed when add_" << GetParam().name << "_command returns. Fix: "
      << "`return [opt] { ... };`\n"
      << r.output.substr(0, 600);
  if (r.exit_code != 99) {
    EXPECT_EQ(r.exit_code, 2) << r.output.substr(0, 600);
  }
}

INSTANTIATE_TEST_SUITE_P(Commands, BadInputMemcheck, kCommandCases, command_case_name);

TEST(CheckMemcheck, ValidSceneWithOverridesHasNoMemoryErrors) {
  if (const std::string why = valgrind_unusable(); !why.empty()) GTEST_SKIP() << why;
  const CommandResult r = pancake::testing::run_command(
      "valgrind -q --error-exitcode=99 '" + std::string(PANCAKE_BINARY) + "' check " +
      shell_quote(test_scene("two_floes.toml")) + " --set contact.friction=0.5 --set gravity.g=9.81 </dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.output.substr(0, 1500);
}

// ---- pancake check ----

TEST(Check, ValidScenePrintsEffectsAndDerivedQuantities) {
  const CommandResult r = run_pancake("check " + test_scene("two_floes.toml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "valid")) << r.output;
  EXPECT_TRUE(contains(r.output, "effects: contact")) << r.output;
  for (const char* quantity : {"R1", "R2", "volume", "mass", "contact period", "time step"})
    EXPECT_TRUE(contains(r.output, quantity)) << "pancake check does not print " << quantity << ":\n" << r.output;
  // the paper's floe: d = 1 m, h = 0.167 m: R2 = h/2, R1 = d/2 - R2
  EXPECT_TRUE(contains(r.output, "0.0835 m")) << r.output;
  EXPECT_TRUE(contains(r.output, "0.4165 m")) << r.output;
}

TEST(Check, SceneWithoutEffectsSaysNone) {
  TempDir dir("pancake-cli-check");
  const fs::path scene = write_file(dir / "free.toml",
                                    "[run]\nduration = 0.1\n[domain]\nlength = 10.0\nwidth = 5.0\n"
                                    "[[floes.place]]\nposition = [5.0, 2.0, 0.0]\n");
  const CommandResult r = run_pancake("check " + shell_quote(scene));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "effects: none")) << r.output;
}

TEST(Check, OverrideSwitchesAnEffectOn) {
  const CommandResult r = run_pancake("check " + test_scene("two_floes.toml") + " --set gravity.g=9.81");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "gravity")) << r.output;
}

TEST(Check, TypoNamesTheKeyItsLineAndTheNearestKey) {
  const fs::path scene = test_scene("typo.toml");
  const int line = line_of(scene, "stifness =");
  ASSERT_GT(line, 0) << "tests/scenes/typo.toml must contain `stifness`";
  const CommandResult r = run_pancake("check " + shell_quote(scene));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "contact.stifness")) << r.output;
  EXPECT_TRUE(contains(r.output, ":" + std::to_string(line) + ":")) << "line " << line << " not named:\n"
                                                                      << r.output;
  EXPECT_TRUE(contains(r.output, "stiffness")) << r.output;
  EXPECT_TRUE(contains(r.output, "contact.stiffness")) << "no suggestion for the typo:\n" << r.output;
}

TEST(Check, NegativeThicknessNamesTheKey) {
  const fs::path scene = test_scene("negative_thickness.toml");
  const int line = line_of(scene, "thickness = -");
  ASSERT_GT(line, 0);
  const CommandResult r = run_pancake("check " + shell_quote(scene));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "floes.thickness")) << r.output;
  EXPECT_TRUE(contains(r.output, ":" + std::to_string(line) + ":")) << r.output;
}

TEST(Check, MissingFileNamesThePath) {
  TempDir dir("pancake-cli-check");
  const fs::path missing = dir / "no_such_scene.toml";
  const CommandResult r = run_pancake("check " + shell_quote(missing));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, missing.string())) << r.output;
}

TEST(Check, InvalidTomlIsBadInput) {
  TempDir dir("pancake-cli-check");
  const fs::path scene = write_file(dir / "broken.toml", "[run\nduration = 1\n");
  const CommandResult r = run_pancake("check " + shell_quote(scene));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, scene.string())) << r.output;
}

struct BadOverride {
  std::string name;
  std::string assignment;
  std::string named;  // what the message must contain
};

void PrintTo(const BadOverride& c, std::ostream* os) { *os << "--set " << c.assignment; }

class CheckBadOverride : public ::testing::TestWithParam<BadOverride> {};

TEST_P(CheckBadOverride, ExitsTwoNamingIt) {
  const BadOverride& c = GetParam();
  const CommandResult r = run_pancake("check " + test_scene("two_floes.toml") + " --set '" + c.assignment + "'");
  EXPECT_EQ(r.exit_code, 2) << "--set " << c.assignment << "\n" << r.output;
  EXPECT_TRUE(contains(r.output, c.named)) << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    Overrides, CheckBadOverride,
    ::testing::Values(BadOverride{"UnknownKey", "contact.stifness=1e5", "contact.stifness"},
                      BadOverride{"UnknownTable", "wave.height=3", "wave"},
                      BadOverride{"OutOfRange", "contact.restitution=1.5", "contact.restitution"},
                      BadOverride{"Negative", "floes.thickness=-0.1", "floes.thickness"},
                      BadOverride{"WrongType", "contact.stiffness=stiff", "contact.stiffness"},
                      BadOverride{"NoEquals", "contact.stiffness", "contact.stiffness"},
                      BadOverride{"NotAKey", "contact..stiffness=1", "contact..stiffness"}),
    [](const ::testing::TestParamInfo<BadOverride>& info) { return info.param.name; });

// ---- plot's legend ----

TEST(PlotCommand, TakesOneLabelPerRunAndRefusesAnotherCountNamingBoth) {
  TempDir dir("pancake-cli-plot-label");
  for (const char* run : {"a", "b"}) {
    std::string csv = "t,floes,barrier_force\n";
    for (int i = 0; i <= 20; ++i) csv += std::to_string(0.5 * i) + ",10," + std::to_string(100.0 * i) + "\n";
    write_file(dir / run / "series.csv", csv);
  }
  const std::string runs = shell_quote((dir / "a").string()) + " " + shell_quote((dir / "b").string());
  const fs::path out = dir / "f.svg";
  const CommandResult one = run_pancake("plot " + runs + " -o " + shell_quote(out.string()) + " --label 'current code'");
  EXPECT_EQ(one.exit_code, 2) << one.output;
  EXPECT_TRUE(contains(one.output, "--label given 1 time(s) for 2 run(s)")) << one.output;
  EXPECT_FALSE(fs::exists(out));
  // one value per --label: the second run's folder after a label is a run, not a label
  const CommandResult two = run_pancake("plot --label 'current code' " + shell_quote((dir / "a").string()) +
                                        " --label previous " + shell_quote((dir / "b").string()) + " -o " +
                                        shell_quote(out.string()));
  EXPECT_EQ(two.exit_code, 0) << two.output;
  EXPECT_TRUE(contains(two.output, "(2 runs)")) << two.output;
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
