#include "core/narrow_phase.hpp"

#include "core/face_contact.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace pancake {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double parallel_cos = 0.99;

CoreDisk disk(const Vec3& centre, const Vec3& axis, double r1) {
  return {centre, axis.normalized(), r1};
}

// axis turned from +z by angle about the unit direction `about`
Vec3 tilted_z(double angle, const Vec3& about) {
  return Eigen::AngleAxisd(angle, about.normalized()) * Vec3::UnitZ();
}

// an independent point-to-filled-disk distance: axial and radial parts
double distance_to_disk(const Vec3& p, const CoreDisk& d) {
  const Vec3 v = p - d.centre;
  const double axial = v.dot(d.axis);
  const double radial = (v - axial * d.axis).norm();
  const double out = std::max(0.0, radial - d.r1);
  return std::sqrt(axial * axial + out * out);
}

// nearest point of the filled disk: drop onto the plane, pull in to the rim
Vec3 nearest_on_disk(const Vec3& p, const CoreDisk& d) {
  const Vec3 v = p - d.centre;
  const Vec3 in_plane = v - v.dot(d.axis) * d.axis;
  const double radial = in_plane.norm();
  return radial <= d.r1 ? Vec3(d.centre + in_plane) : Vec3(d.centre + (d.r1 / radial) * in_plane);
}

void expect_on_disk(const Vec3& p, const CoreDisk& d, double tol) {
  const Vec3 v = p - d.centre;
  const double axial = v.dot(d.axis);
  EXPECT_NEAR(axial, 0.0, tol);
  EXPECT_LE((v - axial * d.axis).norm(), d.r1 + tol);
}

void expect_valid(const ClosestPoints& c, const CoreDisk& a, const CoreDisk& b) {
  ASSERT_TRUE(c.on_a.allFinite() && c.on_b.allFinite() && std::isfinite(c.distance));
  expect_on_disk(c.on_a, a, 1e-12);
  expect_on_disk(c.on_b, b, 1e-12);
  EXPECT_NEAR((c.on_b - c.on_a).norm(), c.distance, 1e-12);
}

void expect_vec_near(const Vec3& got, const Vec3& want, double tol) {
  EXPECT_NEAR(got.x(), want.x(), tol);
  EXPECT_NEAR(got.y(), want.y(), tol);
  EXPECT_NEAR(got.z(), want.z(), tol);
}

// points of a polar grid on the filled disk (into pts, reused), and the farthest any disk
// point is from one
double polar_grid(const CoreDisk& d, int n_radial, int n_angle, std::vector<Vec3>& pts) {
  const Vec3 u = d.axis.unitOrthogonal(), v = d.axis.cross(u);
  pts.assign(1, d.centre);
  for (int j = 0; j < n_angle; ++j) {
    const double t = 2.0 * pi * j / n_angle;
    const Vec3 dir = std::cos(t) * u + std::sin(t) * v;
    for (int i = 1; i <= n_radial; ++i) pts.push_back(d.centre + (d.r1 * i / n_radial) * dir);
  }
  return d.r1 / (2.0 * n_radial) + pi * d.r1 / n_angle;
}

// ---- disk_disk_closest: hand-computed configurations ----

TEST(NarrowPhaseDiskDisk, CoplanarRimRim) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({1.2, 0.5, 0}, {0, 0, 1}, 0.3);
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_NEAR(c.distance, 1.3 - 0.7, 1e-12);
  const Vec3 dir = Vec3(1.2, 0.5, 0) / 1.3;
  expect_vec_near(c.on_a, 0.4 * dir, 1e-9);
  expect_vec_near(c.on_b, b.centre - 0.3 * dir, 1e-9);
}

TEST(NarrowPhaseDiskDisk, CoplanarTiltedRimRim) {
  // b is turned about the centre line: its rim still reaches toward a in a's plane
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({1.0, 0, 0}, tilted_z(0.7, {1, 0, 0}), 0.3);
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_NEAR(c.distance, 0.3, 1e-12);
  expect_vec_near(c.on_a, {0.4, 0, 0}, 1e-9);
  expect_vec_near(c.on_b, {0.7, 0, 0}, 1e-9);
}

TEST(NarrowPhaseDiskDisk, VerticalRimAboveFace) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.5);
  const CoreDisk b = disk({0.1, 0.2, 0.5}, {1, 0, 0}, 0.3);
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_NEAR(c.distance, 0.2, 1e-12);
  expect_vec_near(c.on_a, {0.1, 0.2, 0}, 1e-9);
  expect_vec_near(c.on_b, {0.1, 0.2, 0.2}, 1e-9);
}

TEST(NarrowPhaseDiskDisk, TiltedRimAboveFace) {
  // the lowest point of a tilted disk is c - r unit(z - (z.n) n); below it lies a's face
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.5);
  const CoreDisk b = disk({-0.1, 0.15, 0.4}, tilted_z(1.1, {1, 2, 0}), 0.3);
  const Vec3 down = (Vec3::UnitZ() - b.axis.z() * b.axis).normalized();
  const Vec3 lowest = b.centre - 0.3 * down;
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_NEAR(c.distance, lowest.z(), 1e-12);
  expect_vec_near(c.on_b, lowest, 1e-9);
  expect_vec_near(c.on_a, {lowest.x(), lowest.y(), 0}, 1e-9);
  // the same pair seen from the other side
  const ClosestPoints r = disk_disk_closest(b, a);
  EXPECT_NEAR(r.distance, c.distance, 1e-12);
  expect_vec_near(r.on_a, lowest, 1e-9);
}

