// Fast impacts (SPEC §8): head-on and oblique floe-floe collisions up to 5 m/s, rim to rim,
// rim to face and face to face, and onto a fixed floe; the paper's floe and contact, no
// gravity or water, so that each collision is the contact law alone and its peak overlap
// follows from the one-degree-of-freedom spring-dashpot (stability_support.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "stability_support.hpp"

namespace pancake::stability {
namespace {

const FloeShape paper = make_floe_shape(paper_d, paper_h, paper_rho);
const double zeta = damping_ratio_for_restitution(paper_e);

// Energy: SPEC §5's goal is |error| < 1e-3 of the energy that has flowed, at the default
// step. A collision moves all its kinetic energy through the springs and dashpot, so the
// scale is the collision's own; the same goal applies unchanged.
constexpr double energy_tolerance = 1e-3;

// Margin on the 1-DOF peak: the watcher samples the overlap once a step, and the step is
// 1/50 of the contact duration (~ pi/w_d), so the sampled peak lies within
// 1 - cos(pi/50) = 0.2% below the true one; the scheme's own error in the peak is
// O((w dt)^2) ~ (pi/50)^2 = 0.4%, and the dashpot's first-step weighting
// (contact_law.hpp) shifts the impulse by O(dt). A 3% band covers these and still fails
// for a wrong stiffness (a 6% error in k moves the peak 3%) or a missing damper (the
// undamped peak is 1.8x the damped one at e = 0.25).
constexpr double peak_band = 0.03;

TEST(Impact, HeadOnRimAt5MetresPerSecond) {
  // two flat floes coplanar, 2.5 m/s each toward the other: approach speed 5 m/s
  const double v = 5.0;
  Scene s = contact_scene(paper_e, paper_mu, 0.2);
  s.floes.place = {floe_at({10, 5, 0}, {0.5 * v, 0, 0}), floe_at({10 + paper_d + 0.005, 5, 0}, {-0.5 * v, 0, 0})};
  World w(s);
  Watch watch(w);
  watch.run_until(0.2);
  watch.print("head-on rim 5 m/s");
  watch.expect_sound("head-on rim");
  // Rim to rim of coplanar disks: the normal runs through both centres (no torque), so the
  // collision is a 1-DOF spring-dashpot with m* = m/2: peak v sqrt(m*/k) undamped, and the
  // damped peak (damped_peak_overlap) below it. The run must also stay under the thickness:
  // at 5 m/s the undamped peak is 0.091 m < h = 0.167 m.
  const double m_star = 0.5 * paper.mass;
  const double undamped = undamped_peak_overlap(v, m_star, paper_k);
  const double damped = damped_peak_overlap(v, m_star, paper_k, zeta);
  std::printf("    peak overlap %.5f m: damped 1-DOF %.5f m (%+.2f%%), undamped %.5f m\n", watch.max_overlap,
              damped, 100 * (watch.max_overlap / damped - 1), undamped);
  EXPECT_LT(watch.max_overlap, undamped);
  EXPECT_NEAR(watch.max_overlap / damped, 1.0, peak_band);
  // the floes separated at the scene's restitution (the collision ended)
  const double rebound = w.floes().velocity[1].x() - w.floes().velocity[0].x();
  EXPECT_NEAR(rebound / (paper_e * v), 1.0, 0.01);
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

TEST(Impact, RimOntoFixedFloeAt5MetresPerSecond) {
  // a floe at 5 m/s into a fixed one: m* = m (the fixed floe has infinite mass), the hardest
  // head-on case at 5 m/s: undamped peak 5 sqrt(m/k) = 0.127 m, still < h = 0.167 m
  const double v = 5.0;
  Scene s = contact_scene(paper_e, paper_mu, 0.2);
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 0}, {0, 0, 1}, true), floe_at({10 + paper_d + 0.005, 5, 0}, {-v, 0, 0})};
  World w(s);
  Watch watch(w);
  watch.run_until(0.2);
  watch.print("rim onto fixed 5 m/s");
  watch.expect_sound("rim onto fixed");
  // 1-DOF with m* = m, the viscosity is set for m_eff = m (contacts.cpp): same zeta
  const double undamped = undamped_peak_overlap(v, paper.mass, paper_k);
  const double damped = damped_peak_overlap(v, paper.mass, paper_k, zeta);
  std::printf("    peak overlap %.5f m: damped 1-DOF %.5f m (%+.2f%%), undamped %.5f m\n", watch.max_overlap,
              damped, 100 * (watch.max_overlap / damped - 1), undamped);
  EXPECT_LT(watch.max_overlap, undamped);
  EXPECT_NEAR(watch.max_overlap / damped, 1.0, peak_band);
  EXPECT_NEAR(w.floes().velocity[1].x() / (paper_e * v), 1.0, 0.01);
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

TEST(Impact, FaceOnFaceAt5MetresPerSecond) {
  // two stacked flat floes closing at 5 m/s along their axes: the face manifold carries a
  // total stiffness k (SPEC §2), so this too is 1-DOF with m* = m/2
  const double v = 5.0;
  Scene s = contact_scene(paper_e, paper_mu, 0.2);
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 0.5 * v}), floe_at({10, 5, paper_h + 0.005}, {0, 0, -0.5 * v})};
  World w(s);
  Watch watch(w);
  watch.run_until(0.2);
  watch.print("face on face 5 m/s");
  watch.expect_sound("face on face");
  const double m_star = 0.5 * paper.mass;
  const double undamped = undamped_peak_overlap(v, m_star, paper_k);
  const double damped = damped_peak_overlap(v, m_star, paper_k, zeta);
  std::printf("    peak overlap %.5f m: damped 1-DOF %.5f m (%+.2f%%), undamped %.5f m\n", watch.max_overlap,
              damped, 100 * (watch.max_overlap / damped - 1), undamped);
  EXPECT_LT(watch.max_overlap, undamped);
  EXPECT_NEAR(watch.max_overlap / damped, 1.0, peak_band);
  // the upper floe is still above the lower one (its centre never crossed the lower's plane)
  EXPECT_GT(w.floes().position[1].z(), w.floes().position[0].z() + paper_h);
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

