// `pancake run` through the real binary: what it writes (run.json, series.csv, snapshots/),
// what it refuses before writing anything, --force, --quiet, and bit-for-bit determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "app/thread_tuner.hpp"
#include "core/floe_shape.hpp"
#include "core/world.hpp"
#include "io/checkpoint.hpp"
#include "scene/scene_file.hpp"
#include "scene/sha256.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using pancake::testing::tree;
using pancake::testing::split;
using pancake::testing::CommandResult;
using pancake::testing::read_file;
using pancake::testing::run_pancake;
using pancake::testing::TempDir;
using pancake::testing::write_file;
using pancake::testing::contains;
using pancake::testing::shell_quote;
using pancake::testing::test_scene;

namespace {

// ---- a small JSON reader, enough to check run.json's structure and types ----

struct Json;
using JsonObject = std::map<std::string, Json>;
using JsonArray = std::vector<Json>;

struct Json {
  std::variant<std::nullptr_t, bool, double, std::string, std::shared_ptr<JsonArray>, std::shared_ptr<JsonObject>>
      value;

  bool is_number() const { return std::holds_alternative<double>(value); }
  bool is_string() const { return std::holds_alternative<std::string>(value); }
  bool is_array() const { return std::holds_alternative<std::shared_ptr<JsonArray>>(value); }
  bool is_object() const { return std::holds_alternative<std::shared_ptr<JsonObject>>(value); }
  double number() const { return std::get<double>(value); }
  const std::string& string() const { return std::get<std::string>(value); }
  const JsonArray& array() const { return *std::get<std::shared_ptr<JsonArray>>(value); }
  const JsonObject& object() const { return *std::get<std::shared_ptr<JsonObject>>(value); }
  bool has(const std::string& key) const { return is_object() && object().count(key) > 0; }
  const Json& operator[](const std::string& key) const {
    if (!has(key)) throw std::runtime_error("run.json: no key " + key);
    return object().at(key);
  }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}
  Json parse() {
    Json v = value();
    skip();
    if (i_ != s_.size()) fail("trailing text");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("invalid JSON at offset " + std::to_string(i_) + ": " + what);
  }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void expect(char c) {
    skip();
    if (i_ >= s_.size() || s_[i_] != c) fail(std::string("expected ") + c);
    ++i_;
  }
  bool literal(const std::string& word) {
    if (s_.compare(i_, word.size(), word) != 0) return false;
    i_ += word.size();
    return true;
  }
  std::string string_value() {
    expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c == '\\') {
        if (i_ >= s_.size()) fail("unterminated escape");
        const char e = s_[i_++];
        switch (e) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'u': out += '?'; i_ += 4; break;
          default: out += e;
        }
      } else {
        out += c;
      }
    }
    if (i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
  Json value() {
    skip();
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    Json v;
    if (c == '{') {
      ++i_;
      auto obj = std::make_shared<JsonObject>();
      skip();
      if (s_[i_] == '}') {
        ++i_;
      } else {
        for (;;) {
          const std::string k = string_value();
          if (obj->count(k)) fail("duplicate key " + k);
          expect(':');
          (*obj)[k] = value();
          skip();
          if (s_[i_] == ',') { ++i_; continue; }
          expect('}');
          break;
        }
      }
      v.value = obj;
    } else if (c == '[') {
      ++i_;
      auto arr = std::make_shared<JsonArray>();
      skip();
      if (s_[i_] == ']') {
        ++i_;
      } else {
        for (;;) {
          arr->push_back(value());
          skip();
          if (s_[i_] == ',') { ++i_; continue; }
          expect(']');
          break;
        }
      }
      v.value = arr;
    } else if (c == '"') {
      v.value = string_value();
    } else if (literal("true")) {
      v.value = true;
    } else if (literal("false")) {
      v.value = false;
    } else if (literal("null")) {
      v.value = nullptr;
    } else {
      std::size_t used = 0;
      try {
        v.value = std::stod(s_.substr(i_, 40), &used);
      } catch (const std::exception&) {
        fail("not a value");
      }
      i_ += used;
    }
    return v;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

Json read_json(const fs::path& file) { return JsonParser(read_file(file)).parse(); }

// ---- helpers ----


std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}



// the rows of snapshots/index.csv after its header
struct IndexRow {
  unsigned long long step;
  double t;
  std::string file;
};
std::vector<IndexRow> snapshot_index(const fs::path& out) {
  const auto lines = lines_of(read_file(out / "snapshots" / "index.csv"));
  std::vector<IndexRow> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i]);
    if (cells.size() != 3) throw std::runtime_error("index.csv: bad row " + lines[i]);
    rows.push_back({std::stoull(cells[0]), std::stod(cells[1]), cells[2]});
  }
  return rows;
}

