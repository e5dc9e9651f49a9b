// The face manifold: the contact of two nearly parallel floes (one resting on another) or of a
// floe flat against the barrier, as springs at fixed points of a core disk.
//
// The upper floe's points (fixed in its body frame) press on the lower floe's face: point i's
// overlap is delta_i = r2a + r2b - h_i, h_i its height over the lower face's plane (signed:
// a point pushed past the face is pressed harder, not let through), and it counts by a window
// chi_i that is 1 over the lower core disk and falls smoothly to 0 half of r2 beyond its rim
// (how far the rounded rim holds a face pressed by a floe's weight). The energy is
//   U_face = (k/2) sum_i w_i chi_i max(0, delta_i)^2 / sum_i w_i chi_i,
// so a flat stack has the stiffness k of one contact however far the faces overlap. delta_i
// and chi_i are functions of p_i's place in the lower floe's frame, so the forces (k w chi
// delta / sum along the lower face's normal, and the window's pull where chi is partial), on
// the upper floe at p_i and against it on the lower at the same point, are exactly minus the
// gradient of U_face: the manifold conserves energy however the pressed region changes, a
// floe resting on a tilted floe feels its slope, and one on a level floe feels none. Where the
// faces stand near vertical, the two floes' points hand over smoothly, with the couple that
// the hand-over's energy change calls for (ContactStage::evaluate_contact); at the barrier
// the floe's points press on the wall's plane.
//
// The weights give a disk its area, centroid and second moment of area, so a pressure linear
// over the face has the right force and moment.
#pragma once

#include <array>

#include "core/narrow_phase.hpp"
#include "core/vec.hpp"

namespace pancake {

// points of the unit disk (body frame, z = 0) and their weights (summing to 1): 8 on the ring
// of radius 1/2 carrying 2/3, 16 on the rim carrying 1/3, so that sum w r^2 = 1/2 as for the
// disk. The rim's 16 points leave a floe tilted by the face angle's half (4 degrees) at most
// r1 (1 - cos(pi/16)) sin(4 deg) = 1.3e-3 r1 lower between two of them.
struct FaceQuadrature {
  static constexpr int inner = 8, rim = 16, count = inner + rim;
  std::array<double, count> x{}, y{}, weight{};
};
const FaceQuadrature& face_quadrature();

// contact-history bits (ContactRecord::touching): face points of a, then of b, then the single
// point
inline constexpr int face_bit_b = FaceQuadrature::count;
inline constexpr int single_point_bit = 2 * FaceQuadrature::count;

// The manifold of one contact as the forces stage applies it: the springs of each side (pressed
// through the contact law, each with its dashpot), the window's pulls, and its energy. All the
// springs of a side push along one normal (the lower face's), so the forces stage sums a side's
// point forces as scalars and their moments as one vector, and crosses them with the normal
// once.
struct FaceManifold {
  static constexpr int most = FaceQuadrature::count;
  struct Side {
    Vec3 normal = Vec3::UnitZ();  // unit, from a toward b
    int count = 0;                // springs: the first `count` of each array are set
    std::array<double, most> x, y, z;  // m, where each acts (on a, and against it on b)
    std::array<double, most> overlap;  // m, > 0
    std::array<double, most> weight;   // its share of k and of the dashpot, the face's weight included
    std::array<int, most> bit;         // its contact-history bit
  };
  struct Pull {
    Vec3 at;          // m, where it acts
    Vec3 force_on_b;  // N (a gets minus it)
  };
  int sides = 0;  // the first `sides` are set
  std::array<Side, 2> side;
  int pulls = 0;
  std::array<Pull, 2 * FaceQuadrature::count> pull;
  double energy = 0.0;  // J, U_face at full weight
  // N m, the couples of the hand-over between the floes' points, as ContactStage sums
  // torques: a gets minus couple_a, b gets couple_b
  Vec3 couple_a = Vec3::Zero(), couple_b = Vec3::Zero();
  bool cores_intersect = false;  // a point past the other's face, over it
};

// Floes a and b (centres, body-to-world rotations; b's centre across the seam already), the
// narrow phase's sides and signs in g, stiffness k_n; face_weight: the manifold's share 1 - s,
// by which the springs, pulls and couples are scaled (the energy is not).
FaceManifold floe_face_manifold(const Vec3& ca, const Eigen::Matrix3d& ra, const Vec3& cb,
                                const Eigen::Matrix3d& rb, double r1, double r2,
                                const ContactGeometry& g, double k_n, double face_weight);

// Floe a's points against the barrier plane x = plane_x.
FaceManifold barrier_face_manifold(const Vec3& ca, const Eigen::Matrix3d& ra, double r1, double r2,
                                   double plane_x, double k_n, double face_weight);

}  // namespace pancake
