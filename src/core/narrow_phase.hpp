// Narrow phase: closest points between core disks, and the contact points a touching pair gets.
//
// A floe is its core disk (centre c, unit axis a, radius r1) dilated by a sphere of radius r2.
// Two floes touch when the distance s between their core disks is below r2a + r2b; the
// overlap is delta = r2a + r2b - s. Nearly parallel faces (a floe resting on another) have no
// unique closest pair; they get a small manifold of points spread over the overlap of the two
// faces so that the stacked floe neither rocks nor creeps (see floe_floe_contact).
#pragma once

#include <array>
#include <cstdint>

#include "core/vec.hpp"

namespace pancake {

struct CoreDisk {
  Vec3 centre;  // m
  Vec3 axis;    // unit normal of the flat faces
  double r1;    // m, radius of the flat core disk (0: a point, the sphere limit)
};

struct ClosestPoints {
  Vec3 on_a;        // closest point of disk a
  Vec3 on_b;        // closest point of disk b
  double distance;  // |on_b - on_a| (0 when the disks intersect)
};

// closest points between two filled disks, every configuration (rim-rim, rim-face,
// face-face, coplanar, perpendicular, coaxial, intersecting)
ClosestPoints disk_disk_closest(const CoreDisk& a, const CoreDisk& b);

// point of the filled disk d closest to p
Vec3 point_disk_closest(const Vec3& p, const CoreDisk& d);

// overlap of two circles in a plane, circle a centred at the origin and circle b at (d, 0):
// area, centroid (on the x axis by symmetry) and central second moments of area
struct CircleOverlap {
  double area = 0.0;        // m^2 (0: the circles do not overlap)
  double centroid_x = 0.0;  // m
  double i_along = 0.0;     // m^4, integral of (x - centroid_x)^2 over the region
  double i_across = 0.0;    // m^4, integral of y^2 over the region
};
CircleOverlap circle_overlap(double r_a, double r_b, double d);

// point of the filled disk with the largest x, and its distance to the plane x = plane_x
// (positive when the point is on the -x side of the plane)
ClosestPoints disk_plane_closest(const CoreDisk& a, double plane_x);

// one point of a contact; the force acts at `point` along `normal` on b and against it on a
struct ContactPoint {
  Vec3 point;      // m, world position where the force acts (middle of the overlap)
  Vec3 normal;     // unit, from a toward b (for the barrier: +x)
  double overlap;  // m, delta at this point (may be <= 0 for a manifold point that has lifted off)
  double weight;   // share of the pair's stiffness carried by this point; weights sum to 1
};

// a face manifold of four points, plus the single point while the two hand over
inline constexpr int max_contact_points = 5;

struct ContactGeometry {
  int count = 0;  // 0: not touching
  std::array<ContactPoint, max_contact_points> points{};
  bool cores_intersect = false;  // the core disks themselves interpenetrate: a numerical failure
  double distance = 0.0;         // distance between the core disks

  // While a manifold hands over to the single point, the contact's energy is the blend
  // (1 - s) U_manifold + s U_single with a share s(theta) that depends on the floe's turn
  // alone; the couple -(U_single - U_manifold) ds/d(turn) does the work of changing s, which
  // the points' forces do not. Set where the turn alone sets the share (blend_rate 0
  // otherwise): the couple on floe a is (U_single - U_manifold) blend_rate blend_axis, and b
  // gets minus it; the manifold is points[0 .. manifold_points) with their weights over
  // manifold_share = 1 - s, and the single point is the last.
  int manifold_points = 0;
  double manifold_share = 0.0;
  double blend_rate = 0.0;       // ds/dtheta, 1/rad
  Vec3 blend_axis = Vec3::Zero();  // unit; turning a about it by e lowers theta by e
};

// Contact between floes a and b (b's centre already shifted across the periodic seam).
// parallel_cos: |axis_a . axis_b| at or above which faces count as parallel and a manifold is
// built over the overlap of the two faces (projected on the mid plane): 4 points of weight 1/4
// with the overlap's area, centroid and second moments, normal along the mean axis, each
// with the overlap between the two core planes along that normal. Otherwise one point.
ContactGeometry floe_floe_contact(const CoreDisk& a, double r2a, const CoreDisk& b, double r2b,
                                  double parallel_cos);

// Contact between floe a and the barrier plane x = plane_x (normal +x toward the wall);
// a floe flat against the wall gets a manifold over its face.
ContactGeometry floe_barrier_contact(const CoreDisk& a, double r2a, double plane_x,
                                     double parallel_cos);

}  // namespace pancake