CommandResult run_scene(const std::string& scene, const fs::path& out, const std::string& extra = "") {
  return run_pancake("run " + shell_quote(scene) + " -o " + shell_quote(out) + " " + extra);
}

constexpr const char* kSeriesColumns[] = {"t",       "floes",        "barrier_force",     "kinetic",
                                          "potential", "elastic",    "work_buoyancy",     "work_drag",
                                          "dissipated_normal", "dissipated_friction", "energy_error"};
constexpr const char* kSnapshotHeader = "id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz";

// ---- what a run writes ----

class RunOutput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("pancake-run-output");
    scene_ = test_scene("two_floes.toml");
    out_ = dir_->path() / "out";
    result_ = new CommandResult(run_scene(scene_, out_, "--threads 1"));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
    result_ = nullptr;
    dir_ = nullptr;
  }
  void SetUp() override { ASSERT_EQ(result_->exit_code, 0) << result_->output; }

  static TempDir* dir_;
  static std::string scene_;
  static fs::path out_;
  static CommandResult* result_;
};
TempDir* RunOutput::dir_ = nullptr;
std::string RunOutput::scene_;
fs::path RunOutput::out_;
CommandResult* RunOutput::result_ = nullptr;

TEST_F(RunOutput, RunJsonHasTheContractKeys) {
  ASSERT_TRUE(fs::exists(out_ / "run.json"));
  Json j;
  ASSERT_NO_THROW(j = read_json(out_ / "run.json")) << read_file(out_ / "run.json");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["status"].string(), "completed");
  EXPECT_EQ(j["version"].string(), PANCAKE_VERSION);
  ASSERT_TRUE(j["scene"].is_object());
  EXPECT_EQ(j["scene"]["path"].string(), scene_);
  EXPECT_EQ(j["scene"]["sha256"].string(), pancake::sha256_hex(read_file(scene_)));
  EXPECT_EQ(j["seed"].number(), 7.0);
  for (const char* key : {"dt", "steps", "sim_time", "wall_seconds", "floe_steps_per_second", "threads"})
    EXPECT_TRUE(j.has(key) && j[key].is_number()) << "run.json: " << key << " missing or not a number";
  EXPECT_EQ(j["threads"].number(), 1.0);
  EXPECT_GT(j["dt"].number(), 0.0);
  EXPECT_GT(j["steps"].number(), 0.0);
  EXPECT_NEAR(j["sim_time"].number(), j["steps"].number() * j["dt"].number(), 1e-9);
  EXPECT_NEAR(j["sim_time"].number(), 0.2, j["dt"].number());
  EXPECT_GE(j["wall_seconds"].number(), 0.0);
  EXPECT_GE(j["floe_steps_per_second"].number(), 0.0);

  ASSERT_TRUE(j["effects"].is_array());
  std::vector<std::string> effects;
  for (const Json& e : j["effects"].array()) effects.push_back(e.string());
  EXPECT_EQ(effects, std::vector<std::string>{"contact"});

  ASSERT_TRUE(j["floe"].is_object());
  const pancake::FloeShape shape = pancake::make_floe_shape(1.0, 0.167, 900.0);
  EXPECT_DOUBLE_EQ(j["floe"]["volume"].number(), shape.volume);
  EXPECT_DOUBLE_EQ(j["floe"]["mass"].number(), shape.mass);
  ASSERT_TRUE(j["floe"]["inertia"].is_array());
  ASSERT_EQ(j["floe"]["inertia"].array().size(), 3u);
  EXPECT_DOUBLE_EQ(j["floe"]["inertia"].array()[0].number(), shape.inertia.x());
  EXPECT_DOUBLE_EQ(j["floe"]["inertia"].array()[1].number(), shape.inertia.y());
  EXPECT_DOUBLE_EQ(j["floe"]["inertia"].array()[2].number(), shape.inertia.z());
}