TEST(NarrowPhaseDiskDisk, ParallelStackedFaceFace) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  for (const Vec3& axis_b : {Vec3(0, 0, 1), Vec3(0, 0, -1)}) {
    const CoreDisk b = disk({0.3, -0.2, 0.16}, axis_b, 0.35);
    const ClosestPoints c = disk_disk_closest(a, b);
    expect_valid(c, a, b);
    EXPECT_NEAR(c.distance, 0.16, 1e-12);
  }
}

TEST(NarrowPhaseDiskDisk, ParallelOffsetBeyondFaces) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({0.6, 0.8, 0.1}, {0, 0, 1}, 0.35);
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_NEAR(c.distance, std::hypot(1.0 - 0.75, 0.1), 1e-12);
  expect_vec_near(c.on_a, {0.24, 0.32, 0}, 1e-12);
}

TEST(NarrowPhaseDiskDisk, Coaxial) {
  const CoreDisk a = disk({1, 2, 3}, {1, 1, 0}, 0.4);
  const CoreDisk b = disk(a.centre + 0.25 * a.axis, a.axis, 0.2);
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_NEAR(c.distance, 0.25, 1e-12);
  // coaxial but slightly tilted: still the axial gap, to first order in the tilt
  const CoreDisk t = disk(b.centre, Eigen::AngleAxisd(1e-7, Vec3::UnitZ()) * a.axis, 0.2);
  const ClosestPoints ct = disk_disk_closest(a, t);
  expect_valid(ct, a, t);
  EXPECT_NEAR(ct.distance, 0.25 - 0.2 * std::sin(1e-7), 1e-12);
}

TEST(NarrowPhaseDiskDisk, PerpendicularCrossingIntersects) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({0.1, 0, 0.1}, {0, 1, 0}, 0.3);
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_EQ(c.distance, 0.0);
  const ContactGeometry g = floe_floe_contact(a, 0.08, b, 0.08, parallel_cos);
  EXPECT_TRUE(g.cores_intersect);
  ASSERT_TRUE(g.touching);
  EXPECT_EQ(g.share, 1.0);
  EXPECT_TRUE(g.single.normal.allFinite());
  EXPECT_NEAR(g.single.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(g.single.overlap, 0.16, 1e-12);
}

TEST(NarrowPhaseDiskDisk, PerpendicularBeside) {
  // b stands on a's plane beside a's rim: rim to rim across the gap
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.5);
  const CoreDisk b = disk({1.0, 0, 0}, {0, 1, 0}, 0.3);
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_NEAR(c.distance, 0.2, 1e-12);
  expect_vec_near(c.on_a, {0.5, 0, 0}, 1e-9);
  expect_vec_near(c.on_b, {0.7, 0, 0}, 1e-9);
}

TEST(NarrowPhaseDiskDisk, RimPointExactlyOnFace) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.5);
  const CoreDisk b = disk({0.1, 0, 0.3}, {0, 1, 0}, 0.3);
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_NEAR(c.distance, 0.0, 1e-12);
  expect_vec_near(c.on_b, {0.1, 0, 0}, 1e-9);
}

TEST(NarrowPhaseDiskDisk, TouchingRims) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk coplanar = disk({0.7, 0, 0}, {0, 0, 1}, 0.3);
  EXPECT_NEAR(disk_disk_closest(a, coplanar).distance, 0.0, 1e-12);
  // tilted rims meeting at (0.4, 0, 0)
  const Vec3 axis = tilted_z(0.5, {0, 1, 0});
  const Vec3 in_plane = axis.cross(Vec3::UnitY()).normalized();
  const CoreDisk tilted = disk(Vec3(0.4, 0, 0) + 0.3 * in_plane * (in_plane.x() > 0 ? 1 : -1),
                               axis, 0.3);
  const ClosestPoints c = disk_disk_closest(a, tilted);
  expect_valid(c, a, tilted);
  EXPECT_NEAR(c.distance, 0.0, 1e-12);
  expect_vec_near(c.on_a, {0.4, 0, 0}, 1e-9);
}

TEST(NarrowPhaseDiskDisk, TiltedIntersecting) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({0.3, 0.1, 0.05}, tilted_z(0.4, {1, 1, 0}), 0.35);
  const ClosestPoints c = disk_disk_closest(a, b);
  expect_valid(c, a, b);
  EXPECT_EQ(c.distance, 0.0);
}

TEST(NarrowPhaseDiskDisk, SphereLimit) {
  const CoreDisk p = disk({0.1, 0.2, 0.3}, {0, 0, 1}, 0.0);
  const CoreDisk q = disk({0.4, -0.2, 0.3}, {1, 0, 0}, 0.0);
  EXPECT_NEAR(disk_disk_closest(p, q).distance, 0.5, 1e-12);
  // a point above a face, and beside a rim
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const ClosestPoints above = disk_disk_closest(p, a);
  expect_valid(above, p, a);
  EXPECT_NEAR(above.distance, 0.3, 1e-12);
  const CoreDisk beside = disk({0.7, 0, 0.4}, {0, 0, 1}, 0.0);
  const ClosestPoints c = disk_disk_closest(a, beside);
  expect_valid(c, a, beside);
  EXPECT_NEAR(c.distance, 0.5, 1e-12);
  expect_vec_near(c.on_a, {0.4, 0, 0}, 1e-12);
}

