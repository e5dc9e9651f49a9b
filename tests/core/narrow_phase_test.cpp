#include "core/narrow_phase.hpp"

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
  ASSERT_EQ(g.count, 1);
  EXPECT_TRUE(g.points[0].normal.allFinite());
  EXPECT_NEAR(g.points[0].normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(g.points[0].overlap, 0.16, 1e-12);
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
    ASSERT_GE(g.count, 1);
    double weights = 0.0;
    for (int i = 0; i < g.count; ++i) {
      EXPECT_TRUE(g.points[i].point.allFinite());
      EXPECT_NEAR(g.points[i].normal.norm(), 1.0, 1e-12);
      EXPECT_TRUE(std::isfinite(g.points[i].overlap));
      weights += g.points[i].weight;
    }
    EXPECT_NEAR(weights, 1.0, 1e-15);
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

// ---- circle_overlap against numerical integration ----

// columns of width dx across the lens, each exact in y
CircleOverlap integrate_lens(double ra, double rb, double d) {
  const double lo = std::max(-ra, d - rb), hi = std::min(ra, d + rb);
  const int n = 200000;
  const double dx = (hi - lo) / n;
  double area = 0.0, mx = 0.0, mxx = 0.0, myy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = lo + (i + 0.5) * dx;
    const double ya = std::sqrt(std::max(0.0, ra * ra - x * x));
    const double yb = std::sqrt(std::max(0.0, rb * rb - (x - d) * (x - d)));
    const double y = std::min(ya, yb);
    area += 2.0 * y * dx;
    mx += 2.0 * y * x * dx;
    mxx += 2.0 * y * x * x * dx;
    myy += 2.0 / 3.0 * y * y * y * dx;
  }
  const double cx = mx / area;
  return {area, cx, mxx - area * cx * cx, myy};
}

TEST(NarrowPhaseCircleOverlap, MatchesNumericalIntegration) {
  for (const auto& [ra, rb] : {std::pair{0.4, 0.3}, std::pair{0.3, 0.4}, std::pair{0.4, 0.4}}) {
    const double lo = std::abs(ra - rb), hi = ra + rb;
    for (int k = 0; k <= 20; ++k) {
      // denser near both ends, where the closed forms hand over to their series
      const double s = 0.5 - 0.5 * std::cos(pi * k / 20.0);
      const double d = lo + (hi - lo) * std::clamp(s, 1e-4, 1.0 - 1e-4);
      if (d <= 0.0) continue;
      const CircleOverlap o = circle_overlap(ra, rb, d);
      const CircleOverlap n = integrate_lens(ra, rb, d);
      const double size = std::sqrt(n.area);
      EXPECT_NEAR(o.area, n.area, 1e-7 * n.area) << ra << " " << rb << " " << d;
      EXPECT_NEAR(o.centroid_x, n.centroid_x, 1e-7 * size) << d;
      EXPECT_NEAR(o.i_along, n.i_along, 1e-6 * n.i_along + 1e-18) << d;
      EXPECT_NEAR(o.i_across, n.i_across, 1e-6 * n.i_across) << d;
    }
  }
}