TEST_F(RunOutput, SeriesStartsWithTheContractColumnsInOrder) {
  const auto lines = lines_of(read_file(out_ / "series.csv"));
  ASSERT_FALSE(lines.empty());
  const auto header = split(lines[0]);
  ASSERT_GE(header.size(), std::size(kSeriesColumns)) << lines[0];
  for (std::size_t i = 0; i < std::size(kSeriesColumns); ++i)
    EXPECT_EQ(header[i], kSeriesColumns[i]) << "series.csv column " << i;
}

TEST_F(RunOutput, SeriesHasOneRowPerIntervalAndEndsAtTheFinalTime) {
  const auto lines = lines_of(read_file(out_ / "series.csv"));
  const std::size_t columns = split(lines.at(0)).size();
  // 0.2 s at 0.01 s: the initial row and 20 more
  ASSERT_EQ(lines.size(), 1u + 21u);
  double previous_t = -1.0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i]);
    ASSERT_EQ(cells.size(), columns) << "row " << i << ": " << lines[i];
    const double t = std::stod(cells[0]);
    EXPECT_GT(t, previous_t) << "row " << i;
    previous_t = t;
    EXPECT_EQ(cells[1], "2") << "row " << i << " floes";
  }
  EXPECT_EQ(std::stod(split(lines[1])[0]), 0.0);
  const Json j = read_json(out_ / "run.json");
  EXPECT_EQ(previous_t, j["sim_time"].number()) << "the last row is not the final state";
}

TEST_F(RunOutput, SnapshotIndexAndFiles) {
  const auto index_lines = lines_of(read_file(out_ / "snapshots" / "index.csv"));
  ASSERT_FALSE(index_lines.empty());
  EXPECT_EQ(index_lines[0], "step,t,file");
  const auto rows = snapshot_index(out_);
  // 0.2 s every 0.05 s: t = 0, 0.05, 0.1, 0.15, 0.2
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows.front().step, 0u);
  EXPECT_EQ(rows.front().t, 0.0);
  const Json j = read_json(out_ / "run.json");
  EXPECT_EQ(static_cast<double>(rows.back().step), j["steps"].number());
  EXPECT_EQ(rows.back().t, j["sim_time"].number());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(rows[i].step, rows[i - 1].step);
      EXPECT_NEAR(rows[i].t, 0.05 * static_cast<double>(i), j["dt"].number());
    }
    const fs::path file = out_ / "snapshots" / rows[i].file;
    ASSERT_TRUE(fs::exists(file)) << rows[i].file;
    const auto lines = lines_of(read_file(file));
    ASSERT_EQ(lines.size(), 3u) << rows[i].file;  // header and two floes
    EXPECT_EQ(lines[0], kSnapshotHeader) << rows[i].file;
    EXPECT_EQ(split(lines[1]).size(), 14u);
    EXPECT_EQ(split(lines[1])[0], "0");
    EXPECT_EQ(split(lines[2])[0], "1");
  }
}

TEST_F(RunOutput, FirstSnapshotIsThePlacedState) {
  const auto rows = snapshot_index(out_);
  ASSERT_FALSE(rows.empty());
  const auto lines = lines_of(read_file(out_ / "snapshots" / rows.front().file));
  ASSERT_EQ(lines.size(), 3u);
  // the two floes of two_floes.toml, flat (identity quaternion), at their placed velocity
  EXPECT_EQ(lines[1], "0,9.4,4,0,1,0,0,0,1,0,0,0,0,0");
  EXPECT_EQ(lines[2], "1,10.6,4,0,1,0,0,0,-1,0,0,0,0,0");
}

TEST_F(RunOutput, NoTemporaryFilesAreLeft) {
  for (const auto& e : fs::recursive_directory_iterator(out_))
    EXPECT_FALSE(contains(e.path().filename().string(), ".tmp")) << e.path();
}

TEST_F(RunOutput, PrintsASummaryAndNoProgressLinesOnAShortRun) {
  // not a terminal: no bar (no carriage returns); a run this short ends before the first
  // plain progress line is due
  EXPECT_FALSE(contains(result_->output, "\r")) << result_->output;
  EXPECT_FALSE(contains(result_->output, "progress:")) << result_->output;
  EXPECT_TRUE(contains(result_->output, "done:")) << result_->output;
  EXPECT_TRUE(contains(result_->output, out_.string())) << result_->output;
}

