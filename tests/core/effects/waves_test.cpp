// Waves: deep-water dispersion and the surface, slope and water velocity at known phases; a
// floe in the paper's wave heaves with the surface and drifts with it, and its drift speed
// against the wave height beside the surface Stokes drift.
#include "core/effects/waves.hpp"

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
constexpr double g = 9.81;

TEST(Waves, DeepWaterDispersion) {
  const Wave w{3.5, 100.0, g};
  EXPECT_DOUBLE_EQ(w.k(), 2 * pi / 100.0);
  EXPECT_NEAR(w.omega() * w.omega(), g * w.k(), 1e-14);
  // the paper's "wave period sqrt(2 pi L / g) was 8 s"
  EXPECT_NEAR(w.period(), std::sqrt(2 * pi * 100.0 / g), 1e-12);
  EXPECT_NEAR(w.period(), 8.0, 0.01);
  // the crest travels at the phase speed sqrt(g / k)
  const double c = std::sqrt(g / w.k());
  EXPECT_NEAR(w.elevation(10.0 + c * 3.0, 3.0), w.elevation(10.0, 0.0), 1e-12);
}

TEST(Waves, SurfaceSlopeAndVelocityAtKnownPhases) {
  const Wave w{4.0, 100.0, g};
  const double a = 2.0, u = a * w.omega();
  // crest (phase 0): eta = a, flat, water forward at a w
  EXPECT_DOUBLE_EQ(w.elevation(0, 0), a);
  EXPECT_NEAR(w.slope(0, 0), 0.0, 1e-15);
  EXPECT_NEAR((w.velocity(0, 0) - Vec3(u, 0, 0)).norm(), 0.0, 1e-15);
  // a quarter wavelength on (phase pi/2): level, steepest down, water rising at a w
  EXPECT_NEAR(w.elevation(25, 0), 0.0, 1e-15);
  EXPECT_NEAR(w.slope(25, 0), -a * w.k(), 1e-15);
  EXPECT_NEAR((w.velocity(25, 0) - Vec3(0, 0, u)).norm(), 0.0, 1e-15);
  // trough (phase pi): eta = -a, water backward
  EXPECT_NEAR(w.elevation(50, 0), -a, 1e-14);
  EXPECT_NEAR((w.velocity(50, 0) - Vec3(-u, 0, 0)).norm(), 0.0, 1e-14);
  // a quarter period later the crest has moved a quarter wavelength
  EXPECT_NEAR(w.elevation(25, w.period() / 4), a, 1e-14);
}

TEST(Waves, SlopeAndVerticalVelocityAreTheSurfacesDerivatives) {
  // d eta/dx = slope, and the linear kinematic condition d eta/dt = W at the surface
  const Wave w{3.5, 100.0, g};
  const double d = 1e-5;
  for (const double x : {3.0, 31.0, 77.0}) {
    for (const double t : {0.0, 1.7, 5.2}) {
      EXPECT_NEAR((w.elevation(x + d, t) - w.elevation(x - d, t)) / (2 * d), w.slope(x, t), 1e-9);
      EXPECT_NEAR((w.elevation(x, t + d) - w.elevation(x, t - d)) / (2 * d), w.velocity(x, t).z(), 1e-9);
    }
  }
}

TEST(Waves, CalmWaterIsStill) {
  const Wave w{0.0, 100.0, g};
  EXPECT_EQ(w.elevation(12, 3), 0.0);
  EXPECT_EQ(w.slope(12, 3), 0.0);
  EXPECT_EQ(w.velocity(12, 3).norm(), 0.0);
}

// the paper's floe in the paper's wave, starting on the surface with the water's velocity
struct WaveRun {
  double drift = 0.0;      // m/s, mean x velocity over the measured periods
  double amplitude = 0.0;  // m, half the mean crest-to-trough heave per period
};