// a floe at 5 m/s along x strikes a resting one offset by half a diameter in y: at contact
// the line of centres makes 30 degrees with the velocity, so the normal approach speed is
// v cos 30; friction (mu = 0.35) slips and spins both floes about z.
Scene oblique_rim_scene(double v) {
  Scene s = contact_scene(paper_e, paper_mu, 0.3);
  const double offset = 0.5 * paper_d;
  const double gap_x = std::sqrt(paper_d * paper_d - offset * offset) + 0.02;
  s.floes.place = {floe_at({10, 5, 0}, {v, 0, 0}), floe_at({10 + gap_x, 5 + offset, 0})};
  return s;
}

TEST(Impact, ObliqueRimAt5MetresPerSecond) {
  const double v = 5.0;
  World w(oblique_rim_scene(v));
  Watch watch(w);
  watch.run_until(0.3);
  watch.print("oblique rim 5 m/s");
  watch.expect_sound("oblique rim");
  // Coplanar rims: the normal force runs through both centres, friction acts in the plane
  // and only turns the floes about z, so the normal motion is 1-DOF with m* = m/2 and
  // approach speed v cos(theta), sin(theta) = offset / d at first touch (the 2 cm gap closes
  // along x and changes theta by < 0.6 degrees, < 0.5% in cos). One more effect: the floes
  // slide past each other at v_t = v sin(theta) = 2.5 m/s, so by the peak (~0.02 s) the
  // line of centres has turned by ~ v_t 0.02 s / d = 3 degrees, and up to v_t sin(3 deg)
  // = 0.13 m/s (3% of v_n) of the approach has gone into the tangent: the peak may lie up to
  // 3% below the head-on 1-DOF one. The 3% band covers that, not more.
  const double vn = v * std::sqrt(1.0 - 0.25);
  const double m_star = 0.5 * paper.mass;
  const double damped = damped_peak_overlap(vn, m_star, paper_k, zeta);
  std::printf("    peak overlap %.5f m: damped 1-DOF at v_n = %.3f m/s %.5f m (%+.2f%%)\n", watch.max_overlap, vn,
              damped, 100 * (watch.max_overlap / damped - 1));
  EXPECT_LT(watch.max_overlap, undamped_peak_overlap(vn, m_star, paper_k));
  EXPECT_LT(watch.max_overlap / damped, 1.0 + peak_band);
  EXPECT_GT(watch.max_overlap / damped, 1.0 - 2 * peak_band);  // the 3% of the turn, plus the usual 3%
  EXPECT_GT(w.ledger().dissipated_friction, 0.0) << "the oblique impact did not slip";
}

