// Drag: the effect's forces and moments on one floe (the rotational moments against a direct
// integration of quadratic drag over the face), and in whole simulations the decay of a
// pushed floe and the spin-down of a spinning one as the quadratic laws predict, no drag on
// a floe resting on another, and the energy ledger closing with drag.
#include "core/effects/drag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/effects/buoyancy.hpp"
#include "core/scene_builders.hpp"

namespace pancake {
namespace {

using testing::bare_scene;
using testing::floe_at;
using testing::run_until;

constexpr double pi = std::numbers::pi;
constexpr double rho_w = 1010.0, g = 9.81;
const FloeShape paper = make_floe_shape(1.0, 0.167, 900.0);
const double radius = paper.outer_radius(), area = paper.face_area;
const double m_t = 1.15 * paper.mass;  // with the default added mass

// the drag effect's force and moment on one floe with the given state
ForceMoment drag_on(const Vec3& x, const Quat& q, const Vec3& v, const Vec3& w, const Wave& wave = {0.0, 100.0, g},
                    double t = 0.0, bool covered = false, PileDrag interior = PileDrag::shielded) {
  DragConfig config;
  config.interior = interior;
  Drag drag(config, rho_w, paper, wave);
  FloeArrays floes;
  floes.push_back(0, x, q, v, w, false);
  const std::vector<Vec3> velocity{v}, angular{w};
  const std::vector<std::uint8_t> cover{static_cast<std::uint8_t>(covered)};
  MassModel mass;
  const EffectContext ctx{t, 0.01, &mass, &velocity, &angular, &cover};
  drag.apply(ctx, floes);
  return {floes.force[0], floes.torque[0]};
}

// quadratic drag integrated over the face disk by a polar midpoint rule: the moment about a
// body axis of pressure 1/2 rho C u|u| on each element, u its speed (normal to the face for an
// in-plane axis, along the face for the normal)
double face_moment_by_quadrature(bool about_normal) {
  const int n = 400;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = radius * (i + 0.5) / n;
    for (int j = 0; j < n; ++j) {
      const double phi = 2 * pi * (j + 0.5) / n;
      const double arm = about_normal ? r : std::abs(r * std::sin(phi));
      sum += arm * arm * arm * r * (radius / n) * (2 * pi / n);
    }
  }
  return sum;
}

TEST(DragEffect, ForceSplitsNormalAndTangentialToTheFaces) {
  // flat floe moving (1, 0, -2): tangential C_t along x, normal C_n along z
  const Vec3 v(1.0, 0.0, -2.0);
  const ForceMoment fm = drag_on({0, 0, 0}, Quat::Identity(), v, Vec3::Zero());
  EXPECT_NEAR(fm.force.x(), -0.5 * rho_w * area * 0.06 * 1.0, 1e-12);
  EXPECT_NEAR(fm.force.z(), 0.5 * rho_w * area * 0.6 * 4.0, 1e-12);
  EXPECT_EQ(fm.force.y(), 0.0);
  // tilted by 40 degrees about y: the same split in the floe's frame
  const Quat q(Eigen::AngleAxisd(0.7, Vec3::UnitY()));
  const Vec3 a = floe_axis(q);
  const ForceMoment tilted = drag_on({0, 0, 0}, q, v, Vec3::Zero());
  const Vec3 vn = v.dot(a) * a, vt = v - vn;
  const Vec3 expected = -0.5 * rho_w * area * (0.6 * vn.norm() * vn + 0.06 * vt.norm() * vt);
  EXPECT_LT((tilted.force - expected).norm(), 1e-12 * expected.norm());
}

TEST(DragEffect, RotationalMomentsIntegrateQuadraticDragOverTheFace) {
  const double w = 1.3;
  const double inplane = face_moment_by_quadrature(false), normal = face_moment_by_quadrature(true);
  std::printf("[ face ] int |s|^3 dA %.6e (8 R^5/15 = %.6e), int r^3 dA %.6e (2 pi R^5/5 = %.6e)\n", inplane,
              8 * std::pow(radius, 5) / 15, normal, 2 * pi * std::pow(radius, 5) / 5);
  // the midpoint rule is second order: 400 x 400 cells leave 1e-5
  const ForceMoment about_x = drag_on({0, 0, 0}, Quat::Identity(), Vec3::Zero(), {w, 0, 0});
  EXPECT_NEAR(about_x.moment.x() / (-0.5 * rho_w * 0.6 * w * w * inplane), 1.0, 1e-5);
  const ForceMoment about_z = drag_on({0, 0, 0}, Quat::Identity(), Vec3::Zero(), {0, 0, -w});
  EXPECT_NEAR(about_z.moment.z() / (0.5 * rho_w * 0.06 * w * w * normal), 1.0, 1e-5);
  // in the body frame: a floe stood on its rim (axis along x) spinning about world x spins
  // about its normal
  const Quat standing = Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX());
  const ForceMoment spin = drag_on({0, 0, 0}, standing, Vec3::Zero(), {w, 0, 0});
  EXPECT_NEAR(spin.moment.x() / (-0.5 * rho_w * 0.06 * w * w * normal), 1.0, 1e-5);
}