TEST(NarrowPhaseDiskDisk, FarFromOriginKeepsPrecision) {
  const Vec3 far(587.3, 4.1, -0.2);
  const CoreDisk a = disk(far, {0, 0, 1}, 0.5);
  const CoreDisk b = disk(far + Vec3(0.1, 0.2, 0.5), {1, 0, 0}, 0.3);
  const ClosestPoints c = disk_disk_closest(a, b);
  EXPECT_NEAR(c.distance, 0.2, 1e-12);
  expect_vec_near(c.on_b, far + Vec3(0.1, 0.2, 0.2), 1e-9);
}

TEST(NarrowPhaseDiskDisk, DegenerateInputsGiveNoNan) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const std::vector<CoreDisk> others{
      a,                                                           // identical
      disk({0, 0, 0}, {0, 0, -1}, 0.4),                            // flipped
      disk({0, 0, 0}, {1, 0, 0}, 0.4),                             // same centre, crossing
      disk({0, 0, 0}, {0, 0, 1}, 0.0),                             // point at the centre
      disk({0, 0, 0.1}, tilted_z(1e-13, {1, 0, 0}), 0.4),          // parallel to round-off
      disk({0, 0, 0.1}, tilted_z(3e-12, {1, 0, 0}), 0.4),          // just not parallel
      disk({0.8, 0, 0}, {0, 0, 1}, 0.4),                           // coplanar touching
      disk({0.8, 0, 0}, tilted_z(1e-9, {0, 1, 0}), 0.4),           // nearly coplanar touching
      disk({0, 0, 0.2}, tilted_z(pi / 2, {1, 0, 0}), 0.2),         // rim on the face's centre
  };
  for (const CoreDisk& b : others) {
    const ClosestPoints c = disk_disk_closest(a, b);
    expect_valid(c, a, b);
    const ClosestPoints r = disk_disk_closest(b, a);
    expect_valid(r, b, a);
    EXPECT_NEAR(c.distance, r.distance, 1e-12);
    const ContactGeometry g = floe_floe_contact(a, 0.08, b, 0.08, parallel_cos);
    EXPECT_TRUE(g.touching);
    EXPECT_GE(g.share, 0.0);
    EXPECT_LE(g.share, 1.0);
    EXPECT_NEAR(g.normal.norm(), 1.0, 1e-12);
    if (g.share > 0.0) {
      EXPECT_TRUE(g.single.point.allFinite());
      EXPECT_NEAR(g.single.normal.norm(), 1.0, 1e-12);
      EXPECT_TRUE(std::isfinite(g.single.overlap));
    }
    for (const Vec3& v : {g.theta_axis, g.rho2_by_centre_b, g.rho2_by_turn_a, g.rho2_by_turn_b})
      EXPECT_TRUE(v.allFinite());
  }
}

// ---- disk_disk_closest against brute force ----

CoreDisk random_disk(std::mt19937_64& rng, int family, const CoreDisk* first) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random_axis = [&] {
    Vec3 v;
    do v = Vec3(u(rng), u(rng), u(rng));
    while (v.norm() < 0.1 || v.norm() > 1.0);
    return Vec3(v.normalized());
  };
  const double r1 = 0.05 + 0.45 * (0.5 * (u(rng) + 1.0));
  const Vec3 centre = 0.6 * Vec3(u(rng), u(rng), u(rng));
  if (!first) return {centre, random_axis(), r1};
  switch (family) {
    case 1: {  // nearly parallel, stacked or offset
      const double tilt = std::pow(10.0, -1.0 - 5.0 * 0.5 * (u(rng) + 1.0));
      const Vec3 axis = Eigen::AngleAxisd(tilt, first->axis.unitOrthogonal()) * first->axis;
      return {first->centre + 0.2 * u(rng) * first->axis + 0.7 * u(rng) * axis.unitOrthogonal(),
              axis, r1};
    }
    case 2: {  // nearly coplanar
      const Vec3 axis =
          Eigen::AngleAxisd(0.3 * u(rng), first->axis.unitOrthogonal()) * first->axis;
      const Vec3 lateral = (centre - centre.dot(first->axis) * first->axis).normalized();
      return {first->centre + (first->r1 + r1) * (1.0 + 0.2 * u(rng)) * lateral, axis, r1};
    }
    case 3:  // a point
      return {centre, random_axis(), 0.0};
    default:
      return {centre, random_axis(), r1};
  }
}