TEST(NarrowPhaseCircleOverlap, LimitCases) {
  EXPECT_EQ(circle_overlap(0.4, 0.3, 0.7).area, 0.0);
  EXPECT_EQ(circle_overlap(0.4, 0.0, 0.1).area, 0.0);
  // the smaller circle inside: its own area and moments
  const CircleOverlap inside = circle_overlap(0.4, 0.2, 0.1);
  EXPECT_NEAR(inside.area, pi * 0.04, 1e-15);
  EXPECT_NEAR(inside.centroid_x, 0.1, 1e-15);
  EXPECT_NEAR(inside.i_along, pi * 0.0016 / 4, 1e-15);
  // the lens formula meets it continuously
  const CircleOverlap edge = circle_overlap(0.4, 0.2, 0.2 + 1e-12);
  EXPECT_NEAR(edge.area, inside.area, 1e-10);
  EXPECT_NEAR(edge.centroid_x, 0.2, 1e-10);
  EXPECT_NEAR(edge.i_across, inside.i_across, 1e-10);
  // equal circles one on the other: the full disk
  const CircleOverlap same = circle_overlap(0.4, 0.4, 0.0);
  EXPECT_NEAR(same.area, pi * 0.16, 1e-15);
  const CircleOverlap nearly = circle_overlap(0.4, 0.4, 1e-14);
  EXPECT_NEAR(nearly.area, same.area, 1e-12);
  EXPECT_NEAR(nearly.i_along, same.i_along, 1e-12);
  // a sliver: finite and tiny
  const CircleOverlap sliver = circle_overlap(0.4, 0.3, 0.7 - 1e-13);
  EXPECT_GT(sliver.area, 0.0);
  EXPECT_LT(sliver.area, 1e-15);
  EXPECT_TRUE(std::isfinite(sliver.centroid_x) && std::isfinite(sliver.i_along));
}

// ---- floe_floe_contact ----

double weight_sum(const ContactGeometry& g) {
  double w = 0.0;
  for (int i = 0; i < g.count; ++i) w += g.points[i].weight;
  return w;
}

TEST(NarrowPhaseFloeFloe, ApartHasNoContact) {
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({0, 0, 0.2}, {0, 0, 1}, 0.4);
  const ContactGeometry g = floe_floe_contact(a, 0.08, b, 0.08, parallel_cos);
  EXPECT_EQ(g.count, 0);
  EXPECT_NEAR(g.distance, 0.2, 1e-15);
}

TEST(NarrowPhaseFloeFloe, CoplanarEdgeToEdgeIsOnePoint) {
  const double r2 = 0.0835;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4167);
  const CoreDisk b = disk({0.9, 0, 0}, {0, 0, 1}, 0.4167);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  ASSERT_EQ(g.count, 1);
  EXPECT_FALSE(g.cores_intersect);
  const double s = 0.9 - 2 * 0.4167;
  EXPECT_NEAR(g.distance, s, 1e-12);
  EXPECT_NEAR(g.points[0].overlap, 2 * r2 - s, 1e-12);
  EXPECT_EQ(g.points[0].weight, 1.0);
  expect_vec_near(g.points[0].normal, {1, 0, 0}, 1e-12);
  expect_vec_near(g.points[0].point, {0.45, 0, 0}, 1e-9);
}

TEST(NarrowPhaseFloeFloe, FlatStackedManifold) {
  const double r2 = 0.0835, gap = 0.16;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4167);
  const CoreDisk b = disk({0.1, 0.05, gap}, {0, 0, 1}, 0.4167);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  ASSERT_EQ(g.count, 4);
  EXPECT_NEAR(weight_sum(g), 1.0, 1e-15);
  for (int i = 0; i < 4; ++i) {
    // equal to the single-point overlap: total stiffness sum(weight k) = k
    EXPECT_NEAR(g.points[i].overlap, 2 * r2 - gap, 1e-12);
    expect_vec_near(g.points[i].normal, {0, 0, 1}, 1e-12);
    EXPECT_NEAR(g.points[i].point.z(), 0.5 * gap, 1e-12);
  }
  // the faces overlap in a lens centred between the centres
  Vec3 centroid = Vec3::Zero();
  for (int i = 0; i < 4; ++i) centroid += g.points[i].weight * g.points[i].point;
  expect_vec_near(centroid, {0.05, 0.025, 0.5 * gap}, 1e-12);
  // antiparallel axes: the same contact
  const CoreDisk flipped = disk(b.centre, {0, 0, -1}, b.r1);
  const ContactGeometry f = floe_floe_contact(a, r2, flipped, r2, parallel_cos);
  ASSERT_EQ(f.count, 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(f.points[i].overlap, 2 * r2 - gap, 1e-12);
    expect_vec_near(f.points[i].normal, {0, 0, 1}, 1e-12);
  }
}

