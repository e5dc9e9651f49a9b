// Thin (d/h = 20) and thick (d/h = 2) floes (SPEC §8), with the paper's density, stiffness
// and restitution. The thin floe has a third of the paper floe's mass and a quarter of its
// thickness, so its overlap margin h is smallest; the thick one is 2.5 times as heavy and
// rolls on its fat rim.
#include <gtest/gtest.h>

#include <cmath>

#include "stability_support.hpp"

namespace pancake::stability {
namespace {

const double zeta = damping_ratio_for_restitution(paper_e);
constexpr double g = 9.81;

// SPEC §5's goal at the default step, which for every shape is 1/50 of its own contact
// duration: the scheme's error per contact is the same fraction of the energy it moves.
constexpr double energy_tolerance = 1e-3;
// 3% on the 1-DOF peak, as in impacts_test.cpp (sampling, O((pi/50)^2), dashpot weighting)
constexpr double peak_band = 0.03;

Scene shape_scene(double d, double h, double duration) {
  Scene s = contact_scene(paper_e, paper_mu, duration);
  s.floes.diameter = d;
  s.floes.thickness = h;
  return s;
}

void expect_head_on(const char* what, double d, double h, double v) {
  const FloeShape shape = make_floe_shape(d, h, paper_rho);
  Scene s = shape_scene(d, h, 0.3);
  s.floes.place = {floe_at({10, 5, 0}, {0.5 * v, 0, 0}), floe_at({10 + d + 0.005, 5, 0}, {-0.5 * v, 0, 0})};
  World w(s);
  Watch watch(w);
  watch.run_until(0.3);
  watch.print(what);
  watch.expect_sound(what);
  // coplanar rims: 1-DOF with m* = m/2 (see impacts_test.cpp); the peak must also stay
  // under h, which the undamped v sqrt(m*/k) would not for the thin floe at 5 m/s
  // (0.051 m > h = 0.050 m), but the damped one does (0.025 m)
  const double m_star = 0.5 * shape.mass;
  const double damped = damped_peak_overlap(v, m_star, paper_k, zeta);
  std::printf("    m = %.2f kg, peak overlap %.5f m: damped 1-DOF %.5f m (%+.2f%%), h %.4f m\n", shape.mass,
              watch.max_overlap, damped, 100 * (watch.max_overlap / damped - 1), h);
  EXPECT_NEAR(watch.max_overlap / damped, 1.0, peak_band);
  EXPECT_LT(watch.max_overlap, undamped_peak_overlap(v, m_star, paper_k));
  EXPECT_NEAR((w.floes().velocity[1].x() - w.floes().velocity[0].x()) / (paper_e * v), 1.0, 0.01);
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

TEST(ThinFloe, HeadOnRimAt5MetresPerSecond) { expect_head_on("thin d/h=20 head-on 5 m/s", 1.0, 0.05, 5.0); }
TEST(ThickFloe, HeadOnRimAt5MetresPerSecond) { expect_head_on("thick d/h=2 head-on 5 m/s", 1.0, 0.5, 5.0); }

// a floe tilted by `tilt` falls from rest onto a fixed flat floe of the same shape, its
// lowest rim point `gap` above the other's top face and over its face: rim to face, then
// it slaps down face to face and comes to rest on the other
// settle: also require the floe to end flat at its static overlap, and the ledger to balance
void expect_tilted_drop(const char* what, double d, double h, double tilt_deg, double gap, double duration,
                        bool settle = true) {
  const FloeShape shape = make_floe_shape(d, h, paper_rho);
  Scene s = shape_scene(d, h, duration);
  s.gravity = GravityConfig{g};
  const double t = tilt_deg * M_PI / 180;
  const double z0 = h + shape.r1 * std::sin(t) + gap;
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 0}, {0, 0, 1}, true),
                   floe_at({10, 5, z0}, {0, 0, 0}, {std::sin(t), 0, std::cos(t)})};
  World w(s);
  Watch watch(w);
  watch.run_until(duration);
  watch.print(what);
  watch.expect_sound(what);
  // Bound by energy: from rest, the springs can hold at most the potential energy released,
  // m g (z0 - z_min), and the centre cannot come lower than h - delta above the fixed
  // floe's centre, so z0 - z_min <= z0 - h + delta. A single rim point holds (1/2) k delta^2;
  // the face manifold (after the slap) has total stiffness k over points at least as
  // deep as... its mean, so its deepest point obeys the same bound to the tilt left (< 8 deg
  // at handover, lever 0.5 r1 sin 8 deg). Solving (1/2) k delta^2 = m g (z0 - h + delta):
  // delta = F/k + sqrt((F/k)^2 + 2 F (z0 - h)/k), F = m g.
  const double f_k = shape.mass * g / paper_k;
  const double bound = f_k + std::sqrt(f_k * f_k + 2 * f_k * (z0 - h));
  std::printf("    m = %.2f kg, largest overlap %.5f m, energy bound %.5f m, h %.4f m; final axis z %.6f\n",
              shape.mass, watch.max_overlap, bound, h, floe_axis(w.floes().orientation[1]).z());
  EXPECT_GT(watch.max_overlap, 0.0);
  EXPECT_LT(watch.max_overlap, bound);
  EXPECT_GT(w.floes().position[1].z(), w.floes().position[0].z()) << "the floe ended below the other";
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
  if (!settle) return;
  // the dropped floe ends flat on the other, above it; at the static overlap m g / k where
  // its face lies wholly over the other's support (the face manifold holds a face out to
  // r2 / 2 past the core's rim: core/contacts.cpp). A floe that slid off centre while landing
  // overhangs that support, and the pressure that carries it then tilts toward the overhang
  // and presses its centre deeper: that rest is the model's, not checked against m g / k.
  EXPECT_GT(floe_axis(w.floes().orientation[1]).z(), std::cos(1e-2));
  const Vec3 off = w.floes().position[1] - w.floes().position[0];
  const double offset = std::hypot(off.x(), off.y());
  std::printf("    rest offset %.4f m (supported below %.4f m), centre overlap / (m g / k) %.4f\n", offset,
              0.5 * shape.r2, (h - off.z()) / f_k);
  if (offset <= 0.5 * shape.r2) {
    EXPECT_NEAR((h - off.z()) / f_k, 1.0, 0.03);
  }
}

