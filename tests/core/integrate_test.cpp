// Rotation schemes: torque-free precession of a tilted spinning floe (kinetic energy and
// angular momentum conserved, precession at |L| / Ixx), and the measured order of convergence.
#include "core/integrate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <stdexcept>

#include "core/floe_shape.hpp"

namespace pancake {
namespace {

MassModel paper_floe() {
  const FloeShape s = make_floe_shape(1.0, 0.167, 900.0);
  return {s.mass, s.mass, s.inertia};
}

FloeArrays one_floe(const Quat& q, const Vec3& omega_world) {
  FloeArrays f;
  f.push_back(0, Vec3::Zero(), q, Vec3::Zero(), omega_world, false);
  return f;
}

Vec3 angular_momentum(const FloeArrays& f, const MassModel& m) {
  const Quat& q = f.orientation[0];
  return q * m.inertia.cwiseProduct(q.conjugate() * f.angular_velocity[0]);
}

double rotational_energy(const FloeArrays& f, const MassModel& m) {
  const Vec3 wb = f.orientation[0].conjugate() * f.angular_velocity[0];
  return 0.5 * wb.dot(m.inertia.cwiseProduct(wb));
}

void free_step(FloeArrays& f, const MassModel& m, RotationScheme s, double dt) {
  kick(f, m, s, 0.5 * dt);
  drift(f, m, s, dt);
  kick(f, m, s, 0.5 * dt);
}

class FreePrecession : public ::testing::TestWithParam<RotationScheme> {};

TEST_P(FreePrecession, ConservesAndPrecessesAtTheAnalyticRate) {
  const MassModel m = paper_floe();
  // tilted 30 degrees, spinning about its own axis and tumbling a little
  const Quat q0(Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitX()));
  const Vec3 omega_body(0.3, 0.0, 2.0);
  FloeArrays f = one_floe(q0, q0 * omega_body);
  const Vec3 l0 = angular_momentum(f, m);
  const double e0 = rotational_energy(f, m);
  const Vec3 lhat = l0.normalized();
  const double rate = l0.norm() / m.inertia.x();

  const double dt = 1e-3;
  const int steps = 10000;
  double swept = 0.0;  // angle of the axis about L, unwrapped
  auto project = [&](const Vec3& a) { return (a - a.dot(lhat) * lhat).normalized(); };
  Vec3 prev = project(floe_axis(f.orientation[0]));
  double worst_e = 0.0, worst_l = 0.0;
  for (int i = 0; i < steps; ++i) {
    free_step(f, m, GetParam(), dt);
    const Vec3 now = project(floe_axis(f.orientation[0]));
    swept += std::atan2(prev.cross(now).dot(lhat), prev.dot(now));
    prev = now;
    worst_e = std::max(worst_e, std::abs(rotational_energy(f, m) / e0 - 1.0));
    worst_l = std::max(worst_l, (angular_momentum(f, m) - l0).norm() / l0.norm());
  }
  EXPECT_LT(worst_e, 1e-6);
  EXPECT_LT(worst_l, 1e-6);
  const double measured = swept / (steps * dt);
  EXPECT_NEAR(measured / rate, 1.0, 1e-3) << "precession " << measured << " rad/s, analytic " << rate;
  std::printf("[ %s ] precession %.9f rad/s vs analytic %.9f (rel. error %.2e); max |dE|/E %.2e, |dL|/L %.2e\n",
              to_string(GetParam()), measured, rate, measured / rate - 1.0, worst_e, worst_l);
}

INSTANTIATE_TEST_SUITE_P(Schemes, FreePrecession,
                         ::testing::Values(RotationScheme::walton_braun, RotationScheme::symmetric_split),
                         [](const auto& info) {
                           return std::string(info.param == RotationScheme::walton_braun ? "WaltonBraun"
                                                                                         : "SymmetricSplit");
                         });

// a restoring torque kappa (axis x ez) makes the tilted floe nod: a non-trivial motion whose
// error against a fine reference shows each scheme's order
Quat nodding_floe(RotationScheme scheme, double dt, double duration) {
  const MassModel m = paper_floe();
  const double kappa = 20.0;  // N m per unit sine of tilt
  const Quat q0(Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized()));
  FloeArrays f = one_floe(q0, q0 * Vec3(0.2, -0.1, 3.0));
  auto torque = [&] { f.torque[0] = kappa * floe_axis(f.orientation[0]).cross(Vec3::UnitZ()); };
  torque();
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int i = 0; i < steps; ++i) {
    kick(f, m, scheme, 0.5 * dt);
    drift(f, m, scheme, dt);
    torque();
    kick(f, m, scheme, 0.5 * dt);
  }
  return f.orientation[0];
}