TEST(NarrowPhaseDiskDisk, MatchesBruteForceRandom) {
  // each disk's grid against the other disk's exact distance: the minimum over both is at
  // or above the true distance and at most a grid resolution above it
  std::mt19937_64 rng(12345);
  std::vector<Vec3> grid;
  for (int trial = 0; trial < 200; ++trial) {
    const int family = trial % 4;
    const CoreDisk a = random_disk(rng, family, nullptr);
    const CoreDisk b = random_disk(rng, family, &a);
    const ClosestPoints c = disk_disk_closest(a, b);
    expect_valid(c, a, b);
    double brute = 1e300;
    const double res_a = polar_grid(a, 40, 240, grid);
    for (const Vec3& p : grid) brute = std::min(brute, distance_to_disk(p, b));
    const double res_b = polar_grid(b, 40, 240, grid);
    for (const Vec3& p : grid) brute = std::min(brute, distance_to_disk(p, a));
    EXPECT_LE(c.distance, brute + 1e-12) << "trial " << trial;
    EXPECT_GE(c.distance, brute - std::max(res_a, res_b) - 1e-12) << "trial " << trial;
    // each point is the other's nearest: the pair is converged, not only its distance
    if (c.distance > 1e-6) {
      EXPECT_LT((nearest_on_disk(c.on_a, b) - c.on_b).norm(), 1e-9) << "trial " << trial;
      EXPECT_LT((nearest_on_disk(c.on_b, a) - c.on_a).norm(), 1e-9) << "trial " << trial;
    }
  }
}

// The search along a's rim from a start (the pair's closest direction at the last step) finds
// the closest points the search without one finds: the same distance to round-off, the same
// points to its tolerance (~1e-10 m), and each point the other's nearest. Starts at the
// closest direction, turned off it by 1e-4 to 1 rad, reversed, and anywhere: one that leads
// to a rim minimum that is not the closest (two floes' rims have up to two) must be caught
// by the proof, as a start far off must fall back to the full search
TEST(NarrowPhaseDiskDisk, AStartAnywhereGivesTheSameClosestPoints) {
  std::mt19937_64 rng(2412);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int family = trial % 3;  // not the point of family 3: it has no rim to search
    const CoreDisk a = random_disk(rng, family, nullptr);
    const CoreDisk b = random_disk(rng, family, &a);
    const ClosestPoints cold = disk_disk_closest(a, b);
    if (!(cold.distance > 1e-6)) continue;
    const Vec3 n = (cold.on_b - cold.on_a) / cold.distance;
    std::vector<Vec3> starts = {n, -n};
    for (double angle : {1e-4, 1e-3, 1e-2, 0.1, 0.3, 1.0}) {
      const Vec3 about = n.cross(Vec3(u(rng), u(rng), u(rng))).normalized();
      starts.push_back(Eigen::AngleAxisd(angle, about) * n);
    }
    for (int k = 0; k < 4; ++k) starts.push_back(Vec3(u(rng), u(rng), u(rng)).normalized());
    for (const Vec3& start : starts) {
      const ClosestPoints c = disk_disk_closest(a, b, &start);
      expect_valid(c, a, b);
      EXPECT_NEAR(c.distance, cold.distance, 1e-13 * (1.0 + cold.distance)) << "trial " << trial;
      EXPECT_LT((c.on_a - cold.on_a).norm(), 1e-8) << "trial " << trial;
      EXPECT_LT((c.on_b - cold.on_b).norm(), 1e-8) << "trial " << trial;
      EXPECT_LT((nearest_on_disk(c.on_a, b) - c.on_b).norm(), 1e-9) << "trial " << trial;
      EXPECT_LT((nearest_on_disk(c.on_b, a) - c.on_a).norm(), 1e-9) << "trial " << trial;
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
}

TEST(NarrowPhaseDiskDisk, MatchesGridAgainstGrid) {
  std::mt19937_64 rng(777);
  for (int trial = 0; trial < 12; ++trial) {
    const CoreDisk a = random_disk(rng, 0, nullptr);
    const CoreDisk b = random_disk(rng, trial % 3, &a);
    std::vector<Vec3> ga, gb;
    const double res_a = polar_grid(a, 16, 64, ga), res_b = polar_grid(b, 16, 64, gb);
    double brute2 = 1e300;
    for (const Vec3& p : ga)
      for (const Vec3& q : gb) brute2 = std::min(brute2, (p - q).squaredNorm());
    const double brute = std::sqrt(brute2);
    const double d = disk_disk_closest(a, b).distance;
    EXPECT_LE(d, brute + 1e-12) << "trial " << trial;
    EXPECT_GE(d, brute - res_a - res_b) << "trial " << trial;
  }
}

// ---- disk_plane_closest ----

TEST(NarrowPhaseDiskPlane, ExtremePoint) {
  const CoreDisk flat = disk({9.0, 1.0, 0.0}, {0, 0, 1}, 0.4);
  const ClosestPoints c = disk_plane_closest(flat, 10.0);
  expect_vec_near(c.on_a, {9.4, 1.0, 0.0}, 1e-15);
  EXPECT_NEAR(c.distance, 0.6, 1e-15);
  const CoreDisk against = disk({9.9, 1.0, 0.0}, {-1, 0, 0}, 0.4);
  const ClosestPoints w = disk_plane_closest(against, 10.0);
  expect_vec_near(w.on_a, against.centre, 1e-15);
  EXPECT_NEAR(w.distance, 0.1, 1e-15);
  // tilted by t about y: the extreme point is r1 cos(t) ahead of the centre
  const CoreDisk tilted = disk({9.0, 1.0, 0.0}, tilted_z(0.3, {0, 1, 0}), 0.4);
  EXPECT_NEAR(disk_plane_closest(tilted, 10.0).distance, 1.0 - 0.4 * std::cos(0.3), 1e-15);
  // past the plane the distance is negative
  EXPECT_NEAR(disk_plane_closest(flat, 9.2).distance, -0.2, 1e-12);
}

// ---- floe_floe_contact ----

TEST(NarrowPhaseFloeFloe, ApartHasNoContact) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({0, 0, 0.2}, {0, 0, 1}, 0.4);
  EXPECT_FALSE(floe_floe_contact(a, 0.08, b, 0.08, parallel_cos).touching);
  // tilted by 6 degrees: the tilt brings a's rim 0.4 sin(6 deg) = 0.042 closer, not enough
  const CoreDisk c = disk({0, 0, 0.21}, tilted_z(6.0 * pi / 180, {0, 1, 0}), 0.4);
  const ContactGeometry g = floe_floe_contact(a, 0.08, c, 0.08, parallel_cos);
  EXPECT_FALSE(g.touching);
  EXPECT_GT(g.share, 0.0);
  EXPECT_GE(g.distance, 0.16);
}

