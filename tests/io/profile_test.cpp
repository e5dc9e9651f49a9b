// profile.csv: floe volume per unit area in 1 m bins along x.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/profile.hpp"
#include "test_support.hpp"

namespace {

using namespace pancake;
using pancake::testing::read_file;
using pancake::testing::TempDir;

FloeArrays floes_at(const std::vector<double>& xs) {
  FloeArrays f;
  std::uint32_t id = 0;
  for (double x : xs) f.push_back(id++, Vec3(x, 1.0, 0.0), Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
  return f;
}

TEST(Profile, ThicknessOfAKnownLayout) {
  // volume 0.5 m^3 each, width 2 m: one floe in a 1 m bin is 0.25 m of ice
  const FloeArrays f = floes_at({0.2, 0.7, 3.5, 3.0, 9.999, -0.5, 10.0, 12.0});
  const std::vector<double> h = thickness_profile(f, 0.5, 10.0, 2.0);
  ASSERT_EQ(h.size(), 10u);
  const std::vector<double> expected{0.5, 0, 0, 0.5, 0, 0, 0, 0, 0, 0.25};
  EXPECT_EQ(h, expected);  // floes at x < 0 and x >= length count nowhere
}

TEST(Profile, PartialLastBinUsesItsOwnArea) {
  const FloeArrays f = floes_at({10.2, 10.4});
  const std::vector<double> h = thickness_profile(f, 0.5, 10.5, 2.0);
  ASSERT_EQ(h.size(), 11u);
  EXPECT_EQ(h[10], 1.0 / (0.5 * 2.0));
}

TEST(Profile, UniformLayerGivesItsMeanThickness) {
  // a floe per 0.25 m in x at one y: 4 floes per bin
  std::vector<double> xs;
  for (int i = 0; i < 40; ++i) xs.push_back(0.125 + 0.25 * i);
  const std::vector<double> h = thickness_profile(floes_at(xs), 0.1, 10.0, 4.0);
  for (double v : h) EXPECT_DOUBLE_EQ(v, 4 * 0.1 / 4.0);
}

TEST(ProfileRecorder, RowsPerSnapshotAndTheWholeFileWritten) {
  TempDir dir;
  ProfileRecorder p(0.5, 3.0, 2.0);
  p.add(0.0, floes_at({0.5}));
  p.add(2.5, floes_at({0.5, 2.1, 2.2}));
  const std::string expected =
      "t,x,thickness\n"
      "0,0.5,0.25\n0,1.5,0\n0,2.5,0\n"
      "2.5,0.5,0.25\n2.5,1.5,0\n2.5,2.5,0.5\n";
  EXPECT_EQ(p.text(), expected);
  p.write(dir / "profile.csv");
  EXPECT_EQ(read_file(dir / "profile.csv"), expected);

  ProfileRecorder q(0.5, 3.0, 2.0);
  q.set_text(p.text());
  EXPECT_EQ(q.text(), expected);
}

}  // namespace