TEST(NarrowPhaseFloeFloe, PartialOverlapQuadratureHasLensMoments) {
  const double r2 = 0.08, ra = 0.4, rb = 0.3;
  const Vec3 offset(0.45, 0.25, 0.0);
  const CoreDisk a = disk({1, 2, 0}, {0, 0, 1}, ra);
  const CoreDisk b = disk(a.centre + offset + Vec3(0, 0, 0.15), {0, 0, 1}, rb);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  ASSERT_EQ(g.count, 4);
  // lens moments by integration, in the frame (e along the centre line, e_perp across)
  const double d = offset.norm();
  const CircleOverlap lens = integrate_lens(ra, rb, d);
  const Vec3 e = offset / d, e_perp = Vec3::UnitZ().cross(e);
  Vec3 centroid = Vec3::Zero();
  for (int i = 0; i < 4; ++i) centroid += g.points[i].weight * g.points[i].point;
  expect_vec_near(centroid, a.centre + lens.centroid_x * e + Vec3(0, 0, 0.075), 1e-8);
  double c_along = 0, c_across = 0, c_cross = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3 x = g.points[i].point - centroid;
    c_along += g.points[i].weight * x.dot(e) * x.dot(e);
    c_across += g.points[i].weight * x.dot(e_perp) * x.dot(e_perp);
    c_cross += g.points[i].weight * x.dot(e) * x.dot(e_perp);
    EXPECT_NEAR(x.z(), 0.0, 1e-12);
  }
  EXPECT_NEAR(c_along, lens.i_along / lens.area, 1e-7 * c_along);
  EXPECT_NEAR(c_across, lens.i_across / lens.area, 1e-7 * c_across);
  EXPECT_NEAR(c_cross, 0.0, 1e-12);
  // the points stay inside the lens
  for (int i = 0; i < 4; ++i) {
    const Vec3 p = g.points[i].point;
    EXPECT_LT((p - a.centre).head<2>().norm(), ra);
    EXPECT_LT((p - b.centre).head<2>().norm(), rb);
  }
}

TEST(NarrowPhaseFloeFloe, SmallFloeOnLargeGetsItsFace) {
  const double r2 = 0.08;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.5);
  const CoreDisk b = disk({0.1, -0.1, 0.15}, {0, 0, 1}, 0.2);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  ASSERT_EQ(g.count, 4);
  Vec3 centroid = Vec3::Zero();
  for (int i = 0; i < 4; ++i) centroid += g.points[i].weight * g.points[i].point;
  expect_vec_near(centroid, {0.1, -0.1, 0.075}, 1e-12);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR((g.points[i].point - centroid).norm(), 0.2 / std::numbers::sqrt2, 1e-12);
}

TEST(NarrowPhaseFloeFloe, TiltedStackedOverlapIsLinear) {
  const double r2 = 0.0835, tilt = 0.03;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4167);
  const CoreDisk b = disk({0.05, 0.02, 0.15}, tilted_z(tilt, {1, 0.3, 0}), 0.4167);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  ASSERT_EQ(g.count, 4);
  const Vec3 m = (a.axis + b.axis).normalized();
  double spread = 0.0;
  for (int i = 0; i < 4; ++i) {
    const ContactPoint& p = g.points[i];
    expect_vec_near(p.normal, m, 1e-12);
    // the point lies midway on the ray along m between the two planes, gap apart
    const double gap = 2 * r2 - p.overlap;
    const Vec3 on_a = p.point - (r2 - 0.5 * p.overlap) * m;
    EXPECT_NEAR((on_a - a.centre).dot(a.axis), 0.0, 1e-12);
    EXPECT_NEAR((on_a + gap * m - b.centre).dot(b.axis), 0.0, 1e-12);
    spread = std::max(spread, std::abs(p.overlap - g.points[0].overlap));
  }
  // the tilt is felt: the overlaps differ, linearly (opposite pairs share a mean)
  EXPECT_GT(spread, 1e-3);
  EXPECT_NEAR(g.points[0].overlap + g.points[1].overlap,
              g.points[2].overlap + g.points[3].overlap, 1e-12);
}

