// Contact law (paper eqs 1-2, SPEC §2): normal spring-dashpot that never pulls, incremental
// tangential spring capped at Coulomb's limit, and the restitution calibration.
#pragma once

#include <algorithm>
#include <cstdint>

#include "core/vec.hpp"

namespace pancake {

// Damping ratio zeta = c / (2 sqrt(k m)) whose collision, under F_n = max(0, k delta + c
// delta_dot), rebounds with restitution e. The textbook formula assumes the dashpot may pull
// at the end of contact; without tension the contact ends earlier (when the force reaches
// zero), so the map is computed from the exact one-degree-of-freedom solution and inverted.
double damping_ratio_for_restitution(double e);

// restitution of a no-tension spring-dashpot collision with damping ratio zeta
double restitution_for_damping_ratio(double zeta);

// duration of a head-on no-tension collision, in units of 1/omega_0 = sqrt(m/k)
double contact_duration_for_damping_ratio(double zeta);

struct ContactLaw {
  double stiffness_n = 0.0;   // N/m, k_ne
  double stiffness_t = 0.0;   // N/m, k_te
  double friction = 0.0;      // mu
  double damping_ratio = 0.0; // zeta from the restitution

  // normal viscosity k_nv for a pair with effective mass m_eff (kg)
  double viscosity(double m_eff) const;
};

// Normal force at one point of weight w (its share of k and of the viscosity): the spring
// w k delta and the dashpot -w c u_n, never pulling. u_n: normal velocity of b relative to a
// (< 0 approaching). new_contact: the point was not touching at the previous force evaluation.
// The dashpot force jumps to c delta_dot when a contact starts, so in its first step it is
// weighted by the part of the step the contact has existed (delta / delta_dot + dt/2, of dt),
// which removes the O(dt) error in the impulse that the start time between steps would cause.
struct NormalForce {
  double force = 0.0;           // N, >= 0
  double damping = 0.0;         // N, part of force beyond the spring (may be < 0 when clamped)
  double elastic_energy = 0.0;  // J in the spring
};
inline NormalForce normal_point_force(const ContactLaw& law, double weight, double overlap, double un,
                               double viscosity, double dt, bool new_contact) {
  NormalForce out;
  if (overlap <= 0.0) return out;
  const double elastic = weight * law.stiffness_n * overlap;
  double damping = -weight * viscosity * un;
  if (new_contact && un < 0.0) {
    // the force of this step stands for [t - dt/2, t + dt/2]; the contact began delta/|u_n|
    // ago, perhaps before t - dt/2 where the last step gave no force: weight by the time in
    // contact over dt (between 1/2 and 3/2), which makes the damping impulse right
    damping *= (overlap / (-un) + 0.5 * dt) / dt;
  }
  out.force = std::max(0.0, elastic + damping);
  out.damping = out.force - elastic;
  out.elastic_energy = 0.5 * elastic * overlap;
  return out;
}


// The tangential spring of a contact, pressed by normal_force along the unit normal n.
// tangential: the stored spring force on b, carried from the previous step; it is turned into
// the current tangent plane and updated in place. step_velocity: velocity of b relative to a
// at the point over the step just taken; part: the part of that step the contact has existed.
struct TangentialForce {
  Vec3 force = Vec3::Zero();   // N on b (a gets the opposite)
  double energy = 0.0;         // J stored in the spring
  double friction_loss = 0.0;  // J lost to friction this step (the cap shrank under a loaded
                               // spring, or the spring slid at the cap)
  bool slipping = false;       // the cap acted this step
  bool sliding = false;        // the spring slid at the cap: its force works against the slip
};
TangentialForce tangential_spring_force(const ContactLaw& law, const Vec3& n, double normal_force,
                                        const Vec3& step_velocity, double dt, double part,
                                        Vec3& tangential);

// The twisting spring of a contact with core radius r1: stiffness k_t r1^2 / 2 (a tangential
// stiffness spread evenly over the disk), loaded by the relative spin about the normal over the
// step (rad/s) and capped at `cap` (N m, mu times the pressure's moment of spread), booked as
// the tangential spring. moment: the stored moment on b about the normal, updated in place.
struct TwistMoment {
  double moment = 0.0;         // N m on b (a gets the opposite)
  double energy = 0.0;         // J stored
  double friction_loss = 0.0;  // J lost this step
};
TwistMoment twist_spring_moment(const ContactLaw& law, double r1, double cap, double spin, double dt,
                                double part, double& moment);

}  // namespace pancake