// ---- the final state is always written ----

TEST(RunFinalState, WrittenWithSnapshotIntervalZero) {
  TempDir dir("pancake-run-final");
  const fs::path out = dir / "out";
  const CommandResult r =
      run_scene(test_scene("two_floes.toml"), out, "-q --set output.snapshot_interval=0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = snapshot_index(out);
  const Json j = read_json(out / "run.json");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(static_cast<double>(rows.back().step), j["steps"].number());
  EXPECT_EQ(rows.back().t, j["sim_time"].number());
  EXPECT_LE(rows.size(), 2u) << "snapshot_interval = 0 should write only the initial and final states";
  for (const auto& row : rows) {
    ASSERT_TRUE(fs::exists(out / "snapshots" / row.file)) << row.file;
    EXPECT_EQ(lines_of(read_file(out / "snapshots" / row.file)).at(0), kSnapshotHeader);
  }
}

TEST(RunFinalState, WrittenWhenTheIntervalDoesNotDivideTheDuration) {
  TempDir dir("pancake-run-final");
  const fs::path out = dir / "out";
  const CommandResult r = run_scene(test_scene("two_floes.toml"), out,
                                    "-q --set output.snapshot_interval=0.07 --set output.series_interval=0.03");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json j = read_json(out / "run.json");
  const auto rows = snapshot_index(out);
  ASSERT_EQ(rows.size(), 4u);  // 0, 0.07, 0.14 and the final 0.2
  EXPECT_EQ(static_cast<double>(rows.back().step), j["steps"].number());
  const auto series = lines_of(read_file(out / "series.csv"));
  EXPECT_EQ(std::stod(split(series.back())[0]), j["sim_time"].number()) << "the final state has no series row";
}

// ---- refusals: nothing written ----

TEST(RunRefuses, NonEmptyOutputFolderIsLeftUntouched) {
  TempDir dir("pancake-run-refuse");
  const fs::path out = dir / "out";
  write_file(out / "notes.txt", "precious results\n");
  write_file(out / "sub" / "data.csv", "a,b\n1,2\n");
  const auto before = tree(dir.path());
  const auto mtime = fs::last_write_time(out / "notes.txt");

  const CommandResult r = run_scene(test_scene("two_floes.toml"), out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, out.string())) << r.output;
  EXPECT_TRUE(contains(r.output, "--force")) << r.output;
  EXPECT_EQ(tree(dir.path()), before) << "a refused run changed the folder";
  EXPECT_EQ(fs::last_write_time(out / "notes.txt"), mtime);
}

TEST(RunRefuses, OutputThatIsAFile) {
  TempDir dir("pancake-run-refuse");
  const fs::path out = write_file(dir / "out", "a file, not a folder\n");
  const CommandResult r = run_scene(test_scene("two_floes.toml"), out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(read_file(out), "a file, not a folder\n");
}

TEST(RunRefuses, BadSceneBeforeAnythingIsWritten) {
  TempDir dir("pancake-run-refuse");
  const fs::path out = dir / "out";
  const CommandResult r = run_scene(test_scene("typo.toml"), out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "contact.stifness")) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "the output folder was created for a bad scene";
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(RunRefuses, BadOverrideBeforeAnythingIsWritten) {
  TempDir dir("pancake-run-refuse");
  const fs::path out = dir / "out";
  const CommandResult r = run_scene(test_scene("two_floes.toml"), out, "--set contact.restitution=0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "contact.restitution")) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RunRefuses, MissingSceneBeforeAnythingIsWritten) {
  TempDir dir("pancake-run-refuse");
  const fs::path out = dir / "out";
  const fs::path missing = dir / "absent.toml";
  const CommandResult r = run_scene(missing.string(), out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, missing.string())) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RunRefuses, TimeStepPastTheStabilityLimit) {
  TempDir dir("pancake-run-refuse");
  const fs::path out = dir / "out";
  const std::string scene = test_scene("two_floes.toml");
  // the limit the message must name, as the library computes it
  const pancake::Scene s = pancake::load_scene(scene);
  const pancake::FloeShape shape = pancake::make_floe_shape(s.floes.diameter, s.floes.thickness, s.floes.density);
  const pancake::TimeStepInfo info = pancake::time_step_for(s, shape, pancake::mass_model_for(s, shape));
  ASSERT_GT(info.critical, 0.0);
  ASSERT_LT(info.critical, 0.02) << "the test's dt must be past the limit";
  std::ostringstream limit;
  limit << info.critical;

  const CommandResult r = run_scene(scene, out, "--set run.dt=0.02");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "run.dt")) << r.output;
  EXPECT_TRUE(contains(r.output, "0.02")) << "the value is not named:\n" << r.output;
  EXPECT_TRUE(contains(r.output, "stability limit")) << r.output;
  EXPECT_TRUE(contains(r.output, limit.str())) << "the limit " << limit.str() << " is not named:\n" << r.output;
  EXPECT_FALSE(fs::exists(out)) << "an unstable dt wrote the output folder";

  // pancake check refuses it too
  const CommandResult c = run_pancake("check " + shell_quote(scene) + " --set run.dt=0.02");
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_TRUE(contains(c.output, "stability limit")) << c.output;
}

