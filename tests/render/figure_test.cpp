// pancake figure fig2: which snapshots it picks, the 2x2 image labelled a-d, and its errors.
#include "render/figure.hpp"

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "render/png_writer.hpp"
#include "test_support.hpp"

namespace pancake::render {
namespace {

using pancake::testing::contains;
using pancake::testing::run_pancake;
using pancake::testing::shell_quote;

std::vector<SnapshotEntry> times(std::initializer_list<double> ts) {
  std::vector<SnapshotEntry> out;
  for (double t : ts) out.push_back({0, t, "f"});
  return out;
}

std::vector<double> picked(const std::vector<SnapshotEntry>& e, std::optional<double> at = std::nullopt) {
  std::vector<double> out;
  for (const auto& s : pick_fig2_snapshots(e, 2.0, at)) out.push_back(s.t);
  return out;
}

TEST(Fig2, PicksTheLastFourTwoSecondsApart) {
  EXPECT_EQ(picked(times({0, 1, 2, 3, 4, 5, 6, 7, 8, 9})), (std::vector<double>{3, 5, 7, 9}));
  // times a step off the round number still count
  EXPECT_EQ(picked(times({0, 2.0004, 4, 6.0002, 8, 9.5})), (std::vector<double>{2.0004, 4, 6.0002, 8}));
  EXPECT_EQ(picked(times({0, 2, 4, 6, 8, 10}), 2.0), (std::vector<double>{2, 4, 6, 8}));
}

TEST(Fig2, NoFourSnapshotsTwoSecondsApartIsAClearError) {
  try {
    picked(times({0, 5, 10, 15, 20}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "no four snapshots 2 s apart")) << e.what();
    EXPECT_TRUE(contains(e.what(), "0, 5, 10, 15, 20")) << e.what();
  }
  EXPECT_THROW(picked(times({0, 2, 4, 6, 8}), 3.0), InputError);  // no snapshot at 3 s
  EXPECT_THROW(picked(times({0, 2, 4, 6, 8}), 4.0), InputError);  // 10 s is missing
}

class Fig2Command : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new pancake::testing::TempDir("pancake-fig2");
    const auto r = run_pancake("run " + shell_quote(pancake::testing::test_scene("two_floes.toml")) + " -o " +
                               shell_quote(*dir_ / "run") + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static pancake::testing::TempDir* dir_;
};
pancake::testing::TempDir* Fig2Command::dir_ = nullptr;

TEST_F(Fig2Command, WritesFourLabelledPanelsInOneImage) {
  // two_floes.toml snapshots every 0.05 s for 0.2 s: four panels 0.05 s apart
  const auto out = *dir_ / "fig2.png";
  const auto r = run_pancake("figure fig2 " + shell_quote(*dir_ / "run") + " -o " + shell_quote(out) +
                             " --spacing 0.05 --size 160x90");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const PngFile png = read_png(out);
  EXPECT_EQ(png.image.width, 2 * 160 + 3 * 4);
  EXPECT_EQ(png.image.height, 2 * 90 + 3 * 4);
  // the last four (times are whole steps: 0.0497 s, 0.1002 s, ...)
  const auto t = pancake::testing::split(png.text.at("Simulated time"), ',');
  ASSERT_EQ(t.size(), 4u) << png.text.at("Simulated time");
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(std::stod(t[std::size_t(k)]), 0.05 * (k + 1), 0.002) << k;
  // the gaps between the panels are white, the panels are not
  const auto px = [&](int x, int y) { return png.image.rgba[(std::size_t(y) * png.image.width + x) * 4]; };
  EXPECT_EQ(px(2, 50), 255);
  EXPECT_EQ(px(160 + 5, 50), 255);
  EXPECT_LT(px(80, 80), 255);
}

TEST_F(Fig2Command, ARunWithoutSnapshotsTwoSecondsApartExitsTwo) {
  const auto out = *dir_ / "none.png";
  const auto r = run_pancake("figure fig2 " + shell_quote(*dir_ / "run") + " -o " + shell_quote(out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "no four snapshots 2 s apart")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto bad = run_pancake("figure fig2 " + shell_quote(*dir_ / "nothing") + " -o " + shell_quote(out));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

}  // namespace
}  // namespace pancake::render
