// SeriesRecorder: the header of series.csv and the barrier force as a mean over each interval.
#include "io/series.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "core/world.hpp"
#include "scene/scene_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using pancake::SeriesRecorder;
using pancake::World;
using pancake::testing::split;
using pancake::testing::read_file;
using pancake::testing::TempDir;

namespace {

// one floe sliding at 1 m/s into a barrier at x = 10 m; its rim touches after 0.1 s
const char* kBarrierScene = R"(
[run]
duration = 1.0
threads = 1
[domain]
length = 20.0
width = 8.75
[floes]
diameter = 1.0
thickness = 0.167
[[floes.place]]
position = [9.4, 4.0, 0.0]
velocity = [1.0, 0.0, 0.0]
[contact]
restitution = 0.5
[barrier]
position = 10.0
)";

pancake::Scene barrier_scene() { return pancake::parse_scene_text(kBarrierScene, "series_test.toml"); }


std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::size_t column(const std::string& name) {
  const auto header = split(SeriesRecorder::header());
  const auto at = std::find(header.begin(), header.end(), name);
  EXPECT_NE(at, header.end()) << "series.csv has no column " << name;
  return static_cast<std::size_t>(at - header.begin());
}

// the cells of the last row written
std::vector<std::string> last_row(const SeriesRecorder& s) { return split(lines_of(s.text()).back()); }

double cell(const std::vector<std::string>& row, const std::string& name) { return std::stod(row.at(column(name))); }

TEST(Series, HeaderStartsWithTheContractColumnsInOrder) {
  const std::vector<std::string> contract = {"t",         "floes",       "barrier_force", "kinetic",
                                             "potential", "elastic",     "work_buoyancy", "work_drag",
                                             "dissipated_normal", "dissipated_friction", "energy_error"};
  const auto header = split(SeriesRecorder::header());
  ASSERT_GE(header.size(), contract.size());
  EXPECT_TRUE(std::equal(contract.begin(), contract.end(), header.begin())) << SeriesRecorder::header();
  // no column twice
  auto sorted = header;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << SeriesRecorder::header();
}

TEST(Series, StartsWithTheHeaderLineAlone) {
  SeriesRecorder s;
  EXPECT_EQ(s.text(), std::string(SeriesRecorder::header()) + "\n");
  EXPECT_EQ(s.force_time, 0.0);
  EXPECT_EQ(s.interval_time, 0.0);
}

TEST(Series, RowsHaveEveryColumnAndTheWorldsTime) {
  World world(barrier_scene());
  SeriesRecorder s;
  s.add_row(world);
  for (int i = 0; i < 7; ++i) {
    world.step();
    s.add_step(world);
  }
  s.add_row(world);
  const auto lines = lines_of(s.text());
  ASSERT_EQ(lines.size(), 3u);
  const std::size_t columns = split(lines[0]).size();
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(split(lines[i]).size(), columns) << lines[i];
  EXPECT_EQ(std::stod(split(lines[1])[0]), 0.0);
  EXPECT_EQ(std::stod(split(lines[2])[0]), world.time()) << "t is not written exactly";
  EXPECT_EQ(split(lines[2])[column("floes")], "1");
  EXPECT_EQ(cell(split(lines[2]), "kinetic"), world.ledger().kinetic);
}

TEST(Series, MeanBarrierForceOverAnIntervalIsTheTimeAverage) {
  World world(barrier_scene());
  SeriesRecorder s;
  s.add_row(world);
  const int steps_per_row = 20;
  int rows_with_force = 0, rows_with_varying_force = 0;
  while (world.time() < 0.3) {
    double sum = 0.0, peak = 0.0;
    double least = 1e300;
    for (int i = 0; i < steps_per_row; ++i) {
      world.step();
      s.add_step(world);
      const double f = world.barrier_force();
      sum += f;
      peak = std::max(peak, f);
      least = std::min(least, f);
    }
    // the step is constant: the time average is the plain mean of the steps' forces
    EXPECT_NEAR(s.interval_time, steps_per_row * world.dt(), 1e-12);
    const double expected = sum / steps_per_row;
    s.add_row(world);
    const auto row = last_row(s);
    const double written = cell(row, "barrier_force");
    EXPECT_NEAR(written, expected, 1e-9 * std::max(1.0, std::abs(expected))) << "t = " << world.time();
    EXPECT_NEAR(cell(row, "barrier_force_peak"), peak, 1e-9 * std::max(1.0, peak)) << "t = " << world.time();
    EXPECT_EQ(s.force_time, 0.0) << "add_row did not reset the interval";
    EXPECT_EQ(s.interval_time, 0.0);
    EXPECT_EQ(s.peak_force, 0.0);
    if (expected > 0.0) ++rows_with_force;
    if (peak > 1.01 * expected && least < expected && expected > 0.0) {
      ++rows_with_varying_force;
      // the mean is not the last step's force
      EXPECT_NE(written, world.barrier_force());
    }
  }
  EXPECT_GT(rows_with_force, 0) << "the floe never pushed on the barrier (positive force)";
  EXPECT_GT(rows_with_varying_force, 0) << "the force never varied within an interval: the test proves little";
}

TEST(Series, RowWithoutStepsTakesTheForceOfTheMoment) {
  World world(barrier_scene());
  SeriesRecorder s;
  s.add_row(world);
  EXPECT_EQ(cell(last_row(s), "barrier_force"), 0.0);
  // into the contact without recording steps
  while (world.time() < 0.13 || world.barrier_force() <= 0.0) {
    world.step();
    ASSERT_LT(world.time(), 0.5) << "no barrier contact";
  }
  s.add_row(world);
  EXPECT_EQ(cell(last_row(s), "barrier_force"), world.barrier_force());
}

TEST(Series, IntervalsOfUnequalLengthAreEachTheirOwnAverage) {
  World world(barrier_scene());
  SeriesRecorder s;
  while (world.time() < 0.12) {  // to just after first touch
    world.step();
  }
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    world.step();
    s.add_step(world);
    sum += world.barrier_force();
  }
  s.add_row(world);
  EXPECT_NEAR(cell(last_row(s), "barrier_force"), sum / 3.0, 1e-9 * std::max(1.0, sum));
  sum = 0.0;
  for (int i = 0; i < 40; ++i) {
    world.step();
    s.add_step(world);
    sum += world.barrier_force();
  }
  s.add_row(world);
  EXPECT_NEAR(cell(last_row(s), "barrier_force"), sum / 40.0, 1e-9 * std::max(1.0, sum));
}

TEST(Series, WriteWritesTheTextWhole) {
  TempDir dir("pancake-series");
  World world(barrier_scene());
  SeriesRecorder s;
  s.add_row(world);
  world.step();
  s.add_step(world);
  s.add_row(world);
  s.write(dir / "series.csv");
  EXPECT_EQ(read_file(dir / "series.csv"), s.text());
  // a later write replaces it (the run rewrites the file as it grows)
  s.add_step(world);
  s.add_row(world);
  s.write(dir / "series.csv");
  EXPECT_EQ(read_file(dir / "series.csv"), s.text());
  EXPECT_EQ(lines_of(read_file(dir / "series.csv")).size(), 4u);
}

TEST(Series, SetTextRestoresAResumedFile) {
  SeriesRecorder s;
  const std::string earlier = std::string(SeriesRecorder::header()) + "\n0,1,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  s.set_text(earlier);
  EXPECT_EQ(s.text(), earlier);
}

}  // namespace