TEST(NarrowPhaseFloeFloe, CoplanarEdgeToEdgeIsOnePoint) {
  const double r2 = 0.0835;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4167);
  const CoreDisk b = disk({0.9, 0, 0}, {0, 0, 1}, 0.4167);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  ASSERT_TRUE(g.touching);
  // side by side: the lateral offset is past the faces' reach
  EXPECT_EQ(g.share, 1.0);
  EXPECT_EQ(g.share_lambda, 1.0);
  EXPECT_FALSE(g.cores_intersect);
  const double s = 0.9 - 2 * 0.4167;
  EXPECT_NEAR(g.distance, s, 1e-12);
  EXPECT_NEAR(g.single.overlap, 2 * r2 - s, 1e-12);
  expect_vec_near(g.single.normal, {1, 0, 0}, 1e-12);
  expect_vec_near(g.single.point, {0.45, 0, 0}, 1e-9);
  expect_vec_near(g.normal, {1, 0, 0}, 1e-12);
}

TEST(NarrowPhaseFloeFloe, FlatStackIsTheFaceManifold) {
  const double r2 = 0.0835, gap = 0.16;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4167);
  for (const Vec3& b_axis : {Vec3(0, 0, 1), Vec3(0, 0, -1)}) {
    const CoreDisk b = disk({0.1, 0.05, gap}, b_axis, 0.4167);
    const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
    ASSERT_TRUE(g.touching);
    EXPECT_EQ(g.share, 0.0);
    expect_vec_near(g.normal, {0, 0, 1}, 1e-15);
    // b is on a's +z side; a on b's -axis side (its +axis side when b is flipped)
    EXPECT_EQ(g.side_a, 1.0);
    EXPECT_EQ(g.side_b, -b_axis.z());
  }
}

TEST(NarrowPhaseFloeFloe, LateralOffsetHandsOverToTheSinglePoint) {
  // s_lambda goes smoothly from 0 at 3/4 of r1a + r1b to 1 at r1a + r1b, and rate_lambda is
  // its derivative by rho^2 (checked by central differences)
  const double r2 = 0.0835, r1 = 0.4167, z = 0.15;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, r1);
  auto at = [&](double rho) {
    return floe_floe_contact(a, r2, disk({rho * 0.6, rho * 0.8, z}, {0, 0, 1}, r1), r2, parallel_cos);
  };
  EXPECT_EQ(at(0.74 * 2 * r1).share, 0.0);
  EXPECT_NEAR(at(0.875 * 2 * r1).share, 0.5, 1e-12);
  EXPECT_EQ(at(1.01 * 2 * r1).share, 1.0);
  for (const double f : {0.8, 0.875, 0.95}) {
    const double rho = f * 2 * r1, h = 1e-6;
    const ContactGeometry g = at(rho);
    ASSERT_TRUE(g.touching);
    EXPECT_GT(g.share, 0.0);
    EXPECT_LT(g.share, 1.0);
    EXPECT_LE(g.single.overlap, 2 * r2 - z + 1e-12);
    const double numeric = (at(rho + h).share - at(rho - h).share) / (2 * h) / (2 * rho);
    EXPECT_NEAR(g.rate_lambda, numeric, 1e-6 * numeric);
    // parallel floes: rho^2 grows with b's offset across the axis only
    expect_vec_near(g.rho2_by_centre_b, 2.0 * Vec3(rho * 0.6, rho * 0.8, 0), 1e-12);
  }
}

