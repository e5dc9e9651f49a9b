// The VTK output: each snapshot as PolyData (.vtp) with the floe centres as points and
// velocity, height, id, orientation and normal as point data, and floes.pvd listing them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "io/snapshots.hpp"
#include "io/vtk.hpp"
#include "test_support.hpp"

namespace {

using namespace pancake;
using pancake::testing::contains;
using pancake::testing::read_file;
using pancake::testing::TempDir;

FloeArrays three_floes() {
  FloeArrays f;
  f.push_back(0, Vec3(1.0, 2.0, 0.125), Quat::Identity(), Vec3(0.5, -0.25, 0.1), Vec3(0, 0, 1), false);
  const Quat tilted(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
  f.push_back(4, Vec3(3.0, 1.5, -0.05), tilted, Vec3(1.0, 0.0, 0.0), Vec3::Zero(), false);
  f.push_back(7, Vec3(5.5, 0.25, 0.0), Quat::Identity(), Vec3::Zero(), Vec3::Zero(), true);
  return f;
}

// attribute value of the element that starts at `at`
std::string attribute(const std::string& text, std::size_t at, const std::string& name) {
  const std::size_t end = text.find('>', at);
  const std::size_t p = text.find(" " + name + "=\"", at);
  if (p == std::string::npos || p > end) return "";
  const std::size_t v = p + name.size() + 3;
  return text.substr(v, text.find('"', v) - v);
}

struct Array {
  int components = 0;
  std::string type;
  std::vector<double> values;
};

// the DataArray called name (the first one when several share it)
Array data_array(const std::string& text, const std::string& name) {
  const std::size_t at = text.find("<DataArray type=\"" );
  for (std::size_t p = at; p != std::string::npos; p = text.find("<DataArray ", p + 1)) {
    if (attribute(text, p, "Name") != name) continue;
    Array a;
    a.type = attribute(text, p, "type");
    a.components = std::atoi(attribute(text, p, "NumberOfComponents").c_str());
    EXPECT_EQ(attribute(text, p, "format"), "ascii");
    const std::size_t body = text.find('>', p) + 1;
    std::istringstream in(text.substr(body, text.find("</DataArray>", body) - body));
    double v;
    while (in >> v) a.values.push_back(v);
    return a;
  }
  ADD_FAILURE() << "no DataArray " << name;
  return {};
}

TEST(Vtp, PointsAndPointDataOfEveryFloe) {
  const FloeArrays f = three_floes();
  const std::string vtp = snapshot_vtp(f);
  EXPECT_EQ(vtp.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"", 0), 0u);
  EXPECT_TRUE(contains(vtp, "NumberOfPoints=\"3\""));
  EXPECT_TRUE(contains(vtp, "NumberOfVerts=\"3\""));
  EXPECT_TRUE(contains(vtp, "</VTKFile>\n"));

  const Array points = data_array(vtp, "position");
  ASSERT_EQ(points.components, 3);
  ASSERT_EQ(points.values.size(), 9u);
  for (std::size_t i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(points.values[3 * i + c], f.position[i][c]);

  const Array velocity = data_array(vtp, "velocity");
  ASSERT_EQ(velocity.components, 3);
  ASSERT_EQ(velocity.values.size(), 9u);
  EXPECT_EQ(velocity.values[0], 0.5);
  EXPECT_EQ(velocity.values[1], -0.25);
  EXPECT_EQ(velocity.values[3], 1.0);

  const Array height = data_array(vtp, "height");
  ASSERT_EQ(height.components, 1);
  ASSERT_EQ(height.values.size(), 3u);
  EXPECT_EQ(height.values[0], 0.125);
  EXPECT_EQ(height.values[1], -0.05);

  const Array id = data_array(vtp, "id");
  EXPECT_EQ(id.type, "UInt32");
  EXPECT_EQ(id.values, (std::vector<double>{0, 4, 7}));

  const Array q = data_array(vtp, "orientation");
  ASSERT_EQ(q.components, 4);
  ASSERT_EQ(q.values.size(), 12u);
  EXPECT_EQ(q.values[4], f.orientation[1].w());
  EXPECT_EQ(q.values[6], f.orientation[1].y());

  const Array normal = data_array(vtp, "normal");
  ASSERT_EQ(normal.components, 3);
  ASSERT_EQ(normal.values.size(), 9u);
  EXPECT_EQ(normal.values[2], 1.0);  // level floe: axis up
  EXPECT_NEAR(normal.values[3], std::sin(0.3), 1e-15);  // tilted about y: axis leans to +x
  EXPECT_NEAR(normal.values[5], std::cos(0.3), 1e-15);

  // one vertex cell per point, so that ParaView shows them as they are
  EXPECT_EQ(data_array(vtp, "connectivity").values, (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(data_array(vtp, "offsets").values, (std::vector<double>{1, 2, 3}));
}

TEST(Vtp, NumbersReadBackExactly) {
  FloeArrays f;
  const double x = 0.1 + 0.2;  // not a short decimal
  f.push_back(0, Vec3(x, 1.0 / 3.0, -2.0 / 7.0), Quat::Identity(), Vec3(1e-17, 0, 0), Vec3::Zero(), false);
  const std::string vtp = snapshot_vtp(f);
  const Array p = data_array(vtp, "position");
  ASSERT_EQ(p.values.size(), 3u);
  EXPECT_EQ(p.values[0], x);
  EXPECT_EQ(p.values[1], 1.0 / 3.0);
  EXPECT_EQ(p.values[2], -2.0 / 7.0);
  EXPECT_EQ(data_array(vtp, "velocity").values[0], 1e-17);
}

TEST(Vtp, NoFloesIsAValidEmptyPiece) {
  const std::string vtp = snapshot_vtp(FloeArrays{});
  EXPECT_TRUE(contains(vtp, "NumberOfPoints=\"0\""));
  EXPECT_TRUE(data_array(vtp, "velocity").values.empty());
}

TEST(Pvd, ListsTheDataSetsWithTheirTimes) {
  const std::string pvd = pvd_text(pvd_entry(0.0, "snapshots/snap_000000.vtp") +
                                   pvd_entry(0.5, "snapshots/snap_000001.vtp"));
  EXPECT_EQ(pvd.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"", 0), 0u);
  EXPECT_TRUE(contains(pvd, "<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"snapshots/snap_000000.vtp\"/>"));
  EXPECT_TRUE(contains(pvd, "<DataSet timestep=\"0.5\" group=\"\" part=\"0\" file=\"snapshots/snap_000001.vtp\"/>"));
  EXPECT_LT(pvd.find("snap_000000"), pvd.find("snap_000001"));
  EXPECT_TRUE(contains(pvd, "</Collection>\n</VTKFile>\n"));
}

TEST(SnapshotWriter, WritesCsvAndVtpAndUpdatesIndexAndPvd) {
  TempDir dir;
  SnapshotWriter w(dir.path());
  FloeArrays f = three_floes();
  w.write(0, 0.0, f);
  EXPECT_TRUE(std::filesystem::exists(dir / "snapshots/snap_000000.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "snapshots/snap_000000.vtp"));
  std::string pvd = read_file(dir / "floes.pvd");
  EXPECT_TRUE(contains(pvd, "file=\"snapshots/snap_000000.vtp\""));
  EXPECT_FALSE(contains(pvd, "snap_000001"));

  f.position[0].z() = 0.75;
  w.write(250, 0.5, f);
  EXPECT_EQ(w.count(), 2u);
  EXPECT_EQ(read_file(dir / "snapshots/index.csv"),
            "step,t,file\n0,0,snap_000000.csv\n250,0.5,snap_000001.csv\n");
  pvd = read_file(dir / "floes.pvd");
  EXPECT_TRUE(contains(pvd, "timestep=\"0.5\" group=\"\" part=\"0\" file=\"snapshots/snap_000001.vtp\""));
  const std::string vtp = read_file(dir / "snapshots/snap_000001.vtp");
  EXPECT_EQ(vtp, snapshot_vtp(f));
  EXPECT_EQ(data_array(vtp, "height").values[0], 0.75);
  // nothing left behind by the atomic writes
  for (const auto& e : std::filesystem::directory_iterator(dir.path() / "snapshots"))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

TEST(SnapshotWriter, RestoredWriterContinuesTheIndexAndPvd) {
  TempDir a_dir, b_dir;
  const FloeArrays f = three_floes();
  SnapshotWriter a(a_dir.path());
  a.write(0, 0.0, f);
  SnapshotWriter b(b_dir.path());
  b.restore(a.index_text(), a.count(), a.pvd_entries());
  a.write(10, 0.1, f);
  b.write(10, 0.1, f);
  EXPECT_EQ(read_file(a_dir / "snapshots/index.csv"), read_file(b_dir / "snapshots/index.csv"));
  EXPECT_EQ(read_file(a_dir / "floes.pvd"), read_file(b_dir / "floes.pvd"));
  EXPECT_EQ(read_file(a_dir / "snapshots/snap_000001.vtp"), read_file(b_dir / "snapshots/snap_000001.vtp"));
}

}  // namespace