TEST(RunRefuses, TimeStepBelowTheLimitRuns) {
  TempDir dir("pancake-run-refuse");
  const fs::path out = dir / "out";
  const CommandResult r = run_scene(test_scene("two_floes.toml"), out, "-q --set run.dt=0.001");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(out / "run.json")["dt"].number(), 0.001);
}

TEST(RunRefuses, ResumeAndForceTogether) {
  TempDir dir("pancake-run-refuse");
  const fs::path out = dir / "out";
  const CommandResult r = run_scene(test_scene("two_floes.toml"), out, "--resume --force");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RunRefuses, ResumeWithoutACheckpointWritesNothing) {
  TempDir dir("pancake-run-refuse");
  const fs::path out = dir / "out";
  const CommandResult r = run_scene(test_scene("two_floes.toml"), out, "--resume");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RunRefuses, ThreadCountThatIsNotANumber) {
  TempDir dir("pancake-run-refuse");
  const CommandResult r = run_scene(test_scene("two_floes.toml"), dir / "out", "--threads many");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunRefuses, NegativeThreadCount) {
  // the scene's run.threads = -3 is refused; the command line's --threads -2 must be too
  TempDir dir("pancake-run-refuse");
  const CommandResult r = run_scene(test_scene("two_floes.toml"), dir / "out", "-q --threads -2");
  EXPECT_EQ(r.exit_code, 2)
      << "`pancake run --threads -2` was accepted (it silently runs with the scene's run.threads): "
         "src/app/run_command.cpp uses -1 as the 'from the scene' sentinel, so --threads needs "
         "->check(CLI::NonNegativeNumber).\n"
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out")) << "a refused command line wrote the output folder";
}

// ---- --force, --quiet, an empty folder ----

TEST(RunFolder, ForceStartsOver) {
  TempDir dir("pancake-run-force");
  const fs::path out = dir / "out";
  write_file(out / "stale.txt", "from an earlier run\n");
  write_file(out / "snapshots" / "snap_999999.csv", "stale\n");
  const CommandResult r = run_scene(test_scene("two_floes.toml"), out, "--force -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / "stale.txt"));
  EXPECT_FALSE(fs::exists(out / "snapshots" / "snap_999999.csv"));
  EXPECT_EQ(read_json(out / "run.json")["status"].string(), "completed");
  EXPECT_TRUE(fs::exists(out / "series.csv"));
  EXPECT_TRUE(fs::exists(out / "snapshots" / "index.csv"));
}

TEST(RunFolder, ForceOverAnEarlierRunGivesTheSameBytes) {
  TempDir dir("pancake-run-force");
  const fs::path a = dir / "a", b = dir / "b";
  ASSERT_EQ(run_scene(test_scene("two_floes.toml"), a, "-q").exit_code, 0);
  ASSERT_EQ(run_scene(test_scene("two_floes.toml"), b, "-q --set output.snapshot_interval=0.01").exit_code, 0);
  ASSERT_EQ(run_scene(test_scene("two_floes.toml"), b, "-q --force").exit_code, 0);
  auto ta = tree(a), tb = tree(b);
  const auto drop_run_json = [](auto& t) {
    t.erase(std::remove_if(t.begin(), t.end(), [](const auto& e) { return e.first == "run.json"; }), t.end());
  };
  drop_run_json(ta);
  drop_run_json(tb);
  EXPECT_EQ(ta, tb) << "--force left files of the earlier run behind";
}

TEST(RunFolder, EmptyExistingFolderIsAccepted) {
  TempDir dir("pancake-run-empty");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  const CommandResult r = run_scene(test_scene("two_floes.toml"), out, "-q");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "run.json"));
}

