// The restitution calibration against the closed-form solution of the no-tension
// spring-dashpot, and the contact law at a single point.
#include "core/contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pancake {
namespace {

// Underdamped oscillator delta'' = -delta - 2 zeta delta' from delta = 0, delta' = 1. The
// force delta + 2 zeta delta' vanishes when tan(wd t) = -2 zeta wd / (1 - 2 zeta^2), i.e. at
// wd t* = pi - atan2(2 zeta wd, 1 - 2 zeta^2); the floe then leaves at -delta'(t*).
double closed_form_restitution(double zeta) {
  const double wd = std::sqrt(1 - zeta * zeta);
  const double phase = std::numbers::pi - std::atan2(2 * zeta * wd, 1 - 2 * zeta * zeta);
  const double t = phase / wd;
  const double v = std::exp(-zeta * t) * (std::cos(wd * t) - zeta / wd * std::sin(wd * t));
  return -v;
}

TEST(ContactLaw, RestitutionMatchesClosedForm) {
  for (double zeta : {0.05, 0.2, 0.4, 0.6, 0.8, 0.95})
    EXPECT_NEAR(restitution_for_damping_ratio(zeta), closed_form_restitution(zeta), 1e-7) << zeta;
}

TEST(ContactLaw, CalibrationInvertsTheMap) {
  for (double e : {0.1, 0.25, 0.5, 0.75, 0.9, 1.0}) {
    const double zeta = damping_ratio_for_restitution(e);
    EXPECT_NEAR(restitution_for_damping_ratio(zeta), e, 1e-9) << e;
  }
  EXPECT_EQ(damping_ratio_for_restitution(1.0), 0.0);
}

TEST(ContactLaw, TextbookDampingGivesTooMuchReboundWithoutTension) {
  // SPEC §2: zeta = -ln e / sqrt(pi^2 + ln^2 e) assumes a pulling dashpot; without tension
  // e = 0.25 comes back near 0.36
  const double e = 0.25, l = std::log(e);
  const double zeta_textbook = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  const double got = restitution_for_damping_ratio(zeta_textbook);
  EXPECT_GT(got, 0.33);
  EXPECT_LT(got, 0.39);
  EXPECT_GT(damping_ratio_for_restitution(e), zeta_textbook);
}

TEST(ContactLaw, NeverPullsAndCapsFriction) {
  ContactLaw law{1000.0, 600.0, 0.5, 0.5};
  ContactPoint cp{Vec3(0, 0, 0), Vec3(1, 0, 0), 0.001, 1.0};
  const BodyMotion a{Vec3(-1, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  // b separating fast: the dashpot would pull, the law gives zero
  const BodyMotion b_away{Vec3(1, 0, 0), Vec3(10, 0, 0), Vec3::Zero(), Vec3(10, 0, 0), Vec3::Zero()};
  Vec3 t = Vec3::Zero();
  PointForce f = contact_point_force(law, cp, law.viscosity(1.0), a, b_away, 1e-3, false, t);
  EXPECT_EQ(f.normal_force, 0.0);
  EXPECT_EQ(f.force_on_b.norm(), 0.0);

  // b at rest, sliding sideways: the tangential force is capped at mu F_n, against the slip
  const BodyMotion b_slide{Vec3(1, 0, 0), Vec3(0, 5, 0), Vec3::Zero(), Vec3(0, 5, 0), Vec3::Zero()};
  t.setZero();
  f = contact_point_force(law, cp, 0.0, a, b_slide, 1e-2, false, t);
  EXPECT_NEAR(f.normal_force, 1.0, 1e-12);
  EXPECT_NEAR(t.norm(), 0.5, 1e-12);
  EXPECT_LT(t.y(), 0.0);
  EXPECT_TRUE(f.slipping);
  EXPECT_TRUE(f.sliding);
  // the spring went from nothing to the cap (0.5 N, 0.5^2 / 1200 J stored) while the floes
  // moved 0.05 m: the work of the force at the step's middle, 0.25 N x 0.05 m, less what the
  // spring keeps, is lost, and never more than the cap over the whole stretch
  EXPECT_NEAR(f.friction_loss, 0.25 * 0.05 - 0.25 / 1200.0, 1e-15);
  EXPECT_LT(f.friction_loss, 0.5 * 0.05);

  // the next step slides on at the cap: the cap times the stretch is lost, the spring keeps
  // its energy
  f = contact_point_force(law, cp, 0.0, a, b_slide, 1e-2, false, t);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(f.friction_loss, 0.5 * 0.05, 1e-15);

  // below the cap the spring only stores: nothing is lost
  const BodyMotion b_creep{Vec3(1, 0, 0), Vec3(0, 0.01, 0), Vec3::Zero(), Vec3(0, 0.01, 0), Vec3::Zero()};
  t.setZero();
  f = contact_point_force(law, cp, 0.0, a, b_creep, 1e-3, false, t);
  EXPECT_FALSE(f.slipping);
  EXPECT_EQ(f.friction_loss, 0.0);
}

TEST(ContactLaw, StoredTangentialForceTurnsWithTheContact) {
  ContactLaw law{1000.0, 600.0, 10.0, 0.0};
  const BodyMotion still_a{Vec3(-1, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  const BodyMotion still_b{Vec3(1, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  // a stored force in the old tangent plane (normal +x), then the normal turns to +y
  Vec3 t(0, 0.3, 0.4);
  ContactPoint cp{Vec3::Zero(), Vec3(0, 1, 0), 0.001, 1.0};
  contact_point_force(law, cp, 0.0, still_a, still_b, 1e-3, false, t);
  EXPECT_NEAR(t.dot(cp.normal), 0.0, 1e-15);
  EXPECT_NEAR(t.norm(), 0.5, 1e-15);
}

}  // namespace
}  // namespace pancake