TEST(NarrowPhaseFloeFloe, TurnHandsOverToTheSinglePoint) {
  // 0.99 = cos(8.1 deg): face manifold alone below 4.05 deg, the single point alone above 8.1
  const double r2 = 0.0835, r1 = 0.4167;
  const double face = std::acos(parallel_cos);
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, r1);
  auto at = [&](double theta) {
    return floe_floe_contact(a, r2, disk({0.05, 0.02, 0.15}, tilted_z(theta, {0.3, 1, 0}), r1), r2, parallel_cos);
  };
  EXPECT_EQ(at(0.49 * face).share, 0.0);
  EXPECT_EQ(at(1.01 * face).share, 1.0);
  for (const double f : {0.6, 0.75, 0.9}) {
    const double theta = f * face, h = 1e-7;
    const ContactGeometry g = at(theta);
    ASSERT_TRUE(g.touching);
    EXPECT_GT(g.share_theta, 0.0);
    EXPECT_LT(g.share_theta, 1.0);
    const double numeric = (at(theta + h).share_theta - at(theta - h).share_theta) / (2 * h);
    EXPECT_NEAR(g.rate_theta, numeric, 1e-6 * numeric);
    // b is a turned by theta about the tilt's axis: turning a the same way lowers theta
    expect_vec_near(g.theta_axis, Vec3(0.3, 1, 0).normalized(), 1e-12);
  }
}

TEST(NarrowPhaseFloeFloe, StackedWithoutFaceOverlapIsOnePoint) {
  const double r2 = 0.0835;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({0.85, 0, 0.1}, {0, 0, 1}, 0.4);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  ASSERT_TRUE(g.touching);
  EXPECT_EQ(g.share, 1.0);
  EXPECT_NEAR(g.distance, std::hypot(0.05, 0.1), 1e-12);
  expect_vec_near(g.single.normal, Vec3(0.05, 0, 0.1).normalized(), 1e-9);
}

TEST(NarrowPhaseFloeFloe, NoFacePointPressesPastThePressingDistance) {
  // pressing_distance bounds the core disks' distance of every pair with a face point that
  // presses in the manifold's own terms (within reach of the other face's plane or past it,
  // within the window of half of r2 beyond the other core's rim), and nearly reaches it. Pairs
  // within the face angle (capped at asin(r2 / r1), as scenes have it), b's rim over a's window
  // band at heights about reach: the deepest such point's distance is below the bound, and the
  // largest distance seen is within 2% of it
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const FaceQuadrature& q = face_quadrature();
  const double r1 = 0.4165, r2 = 0.0835, reach = 2.0 * r2, window = 0.5 * r2;
  const double face_angle = std::min(8.0 * std::numbers::pi / 180.0, std::asin(r2 / r1));
  const double bound = pressing_distance(r2, r2);
  int pressing = 0;
  double largest = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const CoreDisk a{Vec3::Zero(), Vec3::UnitZ(), r1};
    const double tilt = face_angle * u(rng);
    const Vec3 axis = Eigen::AngleAxisd(tilt, Vec3(std::cos(7.0 * u(rng)), std::sin(7.0 * u(rng)), 0.0)) * Vec3::UnitZ();
    // b's centre laterally past a's rim, so that its nearest points lie in the band
    const double along = 2.0 * r1 + window * (2.0 * u(rng) - 1.0), height = reach * (0.8 + 0.5 * u(rng));
    const CoreDisk b{Vec3(along, 0.0, height), axis, r1};
    Vec3 e1 = b.axis.unitOrthogonal(), e2 = b.axis.cross(e1);
    bool presses = false;
    for (int i = 0; i < FaceQuadrature::count && !presses; ++i) {
      const Vec3 p = b.centre + r1 * (q.x[i] * e1 + q.y[i] * e2);
      const double rho = std::hypot(p.x(), p.y());
      presses = p.z() < reach && rho < r1 + window;
    }
    if (!presses) continue;
    ++pressing;
    const double d = disk_disk_closest(a, b).distance;
    EXPECT_LT(d, bound) << trial;
    largest = std::max(largest, d);
  }
  EXPECT_GT(pressing, 1000);
  EXPECT_GT(largest, 0.98 * bound);
}