TEST(RunFolder, NestedOutputFolderIsCreated) {
  TempDir dir("pancake-run-nested");
  const fs::path out = dir / "a" / "b" / "c";
  const CommandResult r = run_scene(test_scene("two_floes.toml"), out, "-q");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "run.json"));
}

TEST(RunFolder, QuietPrintsNothingOnSuccess) {
  TempDir dir("pancake-run-quiet");
  const CommandResult r = run_scene(test_scene("two_floes.toml"), dir / "out", "--quiet");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");
  const CommandResult s = run_scene(test_scene("two_floes.toml"), dir / "out2", "-q");
  EXPECT_EQ(s.exit_code, 0) << s.output;
  EXPECT_EQ(s.output, "");
}

TEST(RunFolder, ThreadsOptionIsRecorded) {
  TempDir dir("pancake-run-threads");
  const CommandResult r = run_scene(test_scene("two_floes.toml"), dir / "out", "-q --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(dir / "out" / "run.json")["threads"].number(), 2.0);
}

// run.threads = 0 (automatic): run.json says so, gives the most it may use (the CPUs this
// process may run on), and counts the steps taken on each thread count
TEST(RunFolder, AutomaticThreadsAreRecorded) {
  TempDir dir("pancake-run-threads-auto");
  const CommandResult r = run_scene(test_scene("two_floes.toml"), dir / "auto", "-q --threads 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json j = read_json(dir / "auto" / "run.json");
  EXPECT_EQ(j["threads"].number(), static_cast<double>(pancake::app::usable_cpus()));
  EXPECT_EQ(std::get<bool>(j["threads_automatic"].value), true);
  double steps = 0.0;
  for (const auto& [threads, count] : j["steps_by_threads"].object()) {
    EXPECT_GE(std::stoi(threads), 1);
    EXPECT_LE(std::stoi(threads), pancake::app::usable_cpus());
    steps += count.number();
  }
  EXPECT_EQ(steps, j["steps"].number());

  const CommandResult f = run_scene(test_scene("two_floes.toml"), dir / "fixed", "-q --threads 3");
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const Json k = read_json(dir / "fixed" / "run.json");
  EXPECT_EQ(std::get<bool>(k["threads_automatic"].value), false);
  ASSERT_EQ(k["steps_by_threads"].object().size(), 1u);
  EXPECT_EQ(k["steps_by_threads"]["3"].number(), k["steps"].number());
}

TEST(RunFolder, OverrideIsAppliedAndTheSceneHashIsTheFiles) {
  TempDir dir("pancake-run-set");
  const std::string scene = test_scene("two_floes.toml");
  const CommandResult r = run_scene(scene, dir / "out", "-q --set run.seed=42 --set gravity.g=1.0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json j = read_json(dir / "out" / "run.json");
  EXPECT_EQ(j["seed"].number(), 42.0);
  std::vector<std::string> effects;
  for (const Json& e : j["effects"].array()) effects.push_back(e.string());
  EXPECT_NE(std::find(effects.begin(), effects.end(), "gravity"), effects.end());
  EXPECT_EQ(j["scene"]["sha256"].string(), pancake::sha256_hex(read_file(scene)));
}

// ---- determinism: same bytes run after run and for any thread count ----

struct RunFiles {
  std::string series, index, final_snapshot;
};

RunFiles run_files(const fs::path& out) {
  RunFiles f;
  f.series = read_file(out / "series.csv");
  f.index = read_file(out / "snapshots" / "index.csv");
  const auto rows = snapshot_index(out);
  if (!rows.empty()) f.final_snapshot = read_file(out / "snapshots" / rows.back().file);
  return f;
}

TEST(RunDeterminism, SameBytesRunAfterRunAndForAnyThreadCount) {
  TempDir dir("pancake-run-determinism");
  const std::string scene = test_scene("pile.toml");
  const fs::path a = dir / "a", b = dir / "b", c = dir / "c";
  ASSERT_EQ(run_scene(scene, a, "-q --threads 1").exit_code, 0);
  ASSERT_EQ(run_scene(scene, b, "-q --threads 1").exit_code, 0);
  ASSERT_EQ(run_scene(scene, c, "-q --threads 2").exit_code, 0);
  const RunFiles fa = run_files(a), fb = run_files(b), fc = run_files(c);

  // the scene must exercise contacts, floe-floe and with the barrier, or the test proves little
  const auto lines = lines_of(fa.series);
  ASSERT_GT(lines.size(), 10u);
  const auto header = split(lines[0]);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  double max_barrier = 0.0, max_dissipated = 0.0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i]);
    max_barrier = std::max(max_barrier, std::stod(cells.at(column("barrier_force"))));
    max_dissipated = std::max(max_dissipated, std::stod(cells.at(column("dissipated_normal"))));
  }
  EXPECT_GT(max_barrier, 0.0) << "pile.toml never pushes on its barrier";
  EXPECT_GT(max_dissipated, 0.0) << "pile.toml has no collisions";
  ASSERT_FALSE(fa.final_snapshot.empty());
  EXPECT_EQ(lines_of(fa.final_snapshot).size(), 9u);  // header and eight floes

  EXPECT_EQ(fa.series, fb.series) << "series.csv differs between two identical runs";
  EXPECT_EQ(fa.index, fb.index);
  EXPECT_EQ(fa.final_snapshot, fb.final_snapshot) << "final snapshot differs between two identical runs";
  EXPECT_EQ(fa.series, fc.series) << "series.csv differs between --threads 1 and --threads 2";
  EXPECT_EQ(fa.index, fc.index);
  EXPECT_EQ(fa.final_snapshot, fc.final_snapshot) << "final snapshot differs between --threads 1 and 2";
}

