// Buoyancy: the exact evaluator against closed forms (flat cut, sphere cap), symmetry and an
// independent brute-force integration; the table against the exact evaluator; the tangent-plane
// model against the curved-surface reference; and floating floes in whole simulations (the
// equilibrium Archimedes gives, heave and pitch periods, righting).
#include "core/effects/buoyancy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/scene_builders.hpp"

namespace pancake {
namespace {

using testing::bare_scene;
using testing::floe_at;
using testing::run_until;

constexpr double pi = std::numbers::pi;
constexpr double rho_w = 1010.0, g = 9.81;
const FloeShape paper = make_floe_shape(1.0, 0.167, 900.0);

// A flat floe cut by the horizontal plane z = -h (body frame): the slices below are disks of
// radius r1 + sqrt(r2^2 - z^2), so with u = -z, V = pi int_h^r2 (r1 + s)^2 du, s = sqrt(r2^2 - u^2),
// and the first moment along the axis is -pi int_h^r2 u (r1 + s)^2 du.
struct FlatCut {
  double volume, moment_z;
};

FlatCut flat_cut(double r1, double r2, double h) {
  if (h >= r2) return {0.0, 0.0};
  if (h <= -r2) return {sphero_disk_volume(r1, r2), 0.0};
  const double s = std::sqrt(r2 * r2 - h * h);
  const double int_s = pi * r2 * r2 / 4.0 - (h * s / 2.0 + r2 * r2 / 2.0 * std::asin(h / r2));
  const double int_s2 = r2 * r2 * (r2 - h) - (r2 * r2 * r2 - h * h * h) / 3.0;
  const double int_us = s * s * s / 3.0;
  const double int_us2 = (r2 * r2 - h * h) * (r2 * r2 - h * h) / 4.0;
  return {pi * (r1 * r1 * (r2 - h) + 2.0 * r1 * int_s + int_s2),
          -pi * (r1 * r1 * (r2 * r2 - h * h) / 2.0 + 2.0 * r1 * int_us + int_us2)};
}

// centre height above the water of a flat floe floating freely: V_sub(h) = m / rho_w, by
// bisection on the closed form
double flat_equilibrium(const FloeShape& f, double water_density) {
  const double target = f.mass / water_density;
  double lo = -f.r2, hi = f.r2;  // V falls from full to empty
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (flat_cut(f.r1, f.r2, mid).volume > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// horizontal section of a flat floe at body height z
double section_radius(const FloeShape& f, double z) { return f.r1 + std::sqrt(f.r2 * f.r2 - z * z); }

// Independent brute force: lines along the plane normal N through a midpoint grid on the
// plane through the centre; each meets the floe in the interval where the distance to the core
// disk is at most r2 (a convex function of the line parameter: golden section for its minimum,
// bisection for the ends), clipped below the plane.
Submerged brute_force(const FloeShape& f, double h, double tilt, int n) {
  const Vec3 normal(std::sin(tilt), 0.0, std::cos(tilt)), along(-std::cos(tilt), 0.0, std::sin(tilt));
  const double r = f.outer_radius();
  auto dist = [&](const Vec3& p) {
    const double rho = std::hypot(p.x(), p.y());
    return rho <= f.r1 ? std::abs(p.z()) : std::hypot(p.z(), rho - f.r1);
  };
  double v = 0.0, mt = 0.0, mn = 0.0;
  const double cell = 2.0 * r / n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double xi = -r + (i + 0.5) * cell, psi = -r + (j + 0.5) * cell;
      const Vec3 p0 = xi * along + psi * Vec3::UnitY();
      auto d = [&](double l) { return dist(p0 + l * normal) - f.r2; };
      double a = -r, b = r;
      for (int it = 0; it < 60; ++it) {
        const double m1 = b - 0.618033988749895 * (b - a), m2 = a + 0.618033988749895 * (b - a);
        if (d(m1) < d(m2))
          b = m2;
        else
          a = m1;
      }
      const double lmin = 0.5 * (a + b);
      if (d(lmin) > 0.0) continue;
      auto root = [&](double out, double in) {
        for (int it = 0; it < 45; ++it) {
          const double m = 0.5 * (out + in);
          (d(m) > 0.0 ? out : in) = m;
        }
        return 0.5 * (out + in);
      };
      const double lo = root(-r, lmin), hi = std::min(root(r, lmin), -h);
      if (hi <= lo) continue;
      const double len = (hi - lo) * cell * cell;
      v += len;
      mt += xi * len;
      mn += 0.5 * (hi * hi - lo * lo) * cell * cell;
    }
  }
  return {v, v > 0 ? mt / v : 0.0, v > 0 ? mn / v : 0.0};
}

TEST(BuoyancyExact, EmptyAboveAndFullBelowTheFloe) {
  const ExactBuoyancy exact(paper);
  for (const double tilt : {0.0, 0.3, 1.0, pi / 2}) {
    const double extent = paper.r1 * std::sin(tilt) + paper.r2;
    EXPECT_EQ(exact.below_plane(extent, tilt).volume, 0.0);
    EXPECT_EQ(exact.below_plane(-extent, tilt).volume, paper.volume);
    // just inside the ends: V changes at the rate of the plane's section, at most pi R^2
    const double depth = 1e-6, bound = pi * paper.outer_radius() * paper.outer_radius() * depth;
    const double sliver = exact.below_plane(extent - depth, tilt).volume;
    EXPECT_GT(sliver, 0.0);
    EXPECT_LT(sliver, bound);
    EXPECT_LT(paper.volume - exact.below_plane(-extent + depth, tilt).volume, bound);
  }
}

TEST(BuoyancyExact, FlatFloeMatchesTheClosedForm) {
  const ExactBuoyancy exact(paper);
  double worst = 0.0;
  for (double h = -0.083; h < 0.0835; h += 0.0041) {
    const FlatCut ref = flat_cut(paper.r1, paper.r2, h);
    const Submerged s = exact.below_plane(h, 0.0);
    worst = std::max(worst, std::abs(s.volume - ref.volume) / paper.volume);
    worst = std::max(worst, std::abs(s.volume * s.offset_n - ref.moment_z) / (paper.volume * paper.r2));
    EXPECT_NEAR(s.offset_t, 0.0, 1e-14);
  }
  std::printf("[ flat cut ] worst error %.2e of the full volume (and its moment)\n", worst);
  // quadrature split at every kink of the integrand: near rounding
  EXPECT_LT(worst, 1e-12);
}

TEST(BuoyancyExact, SphereLimitGivesTheSphericalCap) {
  // r1 = 0: a cap of height d = R - h, V = pi d^2 (3R - d) / 3, centroid 3 (2R - d)^2 / (4 (3R - d))
  // from the centre, whatever the tilt
  const FloeShape sphere = make_floe_shape(0.5, 0.5, 900.0);
  const ExactBuoyancy exact(sphere);
  const double r = sphere.r2;
  for (const double tilt : {0.0, 0.4, 1.1, pi / 2}) {
    for (const double h : {-0.2, -0.05, 0.1, 0.2}) {
      const double d = r - h;
      const double v = pi * d * d * (3 * r - d) / 3;
      const double centroid = 3 * (2 * r - d) * (2 * r - d) / (4 * (3 * r - d));
      const Submerged s = exact.below_plane(h, tilt);
      EXPECT_NEAR(s.volume / v, 1.0, 1e-10) << "tilt " << tilt << " h " << h;
      EXPECT_NEAR(s.offset_n / -centroid, 1.0, 1e-10) << "tilt " << tilt << " h " << h;
      EXPECT_NEAR(s.offset_t / r, 0.0, 1e-10);
    }
  }
}

TEST(BuoyancyExact, BelowAndAboveAddUpToTheFloe) {
  // the part above the plane at h is, by the floe's point symmetry, the part below at -h:
  // V(h) + V(-h) = V and, the floe's first moment being zero, V offset is even in h
  const ExactBuoyancy exact(paper);
  double worst = 0.0;
  for (const double tilt : {0.01, 0.2, 0.7, 1.2, pi / 2}) {
    for (double h = -0.55; h < 0.55; h += 0.0137) {
      const Submerged a = exact.below_plane(h, tilt), b = exact.below_plane(-h, tilt);
      worst = std::max(worst, std::abs(a.volume + b.volume - paper.volume) / paper.volume);
      const double scale = paper.volume * paper.outer_radius();
      worst = std::max(worst, std::abs(a.volume * a.offset_t - b.volume * b.offset_t) / scale);
      worst = std::max(worst, std::abs(a.volume * a.offset_n - b.volume * b.offset_n) / scale);
    }
  }
  std::printf("[ symmetry ] worst error %.2e\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(BuoyancyExact, TiltedCutsMatchBruteForceIntegration) {
  // the brute force's midpoint rule over the floe's silhouette converges like n^-3/2; its own
  // error is measured on the flat cut (closed form) and bounds the comparison (edge on, the
  // lines would run along the flat faces: a jump, which the rule does not resolve)
  const ExactBuoyancy exact(paper);
  const int n = 240;
  const FlatCut flat = flat_cut(paper.r1, paper.r2, -0.02);
  const Submerged bf_flat = brute_force(paper, -0.02, 0.0, n);
  const double own = std::max(std::abs(bf_flat.volume - flat.volume) / paper.volume,
                              std::abs(bf_flat.volume * bf_flat.offset_n - flat.moment_z) /
                                  (paper.volume * paper.outer_radius()));
  std::printf("[ brute force ] own error on the flat cut %.2e\n", own);
  ASSERT_LT(own, 1e-3);
  const struct {
    double h, tilt;
  } cases[] = {{-0.05, 0.3}, {0.02, 0.8}, {-0.2, 1.2}, {0.1, 1.45}};
  for (const auto& c : cases) {
    const Submerged e = exact.below_plane(c.h, c.tilt), b = brute_force(paper, c.h, c.tilt, n);
    const double scale = paper.volume * paper.outer_radius();
    const double dv = std::abs(e.volume - b.volume) / paper.volume;
    const double dm = std::max(std::abs(e.volume * e.offset_t - b.volume * b.offset_t),
                               std::abs(e.volume * e.offset_n - b.volume * b.offset_n)) / scale;
    std::printf("[ brute force ] h %+.3f tilt %.3f: V %.6f vs %.6f (%.1e), moments %.1e\n", c.h, c.tilt,
                e.volume, b.volume, dv, dm);
    EXPECT_LT(dv, 3.0 * own + 1e-5);
    EXPECT_LT(dm, 3.0 * own + 1e-5);
  }
}

// worst table error against the exact evaluator, relative to the full floe's volume (the
// force scale) and its moment scale V R, on a grid that falls between the table's nodes
struct TableError {
  double volume = 0.0, moment = 0.0;
};

struct ExactSamples {
  std::vector<double> h, tilt;
  std::vector<Submerged> exact;
};

ExactSamples exact_samples(const FloeShape& f, int n_h, int n_tilt) {
  const ExactBuoyancy exact(f);
  ExactSamples s;
  for (int j = 0; j < n_tilt; ++j) {
    const double tilt = 0.5 * pi * (j + 0.37) / n_tilt;
    const double extent = f.r1 * std::sin(tilt) + f.r2;
    for (int i = 0; i < n_h; ++i) {
      const double h = extent * (-1.0 + 2.0 * (i + 0.5) / n_h);
      s.h.push_back(h);
      s.tilt.push_back(tilt);
      s.exact.push_back(exact.below_plane(h, tilt));
    }
  }
  return s;
}

TableError table_error(const FloeShape& f, const TableBuoyancy& table, const ExactSamples& s) {
  TableError e;
  for (std::size_t k = 0; k < s.h.size(); ++k) {
    const Submerged a = s.exact[k], b = table.below_plane(s.h[k], s.tilt[k]);
    e.volume = std::max(e.volume, std::abs(a.volume - b.volume) / f.volume);
    const double dm = std::max(std::abs(a.volume * a.offset_t - b.volume * b.offset_t),
                               std::abs(a.volume * a.offset_n - b.volume * b.offset_n));
    e.moment = std::max(e.moment, dm / (f.volume * f.outer_radius()));
  }
  return e;
}

TEST(BuoyancyTable, Table64x64IsWithinOnePermille) {
  const ExactSamples samples = exact_samples(paper, 397, 101);
  const TableBuoyancy table(paper, 64, 64);
  const TableError e = table_error(paper, table, samples);
  std::printf("[ table 64x64 ] worst error: volume %.2e of V, moment %.2e of V R\n", e.volume, e.moment);
  EXPECT_LT(e.volume, 1e-3);
  EXPECT_LT(e.moment, 1e-3);
}

TEST(BuoyancyTable, DefaultTableIsWithinATenthOfAPermille) {
  // the scene's default resolution: a third-order interpolant at twice 64x64's nodes per axis
  // should bring 64x64's worst error (2.1e-4 of V) down by about 2^2..2^3 (the order measured
  // below is 2 to 3), to 3e-5..5e-5; 1e-4 leaves room for the kinks that hold the order to 2
  const auto res = WaterConfig{}.table_resolution;
  const ExactSamples samples = exact_samples(paper, 397, 101);
  const TableBuoyancy table(paper, res[0], res[1]);
  const TableError e = table_error(paper, table, samples);
  std::printf("[ table %dx%d ] worst error: volume %.2e of V, moment %.2e of V R\n", res[0], res[1], e.volume,
              e.moment);
  EXPECT_LT(e.volume, 1e-4);
  EXPECT_LT(e.moment, 1e-4);
}

TEST(BuoyancyTable, ErrorFallsWithResolution) {
  const ExactSamples samples = exact_samples(paper, 199, 53);
  double previous = 0.0;
  std::vector<double> errors;
  for (const int n : {16, 32, 64, 128}) {
    const TableError e = table_error(paper, TableBuoyancy(paper, n, n), samples);
    errors.push_back(e.volume);
    if (previous > 0.0)
      std::printf("[ table %3dx%-3d ] volume error %.2e, moment error %.2e, order %.2f\n", n, n, e.volume,
                  e.moment, std::log2(previous / e.volume));
    else
      std::printf("[ table %3dx%-3d ] volume error %.2e, moment error %.2e\n", n, n, e.volume, e.moment);
    previous = e.volume;
  }
  for (std::size_t k = 1; k < errors.size(); ++k) EXPECT_LT(errors[k], errors[k - 1]);
  // Catmull-Rom is third order on smooth data; the cuts' kinks (flat faces met at grazing
  // angles near tilt 0) hold it to about two
  EXPECT_GT(std::log2(errors.front() / errors.back()) / 3.0, 1.5);
}

TEST(BuoyancyTangentPlane, AgreesWithTheCurvedReferenceInCalmWater) {
  // with a flat surface the tangent plane is the surface: the two must agree to quadrature
  const ExactBuoyancy exact(paper);
  const Wave calm{0.0, 100.0, g};
  const double scale = rho_w * g * paper.volume;
  for (const double tilt : {0.0, 0.3, 1.0, pi / 2}) {
    const Quat q(Eigen::AngleAxisd(tilt, Vec3(0.3, 1.0, 0.0).normalized()));
    for (const double z : {-0.1, -0.03, 0.05}) {
      const Vec3 c(3.0, 1.0, z);
      const ForceMoment a = buoyancy_tangent_plane(exact, c, q, calm, 0.0, rho_w, g);
      const ForceMoment b = buoyancy_curved_reference(paper, c, q, calm, 0.0, rho_w, g);
      EXPECT_LT((a.force - b.force).norm() / scale, 1e-8) << "tilt " << tilt << " z " << z;
      EXPECT_LT((a.moment - b.moment).norm() / (scale * paper.outer_radius()), 1e-8) << "tilt " << tilt;
    }
  }
}

TEST(BuoyancyTangentPlane, CurvedSurfaceAddsTheCurvatureTermUnderCrestAndTrough) {
  // Under a crest or trough the true surface lies below its tangent plane by eta0 k^2 x^2 / 2:
  // the curved buoyancy differs by -rho_w g eta0 k^2/2 int x^2 dA over the waterplane
  // = -rho_w g eta0 k^2/2 pi R_wl^4 / 4, to the next order in k x (below 1%).
  const ExactBuoyancy exact(paper);
  const Wave wave{3.5, 100.0, g};
  const double z_body = 0.06;  // waterline above the floe centre
  const double r_wl = section_radius(paper, z_body);
  for (const double x : {0.0, 50.0}) {
    const double eta0 = wave.elevation(x, 0.0);
    const Vec3 c(x, 0.0, eta0 - z_body);
    const ForceMoment tangent = buoyancy_tangent_plane(exact, c, Quat::Identity(), wave, 0.0, rho_w, g);
    const ForceMoment curved = buoyancy_curved_reference(paper, c, Quat::Identity(), wave, 0.0, rho_w, g);
    const double expected = -rho_w * g * eta0 * wave.k() * wave.k() / 2.0 * pi * std::pow(r_wl, 4) / 4.0;
    const double got = curved.force.z() - tangent.force.z();
    std::printf("[ curvature ] eta0 %+.2f m: curved - tangent plane %.4f N, expected %.4f N (%.2e of the force)\n",
                eta0, got, expected, got / tangent.force.z());
    EXPECT_NEAR(got / expected, 1.0, 0.01);
  }
}

TEST(BuoyancyTangentPlane, SmallTiltRightingMomentIsTheMetacentricOne) {
  // about the centre G, a small tilt t gives M = -rho_w g (I_wp - V_sub (z_G - z_B)) t with
  // I_wp = pi R_wl^4 / 4 the waterplane's second moment (GM = BM - BG)
  const ExactBuoyancy exact(paper);
  const Wave calm{0.0, 100.0, g};
  const double z_eq = flat_equilibrium(paper, rho_w);
  const FlatCut cut = flat_cut(paper.r1, paper.r2, z_eq);
  const double r_wl = section_radius(paper, -z_eq);
  const double stiffness = rho_w * g * (pi * std::pow(r_wl, 4) / 4.0 + cut.moment_z);
  const double t = 1e-3;
  const Quat q(Eigen::AngleAxisd(t, Vec3::UnitY()));
  const ForceMoment fm = buoyancy_tangent_plane(exact, Vec3(0, 0, z_eq), q, calm, 0.0, rho_w, g);
  std::printf("[ righting ] stiffness %.4f N m/rad, measured %.4f\n", stiffness, -fm.moment.y() / t);
  // the next order is t^2 relative
  EXPECT_NEAR(-fm.moment.y() / t / stiffness, 1.0, 1e-5);
}

// a floe in calm water under gravity, with water effects as asked
Scene calm_scene(double duration, bool drag) {
  Scene s = bare_scene(duration);
  s.gravity = GravityConfig{g};
  s.water = WaterConfig{};
  if (drag) s.drag = DragConfig{};
  s.added_mass = AddedMassConfig{};
  return s;
}

// upward crossings of a level, linearly interpolated
struct Crossings {
  std::vector<double> times;
  double prev_t = 0.0, prev_v = 0.0;
  bool started = false;
  void add(double t, double v) {
    if (started && prev_v < 0.0 && v >= 0.0) times.push_back(prev_t + (t - prev_t) * (-prev_v) / (v - prev_v));
    prev_t = t;
    prev_v = v;
    started = true;
  }
  double period() const { return (times.back() - times.front()) / (times.size() - 1); }
};

TEST(BuoyancyWorld, FloeSettlesAtArchimedesHeight) {
  // dropped with its centre at the still water level, it heaves down and back; quadratic drag
  // damps the heave only slowly (the amplitude falls like 1/t), so the height is the mean over
  // whole heave periods after a minute
  const double z_eq = flat_equilibrium(paper, rho_w);
  const double r_wl = section_radius(paper, -z_eq);
  const double period = 2 * pi * std::sqrt(1.15 * paper.mass / (rho_w * g * pi * r_wl * r_wl));
  Scene s = calm_scene(70.0, true);
  s.run.dt = 0.005;
  s.floes.place = {floe_at({10, 5, 0})};
  World w(s);
  run_until(w, 60.0);
  double sum = 0.0;
  int n = 0;
  while (w.time() < 60.0 + 10 * period) {
    w.step();
    sum += w.floes().position[0].z();
    ++n;
  }
  const double mean = sum / n;
  std::printf("[ settle ] mean height %.6f m, Archimedes %.6f m (%+.2e m)\n", mean, z_eq, mean - z_eq);
  EXPECT_NEAR(mean, z_eq, 1e-4);
}

TEST(BuoyancyWorld, SmallHeaveHasTheHydrostaticPeriod) {
  // T = 2 pi sqrt((1 + C_m) m / (rho_w g A_wl)), A_wl the section at the waterline
  const double z_eq = flat_equilibrium(paper, rho_w);
  const double r_wl = section_radius(paper, -z_eq);
  const double expected = 2 * pi * std::sqrt(1.15 * paper.mass / (rho_w * g * pi * r_wl * r_wl));
  Scene s = calm_scene(10 * expected, false);
  s.run.dt = 0.002;
  s.floes.place = {floe_at({10, 5, z_eq + 5e-4})};
  World w(s);
  Crossings up;
  while (w.time() < 10 * expected) {
    w.step();
    up.add(w.time(), w.floes().position[0].z() - z_eq);
  }
  ASSERT_GE(up.times.size(), 5u);
  std::printf("[ heave ] period %.5f s, hydrostatic %.5f s (%+.3f%%)\n", up.period(), expected,
              100 * (up.period() / expected - 1));
  EXPECT_NEAR(up.period() / expected, 1.0, 0.01);
}

TEST(BuoyancyWorld, SmallPitchHasTheMetacentricPeriod) {
  // T = 2 pi sqrt(Ixx / K), K = rho_w g (I_wp - V_sub (z_G - z_B)); no added inertia in rotation
  const double z_eq = flat_equilibrium(paper, rho_w);
  const FlatCut cut = flat_cut(paper.r1, paper.r2, z_eq);
  const double r_wl = section_radius(paper, -z_eq);
  const double stiffness = rho_w * g * (pi * std::pow(r_wl, 4) / 4.0 + cut.moment_z);
  const double expected = 2 * pi * std::sqrt(paper.inertia.x() / stiffness);
  const double t0 = 0.01;
  Scene s = calm_scene(10 * expected, false);
  s.run.dt = 0.002;
  s.floes.place = {floe_at({10, 5, z_eq}, {0, 0, 0}, {std::sin(t0), 0, std::cos(t0)})};
  World w(s);
  Crossings up;
  while (w.time() < 10 * expected) {
    w.step();
    up.add(w.time(), floe_axis(w.floes().orientation[0]).x());
  }
  ASSERT_GE(up.times.size(), 5u);
  std::printf("[ pitch ] period %.5f s, metacentric %.5f s (%+.3f%%); waterplane alone %.5f s\n", up.period(),
              expected, 100 * (up.period() / expected - 1),
              2 * pi * std::sqrt(paper.inertia.x() / (rho_w * g * pi * std::pow(r_wl, 4) / 4.0)));
  EXPECT_NEAR(up.period() / expected, 1.0, 0.02);
}

TEST(BuoyancyWorld, TiltedFloeRightsItself) {
  const double t0 = 30.0 * pi / 180.0;
  const double z_eq = flat_equilibrium(paper, rho_w);
  Scene s = calm_scene(20.0, true);
  s.floes.place = {floe_at({10, 5, z_eq}, {0, 0, 0}, {std::sin(t0), 0, std::cos(t0)})};
  World w(s);
  double worst = 0.0, late = 0.0;
  while (w.time() < 20.0) {
    w.step();
    const double tilt = std::acos(std::min(1.0, floe_axis(w.floes().orientation[0]).z()));
    worst = std::max(worst, tilt);
    if (w.time() > 15.0) late = std::max(late, tilt);
  }
  std::printf("[ righting ] largest tilt %.2f deg, over the last 5 s %.2f deg\n", worst * 180 / pi, late * 180 / pi);
  EXPECT_LE(worst, t0 + 1e-9);
  EXPECT_LT(late, 3.0 * pi / 180.0);
}

}  // namespace
}  // namespace pancake