TEST(NarrowPhaseFloeFloe, VanishingTiltMeetsSinglePoint) {
  const double r2 = 0.0835;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4167);
  const CoreDisk b = disk({0.05, 0.02, 0.15}, tilted_z(1e-9, {1, 0, 0}), 0.4167);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  ASSERT_EQ(g.count, 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(g.points[i].overlap, 2 * r2 - g.distance, 1e-9);
}

TEST(NarrowPhaseFloeFloe, StackedWithoutFaceOverlapIsOnePoint) {
  const double r2 = 0.0835;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({0.85, 0, 0.1}, {0, 0, 1}, 0.4);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  ASSERT_EQ(g.count, 1);
  EXPECT_NEAR(g.distance, std::hypot(0.05, 0.1), 1e-12);
  expect_vec_near(g.points[0].normal, Vec3(0.05, 0, 0.1).normalized(), 1e-9);
}

TEST(NarrowPhaseFloeFloe, InterpenetratingStackIsFlagged) {
  const double r2 = 0.0835;
  const CoreDisk a = disk({0, 0, 0}, {0, 0, 1}, 0.4);
  const CoreDisk b = disk({0.2, 0, 0}, {0, 0, 1}, 0.4);
  const ContactGeometry g = floe_floe_contact(a, r2, b, r2, parallel_cos);
  EXPECT_TRUE(g.cores_intersect);
  ASSERT_EQ(g.count, 4);
  for (int i = 0; i < 4; ++i) {
    expect_vec_near(g.points[i].normal, {0, 0, 1}, 1e-15);
    EXPECT_NEAR(g.points[i].overlap, 2 * r2, 1e-15);
  }
}

TEST(NarrowPhaseFloeFloe, RandomPairsAreConsistent) {
  std::mt19937_64 rng(99);
  int manifolds = 0, singles = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const CoreDisk a = random_disk(rng, 0, nullptr);
    const CoreDisk b = random_disk(rng, trial % 4, &a);
    const double r2a = 0.05, r2b = 0.1;
    const ContactGeometry g = floe_floe_contact(a, r2a, b, r2b, parallel_cos);
    if (g.count == 0) {
      EXPECT_GE(g.distance, r2a + r2b);
      continue;
    }
    (g.count >= 4 ? manifolds : singles)++;
    // a single point carries the whole contact; a manifold the pressed share of the overlap
    if (g.count == 1) EXPECT_NEAR(weight_sum(g), 1.0, 1e-15);
    else EXPECT_LE(weight_sum(g), 1.0 + 1e-12);
    for (int i = 0; i < g.count; ++i) {
      const ContactPoint& p = g.points[i];
      ASSERT_TRUE(p.point.allFinite() && std::isfinite(p.overlap)) << trial;
      EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
      EXPECT_GE(p.normal.dot(b.centre - a.centre), -1e-12) << trial;
    }
    if (g.count == 1) {
      EXPECT_NEAR(g.points[0].overlap, r2a + r2b - g.distance, 1e-15);
    }
  }
  EXPECT_GT(manifolds, 50);
  EXPECT_GT(singles, 50);
}

// ---- floe_barrier_contact ----