// -2.4e-4 at the default dt (it was -2.7e-3 and first order while the slip was booked with
// the velocities after the step's last kick)
TEST(Impact, ObliqueRimAt5MetresPerSecondBalancesEnergy) {
  World w(oblique_rim_scene(5.0));
  Watch watch(w);
  watch.run_until(0.3);
  watch.print("oblique rim 5 m/s, energy");
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

// a floe tilted 45 degrees about y dives at 5 m/s (3 m/s along x, -4 m/s in z) onto a flat
// resting floe: its lowest rim point (r1 sin 45 below its centre, started 1 cm above the
// other's top face and 0.2 m from its centre) strikes the other's face off-centre, so the
// contact turns both floes, the normal direction changes during the contact, and friction
// acts out of the plane: rim to face, fully 3-D.
Scene tilted_rim_scene(double v, double e, double mu) {
  Scene s = contact_scene(e, mu, 0.3);
  const double t = M_PI / 4;
  const double z0 = paper_h + paper.r1 * std::sin(t) + 0.01;
  s.floes.place = {floe_at({10, 5, 0}),
                   floe_at({10 - 0.2 - paper.r1 * std::cos(t), 5, z0}, {0.6 * v, 0, -0.8 * v}, {std::sin(t), 0, std::cos(t)})};
  return s;
}

TEST(Impact, ObliqueTiltedRimOntoFlatFloeAt5MetresPerSecond) {
  const double v = 5.0;
  World w(tilted_rim_scene(v, paper_e, paper_mu));
  Watch watch(w);
  watch.run_until(0.3);
  watch.print("tilted rim onto face 5 m/s");
  watch.expect_sound("tilted rim onto face");
  // Bound by energy: no external force, so the springs can store at most the kinetic energy
  // of the relative motion, (1/2) (m/2) v^2 (centre-of-mass frame; the rotations start at
  // zero). A single rim-to-face point of stiffness k then has (1/2) k delta^2 <= that:
  // delta <= v sqrt(m/(2k)), the undamped head-on peak. Rotation lowers the effective mass
  // and the damper takes energy, so the overlap must stay below it; and below the thickness
  // (0.091 m < 0.167 m).
  const double bound = undamped_peak_overlap(v, 0.5 * paper.mass, paper_k);
  std::printf("    peak overlap %.5f m, energy bound %.5f m\n", watch.max_overlap, bound);
  EXPECT_GT(watch.max_overlap, 0.0) << "the floes never touched";
  EXPECT_LT(watch.max_overlap, bound);
  // the diving floe ends above the flat one, not through it
  EXPECT_GT(w.floes().position[1].z(), w.floes().position[0].z());
}

// -3.6e-4 at the default dt (it was +1.5e-2 with the face manifold of moving points, whose
// forces were not the gradient of its energy)
TEST(Impact, ObliqueTiltedRimOntoFlatFloeBalancesEnergy) {
  World w(tilted_rim_scene(5.0, paper_e, paper_mu));
  Watch watch(w);
  watch.run_until(0.3);
  watch.print("tilted rim onto face 5 m/s, energy");
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

// The dashpot's loss is booked with each half kick as it happens (ContactStage::damping_loss):
// worst step 3.1e-4 of the 732 J the collision moves. Booked whole with the step that
// evaluated the force it was 6.4e-2; booked half per step with the velocities after the kick,
// 1.55e-3 (the first contact step, where the kick's own change of velocity is largest).
TEST(Impact, LedgerBalancesAtEveryStepOfADampedCollision) {
  // SPEC §5: the balance is accounted every step and written with every row of the series,
  // so the goal holds at every step, not only once the contact is over: the worst
  // |imbalance| during a 5 m/s head-on collision, over the energy that has flowed by its
  // end, below 1e-3. (With e = 1 the same collision stays within 2.8e-4 throughout.)
  const double v = 5.0;
  Scene s = contact_scene(paper_e, paper_mu, 0.2);
  s.floes.place = {floe_at({10, 5, 0}, {0.5 * v, 0, 0}), floe_at({10 + paper_d + 0.005, 5, 0}, {-0.5 * v, 0, 0})};
  World w(s);
  Watch watch(w);
  watch.run_until(0.2);
  watch.print("ledger during a damped collision");
  EXPECT_LT(watch.worst_relative_error(), energy_tolerance);
}

}  // namespace
}  // namespace pancake::stability