TEST(RotationOrder, BothSchemesAreSecondOrder) {
  for (RotationScheme s : {RotationScheme::walton_braun, RotationScheme::symmetric_split}) {
    const double duration = 2.0;
    const Quat ref = nodding_floe(s, 1.0 / 16000, duration);
    double err[3];
    const double dts[3] = {1.0 / 250, 1.0 / 500, 1.0 / 1000};
    for (int k = 0; k < 3; ++k) err[k] = nodding_floe(s, dts[k], duration).angularDistance(ref);
    const double order1 = std::log2(err[0] / err[1]), order2 = std::log2(err[1] / err[2]);
    std::printf("[ %s ] orientation error %.3e %.3e %.3e at dt = 4, 2, 1 ms: measured order %.2f, %.2f\n",
                to_string(s), err[0], err[1], err[2], order1, order2);
    EXPECT_NEAR(order2, 2.0, 0.3) << to_string(s);
  }
}

TEST(Cayley, KeepsUnitNormAndTurnsByTheRotationAngle) {
  const Vec3 rot(0.01, -0.02, 0.005);
  const Quat c = cayley_step(rot);
  EXPECT_NEAR(c.norm(), 1.0, 1e-15);
  // angle 4 atan(|r|/4) = |r| (1 - |r|^2/48 + ...)
  EXPECT_NEAR(c.angularDistance(Quat::Identity()), 4 * std::atan(rot.norm() / 4), 1e-15);
}

TEST(UnitQuaternionScale, IsTheInverseSquareRootToAnUlpNearUnitAndExactlyItFurtherOut) {
  // near unit the series stands in for 1/sqrt(n2): its truncation (35e^4/128 < 2^-58 for
  // |e| < 2^-14) and its rounding together stay within one ulp of 1 of the correctly rounded
  // inverse square root (long double has 11 more bits than double here); further out it is the
  // division by the square root, to the bit
  const double ulp = std::nextafter(1.0, 2.0) - 1.0;
  double worst = 0.0;
  for (int k = -4000; k <= 4000; ++k) {
    const double n2 = 1.0 + k * (0x1p-14 / 4000.0);
    const long double exact = 1.0L / std::sqrt(static_cast<long double>(n2));
    worst = std::max(worst, static_cast<double>(std::abs(unit_quaternion_scale(n2) - exact)));
  }
  EXPECT_LE(worst, ulp);
  for (const double n2 : {1.0 + 0x1p-13, 1.0 - 0x1p-13, 0.5, 4.0, 1e-6}) EXPECT_EQ(unit_quaternion_scale(n2), 1.0 / std::sqrt(n2));
  EXPECT_EQ(unit_quaternion_scale(1.0), 1.0);
}

TEST(SphereRotation, AFreeSphereTurnsAboutItsSpinByTheCayleyAngleEachStep) {
  // a sphere (isotropic inertia) takes the world-frame path of kick and drift: with no torque
  // its angular velocity must stay exactly as it is, and each drift turns the orientation
  // about that fixed axis by the Cayley angle 4 atan(|w| dt / 4); n turns about one axis add
  const FloeShape s = make_floe_shape(0.0, 0.167, 900.0);
  const MassModel m{s.mass, s.mass, s.inertia};
  ASSERT_TRUE(m.isotropic());
  const Vec3 w(3.0, -1.5, 7.0);
  const Quat q0 = Quat(Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, -0.5).normalized()));
  FloeArrays f = one_floe(q0, w);
  const double dt = 1e-3;
  const int n = 5000;
  for (int k = 0; k < n; ++k) free_step(f, m, RotationScheme::walton_braun, dt);
  EXPECT_EQ(f.angular_velocity[0], w);
  const double angle = n * 4.0 * std::atan(w.norm() * dt / 4.0);
  const Quat expected = Quat(Eigen::AngleAxisd(angle, w.normalized())) * q0;
  // each step rounds at 1e-16; 5000 of them, a random walk well under 1e-12
  EXPECT_LT(f.orientation[0].angularDistance(expected), 1e-12);
  EXPECT_NEAR(f.orientation[0].norm(), 1.0, 1e-15);
}