TEST(DragEffect, NoDragOutOfTheWaterWhenCoveredOrMovingWithTheWater) {
  const Vec3 v(1.0, 0.5, 0.2), w(0.3, 0.0, 1.0);
  // above the water: the lowest point of a flat floe is r2 below its centre
  EXPECT_EQ(drag_on({0, 0, paper.r2 + 1e-6}, Quat::Identity(), v, w).force.norm(), 0.0);
  EXPECT_GT(drag_on({0, 0, paper.r2 - 1e-6}, Quat::Identity(), v, w).force.norm(), 0.0);
  // tilted, its rim reaches lower: r1 sin(tilt) + r2
  const Quat q(Eigen::AngleAxisd(0.5, Vec3::UnitY()));
  EXPECT_GT(drag_on({0, 0, paper.r2 + 0.1}, q, v, w).force.norm(), 0.0);
  // a floe with another pressed under it; with drag.interior = "wetted" it feels the same
  // drag as an exposed one
  EXPECT_EQ(drag_on({0, 0, 0}, Quat::Identity(), v, w, {0.0, 100.0, g}, 0.0, true).force.norm(), 0.0);
  const ForceMoment open = drag_on({0, 0, 0}, Quat::Identity(), v, w);
  const ForceMoment wetted = drag_on({0, 0, 0}, Quat::Identity(), v, w, {0.0, 100.0, g}, 0.0, true, PileDrag::wetted);
  EXPECT_GT(open.force.norm(), 0.0);
  EXPECT_EQ(wetted.force, open.force);
  EXPECT_EQ(wetted.moment, open.moment);
  // moving with the wave's water: no relative velocity
  const Wave wave{3.5, 100.0, g};
  const ForceMoment with_water = drag_on({12, 0, 0}, Quat::Identity(), wave.velocity(12, 3.0), Vec3::Zero(), wave, 3.0);
  EXPECT_LT(with_water.force.norm(), 1e-12);
}

// centre height of a flat floe floating freely, by the model's own exact evaluator
double model_equilibrium() {
  const ExactBuoyancy exact(paper);
  double lo = -paper.r2, hi = paper.r2;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (exact.below_plane(mid, 0.0).volume * rho_w > paper.mass ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Scene calm_scene(double duration, double gravity) {
  Scene s = bare_scene(duration);
  s.gravity = GravityConfig{gravity};
  s.water = WaterConfig{};
  s.drag = DragConfig{};
  s.added_mass = AddedMassConfig{};
  s.run.dt = 0.002;
  return s;
}

TEST(DragWorld, PushedFloeSlowsAsQuadraticDragPredicts) {
  // m_t dv/dt = -1/2 rho_w A C_t v^2  =>  v(t) = v0 / (1 + v0 t rho_w A C_t / (2 m_t))
  const double v0 = 1.0;
  Scene s = calm_scene(10.0, g);
  s.floes.place = {floe_at({10, 5, model_equilibrium()}, {v0, 0, 0})};
  World w(s);
  for (const double t : {2.0, 5.0, 10.0}) {
    run_until(w, t);
    const double expected = v0 / (1 + v0 * t * rho_w * area * 0.06 / (2 * m_t));
    const double got = w.floes().velocity[0].x();
    std::printf("[ tow ] t %4.1f s: v %.6f m/s, law %.6f (%+.4f%%)\n", t, got, expected, 100 * (got / expected - 1));
    EXPECT_NEAR(got / expected, 1.0, 1e-4);
  }
}

TEST(DragWorld, FloeMovingAlongItsAxisSlowsWithTheNormalCoefficient) {
  // without gravity (and so without buoyancy) a floe stood on its rim at the surface keeps
  // its place; pushed along its axis it meets C_n
  const double v0 = 0.5;
  Scene s = calm_scene(4.0, 0.0);
  s.floes.place = {floe_at({10, 5, 0}, {v0, 0, 0}, {1, 0, 0})};
  World w(s);
  run_until(w, 4.0);
  const double expected = v0 / (1 + v0 * 4.0 * rho_w * area * 0.6 / (2 * m_t));
  const double got = w.floes().velocity[0].x();
  std::printf("[ tow edge on ] v %.6f m/s, law %.6f (%+.4f%%)\n", got, expected, 100 * (got / expected - 1));
  EXPECT_NEAR(got / expected, 1.0, 1e-4);
}

TEST(DragWorld, SpinningFloeSpinsDownAsTheDerivedLawPredicts) {
  // I dw/dt = -K w^2, K = 1/2 rho_w C 2 pi R^5 / 5 about the normal  =>  w = w0 / (1 + w0 t K / I)
  const double w0 = 2.0, t = 10.0;
  Scene s = calm_scene(t, g);
  s.floes.place = {floe_at({10, 5, model_equilibrium()}, {0, 0, 0}, {0, 0, 1}, false, {0, 0, w0})};
  World w(s);
  run_until(w, t);
  const double k = 0.5 * rho_w * 0.06 * 2 * pi * std::pow(radius, 5) / 5;
  const double expected = w0 / (1 + w0 * t * k / paper.inertia.z());
  const double got = w.floes().angular_velocity[0].z();
  std::printf("[ spin-down normal ] w %.6f rad/s after %.0f s, law %.6f (%+.4f%%)\n", got, t, expected,
              100 * (got / expected - 1));
  EXPECT_NEAR(got / expected, 1.0, 1e-4);
}

TEST(DragWorld, TumblingFloeSlowsAsTheDerivedLawPredicts) {
  // about an in-plane axis K = 1/2 rho_w C 8 R^5 / 15; without gravity nothing else acts
  const double w0 = 2.0, t = 3.0;
  Scene s = calm_scene(t, 0.0);
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 0}, {0, 0, 1}, false, {w0, 0, 0})};
  World w(s);
  run_until(w, t);
  const double k = 0.5 * rho_w * 0.6 * 8 * std::pow(radius, 5) / 15;
  const double expected = w0 / (1 + w0 * t * k / paper.inertia.x());
  const double got = w.floes().angular_velocity[0].x();
  std::printf("[ spin-down in-plane ] w %.6f rad/s after %.0f s, law %.6f (%+.4f%%)\n", got, t, expected,
              100 * (got / expected - 1));
  EXPECT_NEAR(got / expected, 1.0, 1e-4);
}

