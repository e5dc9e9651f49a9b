// Narrow phase: closest points between core disks, and how a touching pair is to be treated.
//
// A floe is its core disk (centre c, unit axis a, radius r1) dilated by a sphere of radius r2.
// Two floes touch when the distance s between their core disks is below r2a + r2b; the
// overlap is delta = r2a + r2b - s. Nearly parallel faces (a floe resting on another) have no
// unique closest pair; they get a face manifold (core/face_contact.hpp) so that the stacked floe
// neither rocks nor creeps, blended with the single point as they turn or slide apart.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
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
// face-face, coplanar, perpendicular, coaxial, intersecting). start, if given and not zero: a
// unit direction from a toward b near the closest one (the pair's at the last step), from
// which the search along a's rim begins. A point found from it is taken only when proven
// closest, as every other: the start changes the points only within the search's tolerance
// (~1e-10 m), and a start far off costs a few points of the rim, never a wrong answer
ClosestPoints disk_disk_closest(const CoreDisk& a, const CoreDisk& b, const Vec3* start = nullptr);

// point of the filled disk d closest to p
Vec3 point_disk_closest(const Vec3& p, const CoreDisk& d);

// point of the filled disk with the largest x, and its distance to the plane x = plane_x
// (positive when the point is on the -x side of the plane)
ClosestPoints disk_plane_closest(const CoreDisk& a, double plane_x);

// one point of a contact; the force acts at `point` along `normal` on b and against it on a
struct ContactPoint {
  Vec3 point;      // m, world position where the force acts (middle of the overlap)
  Vec3 normal;     // unit, from a toward b (for the barrier: +x)
  double overlap;  // m, delta at this point (<= 0: out of reach)
};

// What the narrow phase decides about a pair. Its contact energy is the blend
//   U = (1 - s) U_face + s U_single,
// U_single = k/2 delta^2 of the single closest-point contact, U_face the face manifold's
// (core/face_contact.hpp: springs at fixed points of both faces), and s the single point's
// share: 1 unless the axes are within the face angle and the faces overlap when projected on
// each other,
//   s = 1 - (1 - s_theta)(1 - s_lambda),
// s_theta rising smoothly from 0 to 1 as the angle theta between the axes goes from half the
// face angle to the face angle, s_lambda as the floes' lateral offset rho (their centres'
// distance across the axes) goes from 3/4 to 1 of r1a + r1b, where the projected faces stop
// overlapping (two floes side by side touch rim to rim: the single point). Every part of U is a
// function of the two poses, and the forces are its gradient, the share's included:
// -(U_single - U_face) grad s, a couple from s_theta and a force and couples from s_lambda.
struct ContactGeometry {
  bool touching = false;         // something may press: the forces stage evaluates the pair
  bool cores_intersect = false;  // the core disks themselves interpenetrate: a numerical failure
  double share = 1.0;            // s, of the single point (1: no face manifold)
  // the single closest-point contact, where share > 0 (its weight is the share)
  ContactPoint single{Vec3::Zero(), Vec3::UnitX(), 0.0};
  double distance = 0.0;  // between the core disks, where share > 0 (else 0); for a pair
                          // found apart without its closest points, a lower bound on it
  Vec3 normal = Vec3::UnitX();  // from a toward b: the single point's, or the mean axis
  // faces: b lies on the +axis side of a (side_a = +1) or the other (-1); a of b (side_b)
  double side_a = 1.0, side_b = 1.0;
  // sign of a . b, and the sign that turns a + sign_ab b toward b (the mean axis' orientation)
  double sign_ab = 1.0, side_m = 1.0;
  // the share's parts and their rates: ds_theta/dtheta (1/rad), and ds_lambda/d(rho^2) (1/m^2)
  // with the gradients of rho^2: d/d(centre of b) (a gets minus it) and d/d(turn of a), d/d(turn
  // of b); theta_axis: turning a about it by e lowers theta by e (b: raises)
  double share_theta = 1.0, share_lambda = 0.0;
  double rate_theta = 0.0, rate_lambda = 0.0;
  Vec3 theta_axis = Vec3::Zero();
  Vec3 rho2_by_centre_b = Vec3::Zero(), rho2_by_turn_a = Vec3::Zero(), rho2_by_turn_b = Vec3::Zero();
};

// Contact between floes a and b (b's centre already shifted across the periodic seam).
// parallel_cos: cos(face angle); at or above 2 (face angle 0) the pair is always one point.
// separation, if given: on entry a unit direction (a toward b) along which the disks' extents
// may prove the pair out of reach without its closest points (zero: none), typically the
// pair's closest direction at the last step; on return the closest direction, where the
// closest points were computed. A pair proven apart that way is not touching, as it would
// have been without: the direction changes what the call costs, never what it says about a
// touching pair.
// the core disks' distance past which no point of two floes with rim radii r2a and r2b
// presses: past reach (r2a + r2b) no single point, and past sqrt(reach^2 + w^2), w the face
// window (half of the larger r2), no face point. A face point presses where it lies within
// reach of the other face's plane, or past it (then by less than r1 sin(theta), as its own
// centre is on the near side: within r2 under the face angle's cap asin(r2 / r1)), and within
// w of the other core's rim; so it is nearer than that to the other core, and it is a point
// of its own core.
inline double pressing_distance(double r2a, double r2b) {
  const double reach = r2a + r2b, window = 0.5 * std::max(r2a, r2b);
  return std::sqrt(reach * reach + window * window);
}

// start, if given: disk_disk_closest's, for the closest points
ContactGeometry floe_floe_contact(const CoreDisk& a, double r2a, const CoreDisk& b, double r2b,
                                  double parallel_cos, Vec3* separation = nullptr, const Vec3* start = nullptr);

// the core disks' closest direction (a toward b) where floe_floe_contact found their closest
// points (what it returns in separation), else zero: the start of the pair's next search
inline Vec3 closest_direction(const ContactGeometry& g) {
  return g.share > 0.0 && !g.cores_intersect ? g.single.normal : Vec3::Zero();
}

// The same for spheres (floes with r1 = 0, pancake's sphere limit): the closest points are the
// centres, so neither axis is needed. For a pair that touches it returns what
// floe_floe_contact returns with r1 = 0, to the bit; apart pairs are not touching in both.
ContactGeometry sphere_sphere_contact(const Vec3& ca, const Vec3& cb, double r2a, double r2b);

// Contact between floe a and the barrier plane x = plane_x (normal +x toward the wall): the
// same blend, with s = s_theta of the angle between the floe's axis and the wall's normal
// (the wall has no edge to slide off).
ContactGeometry floe_barrier_contact(const CoreDisk& a, double r2a, double plane_x,
                                     double parallel_cos);

}  // namespace pancake
