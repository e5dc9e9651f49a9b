// Time integration: velocity Verlet (kick, drift, kick) for translation, and the rotation
// schemes of SPEC §4 for orientation and angular velocity.
//
// walton-braun: the paper's. Euler's equations in the body frame advanced by a
//   predictor-corrector in each half kick; the quaternion by the central difference
//   q(n+1) - q(n) = dt/2 * Q((q(n) + q(n+1))/2) w(n+1/2), solved exactly (a Cayley step, which
//   keeps |q| = 1).
// symmetric-split: a symplectic splitting. Torque kicks the world angular momentum; between
//   kicks the axisymmetric floe turns by its exact free motion (steady precession of the
//   symmetry axis about L at |L|/Ixx, plus spin about the axis at (1/Izz - 1/Ixx) L_z).
#pragma once

#include <cmath>

#include "core/scene.hpp"
#include "core/state.hpp"

namespace pancake {

struct MassModel {
  double mass = 0.0;               // kg, true mass (gravity acts on it)
  double translational_mass = 0.0; // kg, mass in the translational equations (with added mass)
  Vec3 inertia{0, 0, 0};           // kg m^2, principal, body frame (Ixx = Iyy)

  // the same moment about every axis (a sphere): then Euler's gyroscopic term vanishes, the
  // angular velocity needs no body frame and is constant between kicks, and every scheme
  // reduces to w += h T / I
  bool isotropic() const { return inertia.x() == inertia.z() && inertia.y() == inertia.z(); }
};

// v(n+1) and w(n+1) predicted from v(n+1/2) by half a kick h with the last forces (to second
// order), for the dashpots and the drag; a fixed floe's are zero. One floe at a time, so that
// the whole-array pass (World) and a contact asking for its two floes only give the same bits
struct VelocityPredictor {
  VelocityPredictor(const FloeArrays& floes, const MassModel& mass, double h)
      : fixed(floes.fixed.data()),
        velocity(floes.velocity.data()),
        angular_velocity(floes.angular_velocity.data()),
        force(floes.force.data()),
        torque(floes.torque.data()),
        orientation(floes.orientation.data()),
        inertia(mass.inertia),
        h(h),
        h_inv_m(h * (1.0 / mass.translational_mass)),
        h_inv_i(h / mass.inertia.z()),
        isotropic(mass.isotropic()) {}

  // (always inlined: called once per floe in the pass, where a call costs more than the body)
  [[gnu::always_inline]] void operator()(std::size_t i, Vec3& v, Vec3& w) const {
    if (fixed[i]) {
      v.setZero();
      w.setZero();
      return;
    }
    v = velocity[i] + h_inv_m * force[i];
    if (isotropic) {
      w = angular_velocity[i] + h_inv_i * torque[i];
      return;
    }
    const Quat& q = orientation[i];
    const Vec3 wb = q.conjugate() * angular_velocity[i];
    const Vec3 t = q.conjugate() * torque[i];
    const Vec3 alpha = (t - wb.cross(inertia.cwiseProduct(wb))).cwiseQuotient(inertia);
    w = angular_velocity[i] + h * (q * alpha);
  }

  // the arrays' addresses (Eigen's packet stores may alias anything: in a loop through
  // `floes` every iteration would load them again)
  const std::uint8_t* fixed;
  const Vec3 *velocity, *angular_velocity, *force, *torque;
  const Quat* orientation;
  Vec3 inertia;
  double h, h_inv_m, h_inv_i;
  bool isotropic;
};

// `predict` for each of the n floes it was made for, into v and w (resized); an axisymmetric
// floe's rotation two floes at a time, in the lanes of packed operations: the same bits as
// the predictor's call for each floe
void predict_velocities(const VelocityPredictor& predict, std::size_t n, std::vector<Vec3>& v, std::vector<Vec3>& w);

// v += h F / m and the rotational kick of the scheme; fixed floes stay still
void kick(FloeArrays& floes, const MassModel& mass, RotationScheme scheme, double h);

// kick(h) twice over the same forces, in one pass: a step's second half kick and the next
// step's first, with the same numbers as the two. For isotropic floes only (mass.isotropic()),
// whose kick is a pass over the arrays' numbers, bound by its stores: half of them are saved.
// Returns whether every velocity and angular velocity it computed is finite (false when one
// is not, or was not before a fixed floe's was put back to zero).
bool kick_twice(FloeArrays& floes, const MassModel& mass, double h);

// What a drift reports.
// bound: how far any floe moved (m), at most 1.75 (more than sqrt 3) times the largest |dt v|
// of any velocity component; +inf when a velocity is infinite (a NaN may go unseen: a pair
// with a NaN position is out of reach whatever the neighbour list does).
// positions_finite: every position it wrote is finite (false when one is not).
struct Drift {
  double bound = 0.0;
  bool positions_finite = true;
};
// x += dt v and the orientation advanced over dt with the half-step angular velocity
Drift drift(FloeArrays& floes, const MassModel& mass, RotationScheme scheme, double dt);

// 1/sqrt(n2), the factor that makes a quaternion of squared norm n2 a unit one. A turn of
// w dt from a unit quaternion gives n2 - 1 of about (w dt)²/8, a few 1e-7 in a pile, and there
// the series 1 - e/2 + 3e²/8 - 5e³/16 (e = n2 - 1) needs no square root or division; its next
// term, 35e⁴/128, is under a fiftieth of an ulp of 1 while |e| < 2^-14, so the factor is as
// close as 1.0 / std::sqrt(n2) (within an ulp, not to the bit). Further from unit, that is
// what it takes
inline double unit_quaternion_scale(double n2) {
  const double e = n2 - 1.0;
  if (std::abs(e) < 0x1p-14) return 1.0 + e * (-0.5 + e * (0.375 - 0.3125 * e));
  return 1.0 / std::sqrt(n2);
}

// rotation quaternion for a body-frame rotation vector, central-difference (Cayley) form
Quat cayley_step(const Vec3& body_rotation);

// exact torque-free motion of an axisymmetric body over dt: returns the new orientation;
// angular momentum L (world) is unchanged
Quat free_symmetric_rotation(const Quat& q, const Vec3& angular_momentum, const Vec3& inertia, double dt);

}  // namespace pancake