TEST(SphereKick, FreeSpheresTakeTheImpulseAndFixedOnesStayAtRest) {
  // the isotropic kick runs over the arrays' numbers, not floe by floe: a free sphere's
  // velocities change by exactly h F / m and h T / I, and a fixed one's stay zero whatever
  // force it feels, wherever it sits among the free ones (in and past the flags' blocks of 8)
  const FloeShape s = make_floe_shape(0.0, 0.167, 900.0);
  const MassModel m{s.mass, s.mass, s.inertia};
  ASSERT_TRUE(m.isotropic());
  FloeArrays f;
  const int n = 19;
  for (int i = 0; i < n; ++i) {
    const bool fixed = i == 3 || i == 8 || i == 18;
    f.push_back(static_cast<std::uint32_t>(i), Vec3(i, 0.0, 0.0), Quat::Identity(), Vec3(0.1 * i, -0.2, 0.3),
                Vec3(0.0, 0.5 * i, -1.0), fixed);
    f.force[static_cast<std::size_t>(i)] = Vec3(1.0 + i, -2.0, 3.0 * i);
    f.torque[static_cast<std::size_t>(i)] = Vec3(0.25, -0.5 * i, 0.125);
  }
  const FloeArrays before = f;
  const double h = 1e-3;
  kick(f, m, RotationScheme::walton_braun, h);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.fixed[i]) {
      EXPECT_EQ(f.velocity[i], Vec3::Zero()) << i;
      EXPECT_EQ(f.angular_velocity[i], Vec3::Zero()) << i;
      continue;
    }
    const Vec3 v = before.velocity[i] + (h * (1.0 / m.translational_mass)) * before.force[i];
    const Vec3 w = before.angular_velocity[i] + (h / m.inertia.z()) * before.torque[i];
    EXPECT_EQ(f.velocity[i], v) << i;
    EXPECT_EQ(f.angular_velocity[i], w) << i;
  }
}

TEST(SphereKick, TwiceInOnePassIsTwoKicksToTheBit) {
  // a step's second half kick and the next step's first, over the same forces, in one pass
  const FloeShape s = make_floe_shape(0.0, 0.167, 900.0);
  const MassModel m{s.mass, s.mass, s.inertia};
  FloeArrays f;
  for (int i = 0; i < 23; ++i) {
    const double a = 0.9 * i;
    f.push_back(static_cast<std::uint32_t>(i), Vec3(i, 0.0, 0.0), Quat::Identity(),
                Vec3(std::sin(a), -0.2, 0.3 * std::cos(a)), Vec3(0.1, 0.5 * std::sin(a), -1.0), i == 4 || i == 22);
    f.force[static_cast<std::size_t>(i)] = Vec3(1.0 + i, -2.0 * std::cos(a), 3.0);
    f.torque[static_cast<std::size_t>(i)] = Vec3(0.25 * std::sin(a), -0.5, 0.125 * i);
  }
  FloeArrays twice = f;
  const double h = 0.7e-3;
  kick(f, m, RotationScheme::walton_braun, h);
  kick(f, m, RotationScheme::walton_braun, h);
  kick_twice(twice, m, h);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(twice.velocity[i], f.velocity[i]) << i;
    EXPECT_EQ(twice.angular_velocity[i], f.angular_velocity[i]) << i;
  }
  EXPECT_EQ(twice.velocity[4], Vec3::Zero());
  FloeArrays paper = twice;
  EXPECT_THROW(kick_twice(paper, paper_floe(), h), std::logic_error);
}