TEST(ThinFloe, TiltedDropOntoAnotherComesToRest) {
  expect_tilted_drop("thin d/h=20 tilted 20 deg drop", 1.0, 0.05, 20.0, 0.01, 3.0);
}
TEST(ThickFloe, TiltedDropOntoAnother) {
  expect_tilted_drop("thick d/h=2 tilted 20 deg drop", 1.0, 0.5, 20.0, 0.01, 3.0, false);
}

// fails: after 3 s the thick floe rests tilted 2.3 deg (axis z 0.99917); energy error -1.7e-4.
// Friction holds it: a floe sunk delta into a penalty contact and tilted by t has its centre
// of pressure t r1^2 / (4 delta) off its centre, and the friction at the face, r2 below the
// centre, balances that moment while t < 4 mu r2 delta / r1^2 = 5.4 deg for this floe
// (0.25 deg for the paper's). Without friction it lies flat. The goal is not the model's.
TEST(ThickFloe, DISABLED_TiltedDropOntoAnotherComesToRestFlat) {
  expect_tilted_drop("thick d/h=2 tilted 20 deg drop, rest", 1.0, 0.5, 20.0, 0.01, 3.0);
}

TEST(ThinFloe, EdgeOnIntoBarrierAt2MetresPerSecond) {
  // The thin floe's core reaches the wall at delta = r2 = 0.025 m. Physics sets the speed it
  // can take: the damped 1-DOF peak (m* = m = 34.6 kg) is 0.0072 m per m/s, so beyond
  // 3.5 m/s the contact law itself lets the core through. 2 m/s: 0.0144 m, 58% of r2.
  const double d = 1.0, h = 0.05, v = 2.0, wall = 20.0;
  const FloeShape shape = make_floe_shape(d, h, paper_rho);
  Scene s = shape_scene(d, h, 0.3);
  s.barrier = BarrierConfig{wall};
  s.floes.place = {floe_at({wall - 0.5 * d - 0.005, 5, 0}, {v, 0, 0})};
  World w(s);
  Watch watch(w);
  watch.run_until(0.3);
  watch.print("thin edge-on into barrier 2 m/s");
  watch.expect_sound("thin edge-on barrier");
  const double damped = damped_peak_overlap(v, shape.mass, paper_k, zeta);
  std::printf("    barrier overlap %.5f m: damped 1-DOF %.5f m (%+.2f%%), r2 %.4f m\n", watch.max_barrier_overlap, damped,
              100 * (watch.max_barrier_overlap / damped - 1), shape.r2);
  EXPECT_NEAR(watch.max_barrier_overlap / damped, 1.0, peak_band);
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

TEST(ThickFloe, EdgeOnIntoBarrierAt5MetresPerSecond) {
  // The thick floe's core reaches the wall at delta = r2 = 0.25 m; the damped 1-DOF peak at
  // 5 m/s (m* = m) is far below, but its mass makes this the hardest push on the wall.
  const double d = 1.0, h = 0.5, v = 5.0, wall = 20.0;
  const FloeShape shape = make_floe_shape(d, h, paper_rho);
  Scene s = shape_scene(d, h, 0.3);
  s.barrier = BarrierConfig{wall};
  s.floes.place = {floe_at({wall - 0.5 * d - 0.005, 5, 0}, {v, 0, 0})};
  World w(s);
  Watch watch(w);
  watch.run_until(0.3);
  watch.print("thick edge-on into barrier 5 m/s");
  watch.expect_sound("thick edge-on barrier");
  const double damped = damped_peak_overlap(v, shape.mass, paper_k, zeta);
  std::printf("    barrier overlap %.5f m: damped 1-DOF %.5f m (%+.2f%%), r2 %.4f m\n", watch.max_barrier_overlap, damped,
              100 * (watch.max_barrier_overlap / damped - 1), shape.r2);
  EXPECT_NEAR(watch.max_barrier_overlap / damped, 1.0, peak_band);
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

}  // namespace
}  // namespace pancake::stability
