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
  const Vec3 n(1, 0, 0);
  const double overlap = 0.001;
  // b separating fast: the dashpot would pull, the law gives zero, and no friction with it
  NormalForce f = normal_point_force(law, 1.0, overlap, 10.0, law.viscosity(1.0), 1e-3, false);
  Vec3 t = Vec3::Zero();
  TangentialForce ft = tangential_spring_force(law, n, f.force, Vec3(10, 0, 0), 1e-3, 1.0, t);
  EXPECT_EQ(f.force, 0.0);
  EXPECT_EQ(ft.force.norm(), 0.0);

  // b at rest along n, sliding sideways: the tangential force is capped at mu F_n, against the slip
  const Vec3 slide(0, 5, 0);
  t.setZero();
  f = normal_point_force(law, 1.0, overlap, 0.0, 0.0, 1e-2, false);
  ft = tangential_spring_force(law, n, f.force, slide, 1e-2, 1.0, t);
  EXPECT_NEAR(f.force, 1.0, 1e-12);
  EXPECT_NEAR(t.norm(), 0.5, 1e-12);
  EXPECT_LT(t.y(), 0.0);
  EXPECT_TRUE(ft.slipping);
  EXPECT_TRUE(ft.sliding);
  // the spring went from nothing to the cap (0.5 N, 0.5^2 / 1200 J stored) while the floes
  // moved 0.05 m: the work of the force at the step's middle, 0.25 N x 0.05 m, less what the
  // spring keeps, is lost, and never more than the cap over the whole stretch
  EXPECT_NEAR(ft.friction_loss, 0.25 * 0.05 - 0.25 / 1200.0, 1e-15);
  EXPECT_LT(ft.friction_loss, 0.5 * 0.05);

  // the next step slides on at the cap: the cap times the stretch is lost, the spring keeps
  // its energy
  ft = tangential_spring_force(law, n, f.force, slide, 1e-2, 1.0, t);
  EXPECT_TRUE(ft.sliding);
  EXPECT_NEAR(ft.friction_loss, 0.5 * 0.05, 1e-15);

  // below the cap the spring only stores: nothing is lost
  t.setZero();
  ft = tangential_spring_force(law, n, f.force, Vec3(0, 0.01, 0), 1e-3, 1.0, t);
  EXPECT_FALSE(ft.slipping);
  EXPECT_EQ(ft.friction_loss, 0.0);
}

TEST(ContactLaw, StoredTangentialForceTurnsWithTheContact) {
  ContactLaw law{1000.0, 600.0, 10.0, 0.0};
  // a stored force in the old tangent plane (normal +x), then the normal turns to +y
  Vec3 t(0, 0.3, 0.4);
  const Vec3 n(0, 1, 0);
  const NormalForce f = normal_point_force(law, 1.0, 0.001, 0.0, 0.0, 1e-3, false);
  tangential_spring_force(law, n, f.force, Vec3::Zero(), 1e-3, 1.0, t);
  EXPECT_NEAR(t.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(t.norm(), 0.5, 1e-15);
}

}  // namespace
}  // namespace pancake