TEST(RunDeterminism, EveryEffectOnSameBytesForOneAndTwoThreads) {
  // a random layer in the paper's wave: water, drag, contacts and the parallel narrow phase
  TempDir dir("pancake-run-determinism-waves");
  const std::string scene = test_scene("wave_layer.toml");
  ASSERT_EQ(run_scene(scene, dir / "a", "-q --threads 1").exit_code, 0);
  ASSERT_EQ(run_scene(scene, dir / "b", "-q --threads 2").exit_code, 0);
  const RunFiles a = run_files(dir / "a"), b = run_files(dir / "b");
  ASSERT_GT(lines_of(a.final_snapshot).size(), 200u);
  EXPECT_EQ(a.series, b.series) << "series.csv differs between --threads 1 and --threads 2";
  EXPECT_EQ(a.final_snapshot, b.final_snapshot) << "final snapshot differs between --threads 1 and 2";
}

TEST(RunDeterminism, ShortenedPaperSceneSameBytesForOneAndTwoThreads) {
  // scenes/paper/short-H3.5.toml (557 floes: past the size at which the per-floe loops and the
  // broad phase split over threads) with inflow, barrier and every effect, for 3 s
  TempDir dir("pancake-run-determinism-paper");
  const std::string scene = std::string(PANCAKE_SCENES) + "/paper/short-H3.5.toml";
  const std::string args = "-q --set run.duration=3 --set output.snapshot_interval=1 --threads ";
  ASSERT_EQ(run_scene(scene, dir / "a", args + "1").exit_code, 0);
  ASSERT_EQ(run_scene(scene, dir / "b", args + "2").exit_code, 0);
  const RunFiles a = run_files(dir / "a"), b = run_files(dir / "b");
  ASSERT_GT(lines_of(a.final_snapshot).size(), 500u);
  EXPECT_EQ(a.series, b.series) << "series.csv differs between --threads 1 and --threads 2";
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.final_snapshot, b.final_snapshot) << "final snapshot differs between --threads 1 and 2";
  // automatic: on a machine with two CPUs or more, a run longer than the tuner's first window
  // (0.5 s of stepping) has tried a second count
  ASSERT_EQ(run_scene(scene, dir / "c", args + "0").exit_code, 0);
  const RunFiles c = run_files(dir / "c");
  EXPECT_EQ(a.series, c.series) << "series.csv differs between --threads 1 and --threads 0 (automatic)";
  EXPECT_EQ(a.final_snapshot, c.final_snapshot) << "final snapshot differs between --threads 1 and automatic";
  const Json j = read_json(dir / "c" / "run.json");
  if (pancake::app::usable_cpus() > 1 && j["wall_seconds"].number() > 1.5) {
    EXPECT_GE(j["steps_by_threads"].object().size(), 2u) << "the automatic run never changed its thread count";
  }
}

