// The Figure 3 plot: series read from run folders, smoothing, and vector/raster files that the
// usual tools open (PDF, SVG, PNG signatures).
#include "plot/force_plot.hpp"

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "test_support.hpp"

namespace pancake {
namespace {

using testing::read_file;
using testing::TempDir;
using testing::write_file;

std::filesystem::path fake_run(const TempDir& dir, const std::string& name) {
  std::string csv = "t,floes,barrier_force,kinetic\n";
  for (int i = 0; i <= 100; ++i) csv += std::to_string(0.1 * i) + ",10," + std::to_string(50.0 * i) + ",0\n";
  write_file(dir / name / "series.csv", csv);
  return dir / name;
}

TEST(ForcePlot, ReadsTheForceColumnAndLabelsASweepByWaveHeight) {
  TempDir dir("pancake-plot-read");
  const ForceSeries s = read_force_series(fake_run(dir, "waves.height=3.5"));
  ASSERT_EQ(s.t.size(), 101u);
  EXPECT_DOUBLE_EQ(s.force[100], 5000.0);
  EXPECT_EQ(s.label, "H = 3.5 m");
}

TEST(ForcePlot, SmoothingKeepsAConstantAndALineInTheInterior) {
  std::vector<double> t, c, line;
  for (int i = 0; i < 200; ++i) {
    t.push_back(0.1 * i);
    c.push_back(7.0);
    line.push_back(3.0 * i);
  }
  const auto sc = smooth(t, c, 2.0), sl = smooth(t, line, 2.0);
  for (double v : sc) EXPECT_NEAR(v, 7.0, 1e-12);
  // a centred window averages a line to itself away from the ends
  for (int i = 20; i < 180; ++i) EXPECT_NEAR(sl[i], line[i], 1e-9);
  EXPECT_EQ(smooth(t, line, 0.0), line);
}

// a spike train (one force peak per 8 s wave period) smoothed over a period is its mean, flat
// to the very last point kept; the half windows at the ends, where fewer samples would be
// averaged, are dropped
TEST(ForcePlot, SmoothedSeriesIsFlatForASpikeTrainAndDropsTheEnds) {
  ForceSeries s;
  for (int i = 0; i <= 240; ++i) {  // 0 .. 120 s every 0.5 s
    s.t.push_back(0.5 * i);
    s.force.push_back(i % 16 == 5 ? 1600.0 : 0.0);  // 1600 N once every 16 rows = 8 s
  }
  const ForceSeries m = smoothed(s, 8.0);
  ASSERT_FALSE(m.t.empty());
  EXPECT_NEAR(m.t.front(), 4.0, 1e-12);
  EXPECT_NEAR(m.t.back(), 116.0, 1e-12);
  // a window of 8 s holds 17 samples, one or two of them a spike: 1600/17 or 3200/17
  for (double f : m.force) {
    EXPECT_GE(f, 1600.0 / 17.0 - 1e-9);
    EXPECT_LE(f, 3200.0 / 17.0 + 1e-9);
  }
  EXPECT_EQ(smoothed(s, 0.0).t.size(), s.t.size());
}

TEST(ForcePlot, WritesPdfSvgAndPng) {
  TempDir dir("pancake-plot-write");
  const std::vector<ForceSeries> runs = {read_force_series(fake_run(dir, "waves.height=3")),
                                         read_force_series(fake_run(dir, "waves.height=4"))};
  plot_barrier_force(runs, dir / "f.pdf", "test");
  plot_barrier_force(runs, dir / "f.svg", "test");
  plot_barrier_force(runs, dir / "f.png", "test");
  EXPECT_EQ(read_file(dir / "f.pdf").substr(0, 5), "%PDF-");
  EXPECT_NE(read_file(dir / "f.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(read_file(dir / "f.png").substr(1, 3), "PNG");
  EXPECT_FALSE(std::filesystem::exists(dir / ".f.png.tmp"));
}

TEST(ForcePlot, BadInputNamesTheProblem) {
  TempDir dir("pancake-plot-bad");
  EXPECT_THROW(read_force_series(dir / "nothing"), InputError);
  const std::vector<ForceSeries> runs = {read_force_series(fake_run(dir, "r"))};
  EXPECT_THROW(plot_barrier_force(runs, dir / "f.jpg", "test"), InputError);
}

TEST(ForcePlot, DrawsIntoMemoryAndGrowsWithTime) {
  TempDir dir("pancake-plot-mem");
  const std::vector<ForceSeries> runs = {read_force_series(fake_run(dir, "waves.height=3.5"))};
  const auto count_coloured = [](const std::vector<std::uint8_t>& rgba) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < rgba.size(); i += 4)
      if (rgba[i] < 100 && rgba[i + 2] > 120) ++n;  // the first run's blue (0, 114, 178)
    return n;
  };
  const auto full = plot_barrier_force_rgba(runs, "t", 300, 200);
  ASSERT_EQ(full.size(), 300u * 200u * 4u);
  ForcePlotRange early;
  early.t_now = 2.0;
  const auto part = plot_barrier_force_rgba(runs, "t", 300, 200, early);
  ForcePlotRange none;
  none.t_now = -0.5 + 0.5;  // t = 0: only the first point, no line
  const auto start = plot_barrier_force_rgba(runs, "t", 300, 200, none);
  EXPECT_GT(count_coloured(full), count_coloured(part));
  EXPECT_GT(count_coloured(part), count_coloured(start));
  EXPECT_EQ(full[3], 255);
}

}  // namespace
}  // namespace pancake