TEST(NarrowPhaseFloeFloe, RandomPairsAreConsistent) {
  // every pair the narrow phase passes over is out of reach: its single point, and every face
  // point of either floe (brute force)
  const FaceQuadrature& q = face_quadrature();
  std::mt19937_64 rng(99);
  int faces = 0, singles = 0, apart = 0, near_parallel_apart = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const CoreDisk a = random_disk(rng, 0, nullptr);
    const CoreDisk b = random_disk(rng, trial % 4, &a);
    const double r2a = 0.05, r2b = 0.1, reach = r2a + r2b;
    const ContactGeometry g = floe_floe_contact(a, r2a, b, r2b, parallel_cos);
    ASSERT_GE(g.share, 0.0);
    ASSERT_LE(g.share, 1.0);
    ASSERT_TRUE(g.normal.allFinite());
    EXPECT_NEAR(g.normal.norm(), 1.0, 1e-12);
    EXPECT_GE(g.normal.dot(b.centre - a.centre), -1e-12) << trial;
    if (g.share > 0.0) {
      ASSERT_TRUE(g.single.point.allFinite() && std::isfinite(g.single.overlap)) << trial;
      EXPECT_NEAR(g.single.overlap, reach - g.distance, 1e-15);
      EXPECT_GE(g.single.normal.dot(b.centre - a.centre), -1e-12) << trial;
    }
    if (g.touching) {
      (g.share < 1.0 ? faces : singles)++;
      continue;
    }
    ++apart;
    if (g.share > 0.0) {
      EXPECT_GE(g.distance, reach);
    }
    auto frame = [](const CoreDisk& d, Vec3& e1, Vec3& e2) {
      e1 = d.axis.unitOrthogonal();
      e2 = d.axis.cross(e1);
    };
    Vec3 a1, a2, b1, b2;
    frame(a, a1, a2);
    frame(b, b1, b2);
    if (g.share < 1.0) {
      for (int i = 0; i < FaceQuadrature::count; ++i) {
        EXPECT_GE(distance_to_disk(a.centre + a.r1 * (q.x[i] * a1 + q.y[i] * a2), b), reach) << trial;
        EXPECT_GE(distance_to_disk(b.centre + b.r1 * (q.x[i] * b1 + q.y[i] * b2), a), reach) << trial;
      }
    }
    // whatever the share, no face point of a pair near enough to parallel for the manifold
    // would press in the manifold's own terms: within reach of the other face's plane (or past
    // it) and within its window, half of r2 past its rim (core/face_contact.hpp). This covers
    // the pairs the narrow phase finds apart before it works out their share
    if (std::abs(a.axis.dot(b.axis)) <= parallel_cos) continue;
    ++near_parallel_apart;
    const double window = 0.5 * std::max(r2a, r2b);
    auto presses = [&](const Vec3& p, const CoreDisk& under, double side) {
      const Vec3 v = p - under.centre;
      const double h = side * v.dot(under.axis);
      const double rho = (v - v.dot(under.axis) * under.axis).norm();
      return h < reach && rho < under.r1 + window;
    };
    const double side_a = std::copysign(1.0, (a.centre - b.centre).dot(b.axis));
    const double side_b = std::copysign(1.0, (b.centre - a.centre).dot(a.axis));
    for (int i = 0; i < FaceQuadrature::count; ++i) {
      EXPECT_FALSE(presses(a.centre + a.r1 * (q.x[i] * a1 + q.y[i] * a2), b, side_a)) << trial;
      EXPECT_FALSE(presses(b.centre + b.r1 * (q.x[i] * b1 + q.y[i] * b2), a, side_b)) << trial;
    }
  }
  EXPECT_GT(faces, 50);
  EXPECT_GT(singles, 50);
  EXPECT_GT(apart, 50);
  EXPECT_GT(near_parallel_apart, 50);
}

// The direction a pair remembers from the last step (or any unit direction at all) may prove
// it out of reach early; it must never change what the narrow phase says of a touching pair,
// nor call a touching pair apart. Pairs near contact, moved a little as in a step, then asked
// with last call's closest direction, with that direction turned by up to 0.2 rad (a poorer
// bound, still a bound), and with none.
// Spheres (r1 = 0) take a shortcut without axes: for every pair that touches it must give what
// the general narrow phase gives, to the bit, whatever the (irrelevant) axes; and the same
// pairs touch. Centres far from the origin and within 1.3 reach, a third of them overlapping.
TEST(NarrowPhaseFloeFloe, SphereShortcutIsTheGeneralContactToTheBit) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r2 = 0.0835, reach = 2.0 * r2;
  int touching = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec3 ca(300.0 + 50.0 * u(rng), 4.0 + 4.0 * u(rng), 0.2 * u(rng));
    Vec3 dir(u(rng), u(rng), trial % 2 ? 0.0 : u(rng));
    dir.normalize();
    const Vec3 cb = ca + (0.65 + 0.65 * u(rng)) * reach * dir;
    const Vec3 axis_a = Vec3(u(rng), u(rng), u(rng)).normalized(), axis_b = Vec3(u(rng), u(rng), u(rng)).normalized();
    const ContactGeometry general = floe_floe_contact({ca, axis_a, 0.0}, r2, {cb, axis_b, 0.0}, r2, 2.0);
    const ContactGeometry sphere = sphere_sphere_contact(ca, cb, r2, r2);
    ASSERT_EQ(sphere.touching, general.touching) << trial;
    if (!general.touching) continue;
    ++touching;
    ASSERT_EQ(sphere.share, general.share) << trial;
    ASSERT_EQ(sphere.distance, general.distance) << trial;
    ASSERT_EQ(sphere.single.point, general.single.point) << trial;
    ASSERT_EQ(sphere.single.normal, general.single.normal) << trial;
    ASSERT_EQ(sphere.single.overlap, general.single.overlap) << trial;
    ASSERT_EQ(sphere.normal, general.normal) << trial;
    ASSERT_EQ(sphere.cores_intersect, general.cores_intersect) << trial;
    ASSERT_EQ(sphere.share_theta, general.share_theta) << trial;
    ASSERT_EQ(sphere.share_lambda, general.share_lambda) << trial;
    ASSERT_EQ(sphere.rate_theta, general.rate_theta) << trial;
    ASSERT_EQ(sphere.rate_lambda, general.rate_lambda) << trial;
  }
  EXPECT_GT(touching, 5000);
}