TEST(WatchedPasses, TheDriftAndKickTwiceSayWhetherWhatTheyWroteIsFinite) {
  // what lets the health check skip reading the positions and velocities again: drift's
  // positions_finite and kick_twice's result are true exactly when all they wrote is finite.
  // A NaN or an infinity in one floe's velocity, force or torque, in any slot (the packed
  // pairs' two lanes, either side of the positions' blocks, the last floe), or a position
  // that overflows
  const FloeShape shape = make_floe_shape(0.0, 0.167, 900.0);
  const MassModel sphere{shape.mass, shape.mass, shape.inertia};
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::size_t slot : {0u, 1u, 170u, 171u, 300u}) {
    for (int bad = 0; bad < 5; ++bad) {
      FloeArrays f;
      for (int i = 0; i < 301; ++i) {
        const double a = 0.37 * i;
        f.push_back(static_cast<std::uint32_t>(i), Vec3(i, 2.0, 0.0), Quat::Identity(),
                    Vec3(std::sin(a), std::cos(3 * a), 0.5 * std::sin(2 * a)), Vec3(0.0, 0.1 * std::cos(a), 1.0), i == 150);
        f.force[static_cast<std::size_t>(i)] = Vec3(1.0, -2.0, 0.5 * i);
        f.torque[static_cast<std::size_t>(i)] = Vec3(0.01, 0.02 * std::sin(a), -0.03);
      }
      if (bad == 1) f.velocity[slot].y() = nan;
      if (bad == 2) f.force[slot].z() = inf;
      if (bad == 3) f.torque[slot].x() = nan;
      if (bad == 4) f.position[slot].x() = std::numeric_limits<double>::max(), f.velocity[slot].x() = 1e300;
      const std::string where = "slot " + std::to_string(slot) + " case " + std::to_string(bad);
      const double dt = 1e-3;
      bool positions_finite = true, velocities_finite = true;
      const Drift d = drift(f, sphere, RotationScheme::walton_braun, dt);
      for (std::size_t i = 0; i < f.size(); ++i) positions_finite = positions_finite && f.position[i].allFinite();
      EXPECT_EQ(d.positions_finite, positions_finite) << where;
      const bool kicked = kick_twice(f, sphere, 0.5 * dt);
      for (std::size_t i = 0; i < f.size(); ++i)
        velocities_finite = velocities_finite && f.velocity[i].allFinite() && f.angular_velocity[i].allFinite();
      EXPECT_EQ(kicked, velocities_finite) << where;
      EXPECT_EQ(bad == 0, positions_finite && velocities_finite) << where;
    }
  }
}

TEST(Drift, BoundsHowFarAnyFloeMoved) {
  // every scheme moves x by dt v; drift's bound (for the neighbour list) is at least the
  // largest move and at most 1.75 times the largest |dt v| of any component
  for (const bool sphere : {true, false}) {
    for (const RotationScheme scheme : {RotationScheme::walton_braun, RotationScheme::symmetric_split}) {
      const FloeShape s = make_floe_shape(sphere ? 0.0 : 1.0, 0.167, 900.0);
      const MassModel m{s.mass, s.mass, s.inertia};
      FloeArrays f;
      for (int i = 0; i < 301; ++i) {
        const double a = 0.37 * i;
        f.push_back(static_cast<std::uint32_t>(i), Vec3(i, 2.0, 0.0), Quat::Identity(),
                    Vec3(std::sin(a), std::cos(3 * a), 0.5 * std::sin(2 * a)), Vec3(0.0, 0.1, 1.0), i == 150);
      }
      f.velocity[120] = Vec3(0.3, -2.5, 0.2);  // the fastest component
      const FloeArrays before = f;
      const double dt = 1e-3;
      const double bound = drift(f, m, scheme, dt).bound;
      double farthest = 0.0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        EXPECT_EQ(f.position[i], before.position[i] + dt * before.velocity[i]) << i;
        farthest = std::max(farthest, (f.position[i] - before.position[i]).norm());
      }
      EXPECT_GE(bound, farthest);
      EXPECT_LE(bound, 1.75 * dt * 2.5 * (1.0 + 1e-12));
    }
  }
}

}  // namespace
}  // namespace pancake
