// Floes across the periodic seam (SPEC §8): y is periodic with the domain's width, and a
// contact between a floe at y ~ 0 and one at y ~ width must act as if they were neighbours.
// The narrowest width the broad phase allows (two floe diameters, two cells across) makes
// every contact near the seam and lets a floe meet its neighbour's image on both sides.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "stability_support.hpp"

namespace pancake::stability {
namespace {

const FloeShape paper = make_floe_shape(paper_d, paper_h, paper_rho);
const double zeta = damping_ratio_for_restitution(paper_e);
constexpr double g = 9.81;
constexpr double energy_tolerance = 1e-3;  // SPEC §5's goal at the default step
constexpr double peak_band = 0.03;         // as in impacts_test.cpp

TEST(Seam, HeadOnAcrossTheSeamAt5MetresPerSecond) {
  // two floes closing at 5 m/s along y, meeting exactly on the seam y = 0 = width
  const double v = 5.0, width = 8.75;
  Scene s = contact_scene(paper_e, paper_mu, 0.2);
  s.domain.width = width;
  s.floes.place = {floe_at({10, width - 0.5 - 0.0025, 0}, {0, 0.5 * v, 0}),
                   floe_at({10, 0.5 + 0.0025, 0}, {0, -0.5 * v, 0})};
  World w(s);
  Watch watch(w);
  watch.run_until(0.2);
  watch.print("head-on across the seam 5 m/s");
  watch.expect_sound("across the seam");
  // 1-DOF rim to rim, m* = m/2, as mid-domain (impacts_test.cpp)
  const double damped = damped_peak_overlap(v, 0.5 * paper.mass, paper_k, zeta);
  std::printf("    peak overlap %.5f m: damped 1-DOF %.5f m (%+.2f%%)\n", watch.max_overlap, damped,
              100 * (watch.max_overlap / damped - 1));
  EXPECT_NEAR(watch.max_overlap / damped, 1.0, peak_band);
  // they bounced back across the seam at the scene's restitution: floe 0 now moves -y
  EXPECT_NEAR(-w.floes().velocity[0].y() / (0.5 * paper_e * v), 1.0, 0.01);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GE(w.floes().position[i].y(), 0.0);
    EXPECT_LT(w.floes().position[i].y(), width);
  }
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

// Twelve floes in a domain 2 diameters wide (the narrowest allowed), flat, with random
// velocities up to 3 m/s mostly across (y) and spins up to 3 rad/s, no gravity: they cross
// the seam many times and collide with each other and with images of each other.
Scene narrow_crowd(double vmax) {
  Scene s = contact_scene(paper_e, paper_mu, 1.0);
  s.domain.width = 2.0 * paper_d;
  s.domain.length = 20.0;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // a 6 x 2 grid of sites 1.2 m apart in x and 1.0 m in y (one diameter, across the seam
  // too), the second row staggered by 0.6 m in x so that neighbours across rows are
  // sqrt(0.6^2 + 1) = 1.17 m apart; each floe jittered by up to 5 cm in x: no overlaps
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 2; ++j) {
      const Vec3d x{8.0 + 1.2 * i + 0.6 * j + 0.05 * u(rng), 0.5 * paper_d + j * paper_d, 0};
      const Vec3d v{0.3 * vmax * u(rng), vmax * (u(rng) > 0 ? 1.0 : -1.0) * (0.5 + 0.5 * std::abs(u(rng))), 0};
      s.floes.place.push_back(floe_at(x, v, {0, 0, 1}, false, {0, 0, 3.0 * u(rng)}));
    }
  return s;
}

double kinetic(const Scene& s) {
  double k0 = 0.0;
  for (const FloePlacement& p : s.floes.place)
    k0 += 0.5 * paper.mass * v3(p.velocity).squaredNorm() + 0.5 * paper.inertia.z() * std::pow(p.angular_velocity[2], 2);
  return k0;
}

TEST(Seam, CrowdInTheNarrowestPeriodicDomain) {
  const Scene s = narrow_crowd(3.0);
  const double width = s.domain.width;
  World w(s);
  Watch watch(w);
  std::size_t crossings = 0;
  std::vector<double> last_y;
  for (std::size_t i = 0; i < w.floes().size(); ++i) last_y.push_back(w.floes().position[i].y());
  while (w.time() < 1.0 - 0.5 * w.dt() && watch.finite) {
    watch.step();
    for (std::size_t i = 0; i < w.floes().size(); ++i) {
      if (std::abs(w.floes().position[i].y() - last_y[i]) > 0.5 * width) ++crossings;
      last_y[i] = w.floes().position[i].y();
    }
  }
  watch.print("crowd in a 2 m periodic domain");
  watch.expect_sound("narrow periodic crowd");
  std::printf("    %zu seam crossings; largest overlap %.5f m\n", crossings, watch.max_overlap);
  EXPECT_GE(crossings, 4u) << "the floes did not cross the seam";
  // Bound: any pair's approach speed is at most the sum of the two largest speeds, and no
  // speed exceeds the one the total kinetic energy allows a single floe:
  // v <= sqrt(2 K0 / m). The worst rim-to-rim collision is 1-DOF with m* = m/2 at most
  // (rotation only lowers it), so delta <= 2 v sqrt(m/(2k)), undamped. Looser than the
  // others since it must hold for any pairing.
  const double v_bound = std::sqrt(2 * kinetic(s) / paper.mass);
  const double bound = undamped_peak_overlap(2 * v_bound, 0.5 * paper.mass, paper_k);
  std::printf("    energy speed bound %.3f m/s, overlap bound %.5f m\n", v_bound, bound);
  EXPECT_LT(watch.max_speed, v_bound);
  EXPECT_LT(watch.max_overlap, bound);
  EXPECT_GT(watch.max_overlap, 0.0);
}

// friction slips in most of the collisions: -2.5e-4 of the 4115 J flowed at the default dt
TEST(Seam, CrowdInTheNarrowestPeriodicDomainBalancesEnergy) {
  World w(narrow_crowd(3.0));
  Watch watch(w);
  watch.run_until(1.0);
  watch.print("crowd in a 2 m periodic domain, energy");
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

// three floes tilted 2, 1, 3 degrees (Stack.ThreeNearParallelFloesSettleFlat), stacked
// coaxially on a fixed base with their centres alternately 1 mm on either side of y = y0,
// each 2 mm above the one below
Scene seam_stack(double y0, double width) {
  Scene s = contact_scene(paper_e, paper_mu, 4.0);
  s.domain.width = width;
  s.gravity = GravityConfig{g};
  s.floes.place = {floe_at({10, y0, 0}, {0, 0, 0}, {0, 0, 1}, true)};
  const double tilts[3] = {2, 1, 3}, azimuth[3] = {0, 120, 240};
  double top = paper.r2;
  for (int j = 0; j < 3; ++j) {
    const double t = tilts[j] * M_PI / 180, a = azimuth[j] * M_PI / 180;
    const double half = paper.r1 * std::sin(t) + paper.r2;
    const double z = top + 0.002 + half;
    s.floes.place.push_back(floe_at({10, y0 + (j % 2 ? 0.001 : -0.001), z}, {0, 0, 0},
                                    {std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t)}));
    top = z + half;
  }
  return s;
}

TEST(Seam, StackAcrossTheSeamSettlesAsInMidDomain) {
  // the stack on the seam (y0 = 0: every other centre wraps to width - 0.001) and the same
  // stack in mid-domain must do the same thing: face-to-face manifolds across the seam
  const double width = 4.0;
  const int n = 3;
  World seam(seam_stack(0.0, width));
  World mid(seam_stack(0.5 * width, width));
  Watch watch(seam);
  Watch watch_mid(mid);
  double worst = 0.0;  // largest difference in position between the two, m
  while (seam.time() < 4.0 - 0.5 * seam.dt() && watch.finite) {
    watch.step();
    watch_mid.step();
    for (std::size_t i = 0; i < seam.floes().size(); ++i) {
      Vec3 d = seam.floes().position[i] - mid.floes().position[i];
      d.y() -= 0.5 * width;
      d.y() -= width * std::round(d.y() / width);
      worst = std::max(worst, d.norm());
    }
  }
  watch.print("stack across the seam");
  watch.expect_sound("stack across the seam");
  watch_mid.expect_sound("stack mid-domain");
  // the two differ only by the rounding of y +- width (1 ulp of 4 m = 9e-16 m per wrap),
  // which a settling stack does not amplify past 1e-9 m in 4 s (a chaotic pile would; this
  // one comes to rest)
  std::printf("    largest position difference from the mid-domain stack %.3e m\n", worst);
  EXPECT_LT(worst, 1e-9);
  // settled at the static overlaps (piles_test.cpp: 3% band), flat, slower than 1e-2 m/s
  // (the bar of Stack.ThreeNearParallelFloesSettleFlat)
  for (int j = 1; j <= n; ++j) {
    const double expected = (n - j + 1) * paper.mass * g / paper_k;
    const double got = paper_h - core_distance(seam, j - 1, j);
    EXPECT_NEAR(got / expected, 1.0, 0.03) << "contact under floe " << j;
    EXPECT_GT(floe_axis(seam.floes().orientation[j]).z(), std::cos(1e-2));
    EXPECT_LT(seam.floes().velocity[j].norm(), 1e-2);
  }
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

}  // namespace
}  // namespace pancake::stability