TEST(NarrowPhaseBarrier, SinglePoint) {
  const double r2 = 0.0835, wall = 10.05;
  const CoreDisk a = disk({9.6, 1.0, 0.0}, {0, 0, 1}, 0.4167);
  const ContactGeometry g = floe_barrier_contact(a, r2, wall, parallel_cos);
  ASSERT_EQ(g.count, 1);
  const double x_max = 9.6 + 0.4167, overlap = r2 - (wall - x_max);
  EXPECT_NEAR(g.distance, wall - x_max, 1e-12);
  EXPECT_NEAR(g.points[0].overlap, overlap, 1e-12);
  expect_vec_near(g.points[0].normal, {1, 0, 0}, 0.0);
  // midway between the floe's surface and the wall
  expect_vec_near(g.points[0].point, {0.5 * (x_max + r2 + wall), 1.0, 0.0}, 1e-12);
  EXPECT_EQ(floe_barrier_contact(a, r2, 10.2, parallel_cos).count, 0);
}

TEST(NarrowPhaseBarrier, FlatAgainstWallManifold) {
  const double r2 = 0.0835, wall = 10.0;
  for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(-1, 0, 0)}) {
    const CoreDisk a = disk({9.95, 1.0, 0.2}, axis, 0.4167);
    const ContactGeometry g = floe_barrier_contact(a, r2, wall, parallel_cos);
    ASSERT_EQ(g.count, 4);
    EXPECT_NEAR(weight_sum(g), 1.0, 1e-15);
    Vec3 centroid = Vec3::Zero();
    double second = 0.0;
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(g.points[i].overlap, r2 - 0.05, 1e-12);
      EXPECT_NEAR(g.points[i].point.x(), 0.5 * (9.95 + r2 + wall), 1e-12);
      centroid += g.points[i].weight * g.points[i].point;
      second += g.points[i].weight * (g.points[i].point - Vec3(0, 1.0, 0.2)).tail<2>().squaredNorm();
    }
    EXPECT_NEAR(centroid.y(), 1.0, 1e-12);
    EXPECT_NEAR(centroid.z(), 0.2, 1e-12);
    // polar second moment of the disk over its area: r1^2 / 2
    EXPECT_NEAR(second, 0.4167 * 0.4167 / 2, 1e-12);
  }
}

TEST(NarrowPhaseBarrier, TiltedAgainstWallOverlapIsLinear) {
  const double r2 = 0.0835, wall = 10.0;
  const Vec3 axis = Eigen::AngleAxisd(0.05, Vec3::UnitY()) * Vec3::UnitX();
  const CoreDisk a = disk({9.95, 1.0, 0.2}, axis, 0.4167);
  const ContactGeometry g = floe_barrier_contact(a, r2, wall, parallel_cos);
  ASSERT_EQ(g.count, 4);
  double mean = 0.0;
  for (int i = 0; i < 4; ++i) {
    const ContactPoint& p = g.points[i];
    const Vec3 on_disk = p.point - (r2 - 0.5 * p.overlap) * Vec3::UnitX();
    EXPECT_NEAR((on_disk - a.centre).dot(a.axis), 0.0, 1e-12);
    EXPECT_NEAR(p.overlap, r2 - (wall - on_disk.x()), 1e-12);
    mean += p.weight * p.overlap;
  }
  EXPECT_NEAR(mean, r2 - 0.05, 1e-12);
  EXPECT_GT(std::abs(g.points[0].overlap - g.points[1].overlap), 1e-3);
}

TEST(NarrowPhaseBarrier, CoreThroughWallIsFlagged) {
  const CoreDisk a = disk({10.1, 0, 0}, {0, 0, 1}, 0.4);
  const ContactGeometry g = floe_barrier_contact(a, 0.08, 10.0, parallel_cos);
  EXPECT_TRUE(g.cores_intersect);
  ASSERT_EQ(g.count, 1);
  EXPECT_TRUE(g.points[0].point.allFinite());
  const CoreDisk sphere = disk({9.95, 0, 0}, {1, 0, 0}, 0.0);
  const ContactGeometry s = floe_barrier_contact(sphere, 0.08, 10.0, parallel_cos);
  ASSERT_EQ(s.count, 1);
  EXPECT_NEAR(s.points[0].overlap, 0.03, 1e-12);
}

}  // namespace
}  // namespace pancake