TEST(NarrowPhaseFloeFloe, RememberedSeparationChangesNoTouchingPair) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r2 = 0.0835;
  int touching = 0, bounded_apart = 0, turned_bounded_apart = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const CoreDisk a = random_disk(rng, 0, nullptr);
    const CoreDisk b = random_disk(rng, trial % 4, &a);
    Vec3 separation = Vec3::Zero();
    floe_floe_contact(a, r2, b, r2, parallel_cos, &separation);
    // a step later: b moved by up to 3 mm and turned by up to 3 mrad
    CoreDisk b2 = b;
    b2.centre += 0.003 * Vec3(u(rng), u(rng), u(rng));
    b2.axis = (Eigen::AngleAxisd(0.003 * u(rng), Vec3(u(rng), u(rng), 1.0).normalized()) * b.axis).normalized();
    const ContactGeometry cold = floe_floe_contact(a, r2, b2, r2, parallel_cos);
    Vec3 turned = (Eigen::AngleAxisd(0.2 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()) * separation).normalized();
    if (separation.squaredNorm() == 0.0) turned.setZero();
    for (Vec3* given : {&separation, &turned}) {
      const bool remembered = given == &separation;
      const ContactGeometry g = floe_floe_contact(a, r2, b2, r2, parallel_cos, given);
      ASSERT_EQ(g.touching, cold.touching) << "trial " << trial << (remembered ? " (remembered)" : " (turned)");
      if (!cold.touching) {
        if (g.distance != cold.distance) ++(remembered ? bounded_apart : turned_bounded_apart);
        continue;
      }
      if (remembered) ++touching;
      EXPECT_EQ(g.distance, cold.distance) << trial;
      EXPECT_EQ(g.share, cold.share) << trial;
      EXPECT_EQ(g.normal, cold.normal) << trial;
      EXPECT_EQ(g.single.point, cold.single.point) << trial;
      EXPECT_EQ(g.single.normal, cold.single.normal) << trial;
      EXPECT_EQ(g.single.overlap, cold.single.overlap) << trial;
    }
  }
  // the cases the test is about: touching pairs, and near misses the direction bounded apart
  // without their closest points (10137, 148 and 135 of them)
  EXPECT_GT(touching, 5000);
  EXPECT_GT(bounded_apart, 100);
  EXPECT_GT(turned_bounded_apart, 50);
}

// ---- floe_barrier_contact ----

TEST(NarrowPhaseBarrier, SinglePoint) {
  const double r2 = 0.0835, wall = 10.05;
  const CoreDisk a = disk({9.6, 1.0, 0.0}, {0, 0, 1}, 0.4167);
  const ContactGeometry g = floe_barrier_contact(a, r2, wall, parallel_cos);
  ASSERT_TRUE(g.touching);
  EXPECT_EQ(g.share, 1.0);
  const double x_max = 9.6 + 0.4167, overlap = r2 - (wall - x_max);
  EXPECT_NEAR(g.distance, wall - x_max, 1e-12);
  EXPECT_NEAR(g.single.overlap, overlap, 1e-12);
  expect_vec_near(g.single.normal, {1, 0, 0}, 0.0);
  // midway between the floe's surface and the wall
  expect_vec_near(g.single.point, {0.5 * (x_max + r2 + wall), 1.0, 0.0}, 1e-12);
  EXPECT_FALSE(floe_barrier_contact(a, r2, 10.2, parallel_cos).touching);
}

TEST(NarrowPhaseBarrier, FlatAgainstWallIsTheFaceManifold) {
  const double r2 = 0.0835;
  for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(-1, 0, 0)}) {
    const CoreDisk a = disk({9.95, 1.0, 0.2}, axis, 0.4167);
    const ContactGeometry g = floe_barrier_contact(a, r2, 10.0, parallel_cos);
    EXPECT_TRUE(g.touching);
    EXPECT_EQ(g.share, 0.0);
    EXPECT_FALSE(floe_barrier_contact(a, r2, 10.04, parallel_cos).touching);
  }
  // tilted by 6 degrees: handing over, at the rate of its share
  const double face = std::acos(parallel_cos), h = 1e-7;
  auto at = [&](double theta) {
    return floe_barrier_contact(disk({9.95, 1.0, 0.2}, Eigen::AngleAxisd(theta, Vec3::UnitY()) * Vec3::UnitX(), 0.4167),
                                r2, 10.0, parallel_cos);
  };
  const ContactGeometry g = at(0.75 * face);
  ASSERT_TRUE(g.touching);
  EXPECT_GT(g.share, 0.0);
  EXPECT_LT(g.share, 1.0);
  EXPECT_NEAR(g.rate_theta, (at(0.75 * face + h).share - at(0.75 * face - h).share) / (2 * h), 1e-6 * g.rate_theta);
}

TEST(NarrowPhaseBarrier, CoreThroughWallIsFlagged) {
  const CoreDisk a = disk({10.1, 0, 0}, {0, 0, 1}, 0.4);
  const ContactGeometry g = floe_barrier_contact(a, 0.08, 10.0, parallel_cos);
  EXPECT_TRUE(g.cores_intersect);
  ASSERT_TRUE(g.touching);
  EXPECT_TRUE(g.single.point.allFinite());
  const CoreDisk sphere = disk({9.95, 0, 0}, {1, 0, 0}, 0.0);
  const ContactGeometry s = floe_barrier_contact(sphere, 0.08, 10.0, parallel_cos);
  ASSERT_TRUE(s.touching);
  EXPECT_EQ(s.share, 1.0);
  EXPECT_NEAR(s.single.overlap, 0.03, 1e-12);
}

}  // namespace
}  // namespace pancake