WaveRun floe_in_wave(double height, int transient_periods, int periods) {
  const Wave wave{height, 100.0, g};
  const FloeShape paper = make_floe_shape(1.0, 0.167, 900.0);
  const ExactBuoyancy exact(paper);
  double lo = -paper.r2, hi = paper.r2;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (exact.below_plane(mid, 0.0).volume * 1010.0 > paper.mass ? lo : hi) = mid;
  }
  const double z_eq = 0.5 * (lo + hi);

  Scene s = bare_scene((transient_periods + periods) * wave.period());
  s.gravity = GravityConfig{g};
  s.water = WaterConfig{};
  s.waves = WavesConfig{height, 100.0};
  s.drag = DragConfig{};
  s.added_mass = AddedMassConfig{};
  s.run.dt = 0.005;
  const double x0 = 10.0;
  const Vec3 u = wave.velocity(x0, 0.0);
  s.floes.place = {floe_at({x0, 5, wave.elevation(x0, 0.0) + z_eq}, {u.x(), 0, u.z()}, {-wave.slope(x0, 0.0), 0, 1})};
  World w(s);
  const double t0 = transient_periods * wave.period();
  run_until(w, t0);
  const double x_start = w.floes().position[0].x();
  WaveRun r;
  for (int p = 1; p <= periods; ++p) {
    double z_min = 1e9, z_max = -1e9;
    while (w.time() < t0 + p * wave.period() - 0.5 * w.dt()) {
      w.step();
      z_min = std::min(z_min, w.floes().position[0].z());
      z_max = std::max(z_max, w.floes().position[0].z());
    }
    r.amplitude += 0.5 * (z_max - z_min) / periods;
  }
  r.drift = (w.floes().position[0].x() - x_start) / (w.time() - t0);
  return r;
}

TEST(WavesFloe, FloeHeavesWithTheSurfaceAndDriftsWithTheWave) {
  // the heave's natural period (0.85 s) is far below the wave's (8 s): the floe follows the
  // surface, amplified by 1 / (1 - (w / w_n)^2) = 1.01
  const WaveRun r = floe_in_wave(3.5, 2, 3);
  std::printf("[ wave ] heave amplitude %.4f m for a = 1.75 m (ratio %.4f), drift %.4f m/s\n", r.amplitude,
              r.amplitude / 1.75, r.drift);
  EXPECT_NEAR(r.amplitude / 1.75, 1.0, 0.05);
  EXPECT_GT(r.drift, 0.0);
}

TEST(WavesFloe, DriftSpeedAgainstWaveHeight) {
  // Measured, not forced to agree: the surface Stokes drift a^2 k w is the water's; the floe's
  // drift is what the slope force and drag make of its orbit. With pressure rho_w g (eta - z)
  // the vertical water acceleration is not in the buoyancy, and a floe with 2 cm of freeboard
  // cannot follow the trough's upward acceleration a w^2 once m a w^2 exceeds its reserve
  // rho_w g (V - V_sub): past H = 3.9 m (and in part from 3 m) it is washed over, tumbles
  // unrighted while under, and drifts erratically, even backward over a while. The means over
  // 10 and over 50 periods show how unsteady.
  std::printf("[ drift ]  H (m)  floe drift, 10 periods  50 periods (m/s)  Stokes a^2 k w (m/s)\n");
  for (const double h : {3.0, 3.5, 4.0, 4.5, 5.0}) {
    const Wave wave{h, 100.0, g};
    const double a = 0.5 * h, stokes = a * a * wave.k() * wave.omega();
    const WaveRun short_run = floe_in_wave(h, 2, 10), long_run = floe_in_wave(h, 2, 50);
    std::printf("[ drift ]  %4.1f   %8.4f               %8.4f            %8.4f\n", h, short_run.drift, long_run.drift,
                stokes);
    EXPECT_TRUE(std::isfinite(short_run.drift));
    EXPECT_TRUE(std::isfinite(long_run.drift));
  }
}

}  // namespace
}  // namespace pancake