TEST(DragWorld, FloeRestingOnAnotherGetsNoDrag) {
  // Two floes stacked in water, pushed together: the lower one is fully under, the upper one
  // 78% (2 m / rho_w - V of it), both below the surface, but the upper one has a floe pressed
  // under it. If only the lower one drags, their momentum 2 m_t v falls as
  // v = v0 / (1 + v0 t rho_w A C_t / (4 m_t)); with drag on both, as (2 m_t).
  const ExactBuoyancy exact(paper);
  const double top_volume = 2 * paper.mass / rho_w - paper.volume;
  double lo = -paper.r2, hi = paper.r2;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (exact.below_plane(mid, 0.0).volume > top_volume ? lo : hi) = mid;
  }
  const double z_top = 0.5 * (lo + hi);
  const double v0 = 0.5, t = 3.0;
  Scene s = calm_scene(t, g);
  s.run.dt.reset();
  s.contact = ContactConfig{};
  const double sag = (paper.mass - rho_w * top_volume) * g / s.contact->stiffness;
  s.floes.place = {floe_at({10, 5, z_top - paper.thickness() + sag}, {v0, 0, 0}),
                   floe_at({10, 5, z_top}, {v0, 0, 0})};
  World w(s);
  run_until(w, t);
  const double got = 0.5 * (w.floes().velocity[0].x() + w.floes().velocity[1].x());
  const double one = v0 / (1 + v0 * t * rho_w * area * 0.06 / (4 * m_t));
  const double both = v0 / (1 + v0 * t * rho_w * area * 0.06 / (2 * m_t));
  std::printf("[ covered ] pair speed %.6f m/s: drag on the lower floe only %.6f, on both %.6f\n", got, one, both);
  // the two differ by 12%; the contact springs' rocking leaves far less than 0.2%
  EXPECT_NEAR(got / one, 1.0, 2e-3);
  // the pair stayed stacked
  EXPECT_NEAR(w.floes().position[1].x() - w.floes().position[0].x(), 0.0, 0.01);
}

TEST(DragWorld, LedgerClosesInCalmWaterWithDrag) {
  // a tilted, spinning, moving floe dropped above its equilibrium: buoyancy, gravity and drag
  // trade energy until it settles
  Scene s = calm_scene(10.0, g);
  const double t0 = 0.2;
  s.floes.place = {floe_at({10, 5, model_equilibrium() + 0.03}, {0.3, 0.1, 0}, {std::sin(t0), 0, std::cos(t0)},
                           false, {0.5, 0, 1})};
  World w(s);
  run_until(w, 10.0);
  const EnergyLedger& l = w.ledger();
  std::printf("[ ledger ] work of buoyancy %.4f J, of drag %.4f J, error %.2e of %.4f J flowed\n", l.work_buoyancy,
              l.work_drag, l.relative_error(), l.flowed);
  EXPECT_LT(l.work_drag, 0.0);
  EXPECT_LT(std::abs(l.relative_error()), 1e-4);
}

}  // namespace
}  // namespace pancake