TEST(RunDeterminism, SeedIsTheOnlySourceOfRandomness) {
  // a random layer: the same seed gives the same floes, another seed other floes
  TempDir dir("pancake-run-seed");
  const fs::path scene = write_file(dir / "layer.toml",
                                    "[run]\nduration = 0.05\nseed = 5\nthreads = 1\n"
                                    "[domain]\nlength = 6.0\nwidth = 3.0\n"
                                    "[floes]\nconcentration = 0.3\n"
                                    "[contact]\n"
                                    "[output]\nseries_interval = 0.01\nsnapshot_interval = 0\n");
  ASSERT_EQ(run_scene(scene.string(), dir / "a", "-q").exit_code, 0);
  ASSERT_EQ(run_scene(scene.string(), dir / "b", "-q").exit_code, 0);
  ASSERT_EQ(run_scene(scene.string(), dir / "c", "-q --set run.seed=6").exit_code, 0);
  const RunFiles a = run_files(dir / "a"), b = run_files(dir / "b"), c = run_files(dir / "c");
  EXPECT_EQ(a.final_snapshot, b.final_snapshot);
  EXPECT_EQ(a.series, b.series);
  EXPECT_NE(a.final_snapshot, c.final_snapshot) << "run.seed does not change the random layer";
}

}  // namespace

// A layer of spheres runs on between outputs (World::step(false): each step's second half
// kick and the next one's first in one pass): the run, with rows, snapshots and checkpoints
// at intervals that fall between steps, ends in the state and the ledger of a world settled
// at every step, to the bit (its final checkpoint holds both)
TEST(SphereRun, StepsBetweenOutputsRunOnAndEndInTheSettledState) {
  using pancake::testing::TempDir;
  using pancake::testing::write_file;
  TempDir dir;
  std::string scene = R"([run]
duration = 0.1
threads = 1

[domain]
length = 6.0
width = 2.0

[floes]
diameter = 0.167
thickness = 0.167
density = 900.0

[contact]
stiffness = 167e3
restitution = 0.25
friction = 0.35

[barrier]
position = 2.7

[output]
series_interval = 0.0123
snapshot_interval = 0.0371
checkpoint_interval = 0.029
)";
  for (int i = 0; i < 60; ++i) {
    const double a = 0.71 * i;
    std::ostringstream place;
    place.precision(17);
    place << "\n[[floes.place]]\nposition = [" << 0.5 + 0.19 * (i % 12) << ", " << 0.1 + 0.19 * (i / 12) + 0.01 * std::sin(a)
          << ", 0.0]\nvelocity = [" << 1.5 * std::cos(a) << ", " << 1.5 * std::sin(1.3 * a)
          << ", 0.0]\nangular_velocity = [0.0, 0.0, " << 2.0 * std::cos(0.5 * a) << "]\n";
    scene += place.str();
  }
  const auto path = write_file(dir / "spheres.toml", scene);
  const auto out = dir / "out";
  const CommandResult r = run_scene(path.string(), out, "-q");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  pancake::World w(pancake::load_scene(path));
  while (w.time() < 0.1 - 0.5 * w.dt()) w.step();
  const pancake::CheckpointState c = pancake::read_checkpoint(out);
  EXPECT_EQ(c.world.steps, w.steps());
  const pancake::FloeArrays& f = c.world.floes;
  ASSERT_EQ(f.size(), w.floes().size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f.position[i], w.floes().position[i]) << i;
    EXPECT_EQ(f.velocity[i], w.floes().velocity[i]) << i;
    EXPECT_EQ(f.angular_velocity[i], w.floes().angular_velocity[i]) << i;
    EXPECT_EQ(f.orientation[i].coeffs(), w.floes().orientation[i].coeffs()) << i;
  }
  EXPECT_EQ(c.world.ledger.dissipated_normal, w.ledger().dissipated_normal);
  EXPECT_GT(w.ledger().dissipated_normal, 0.0);
  EXPECT_EQ(c.world.ledger.dissipated_friction, w.ledger().dissipated_friction);
}
