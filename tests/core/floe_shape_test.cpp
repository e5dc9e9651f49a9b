// Mass properties of the sphero-disk against an independent integration over horizontal
// slices (a slice at height z is a disk of radius r1 + sqrt(r2^2 - z^2)).
#include "core/floe_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pancake {
namespace {

struct SliceIntegrals {
  double volume, ixx, izz;
};

// z = r2 sin(t) makes the integrand smooth on [-pi/2, pi/2]; composite Simpson with 4000
// panels is then accurate to ~1e-14 relative
SliceIntegrals integrate_slices(double r1, double r2, double density) {
  constexpr double pi = std::numbers::pi;
  const int n = 4000;
  const double a = -pi / 2, h = pi / n;
  SliceIntegrals s{0, 0, 0};
  for (int i = 0; i <= n; ++i) {
    const double t = a + i * h;
    const double z = r2 * std::sin(t), dz = r2 * std::cos(t);
    const double rho = r1 + r2 * std::cos(t);
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double area = pi * rho * rho;
    s.volume += w * area * dz;
    s.izz += w * (pi * std::pow(rho, 4) / 2.0) * dz;                 // polar moment of the slice
    s.ixx += w * (pi * std::pow(rho, 4) / 4.0 + z * z * area) * dz;  // slice diameter axis + parallel axis
  }
  s.volume *= h / 3;
  s.izz *= density * h / 3;
  s.ixx *= density * h / 3;
  return s;
}

TEST(FloeShape, PaperFloeMatchesSliceIntegration) {
  const FloeShape f = make_floe_shape(1.0, 0.167, 900.0);
  EXPECT_DOUBLE_EQ(f.r2, 0.0835);
  EXPECT_DOUBLE_EQ(f.r1, 0.4165);
  const SliceIntegrals ref = integrate_slices(f.r1, f.r2, 900.0);
  EXPECT_NEAR(f.volume / ref.volume, 1.0, 1e-9);
  EXPECT_NEAR(f.mass / (900.0 * ref.volume), 1.0, 1e-9);
  EXPECT_NEAR(f.inertia.x() / ref.ixx, 1.0, 1e-9);
  EXPECT_NEAR(f.inertia.y() / ref.ixx, 1.0, 1e-9);
  EXPECT_NEAR(f.inertia.z() / ref.izz, 1.0, 1e-9);
}

TEST(FloeShape, ThinAndThickFloesMatchSliceIntegration) {
  for (double ratio : {2.0, 5.0, 20.0, 100.0}) {
    const FloeShape f = make_floe_shape(1.0, 1.0 / ratio, 917.0);
    const SliceIntegrals ref = integrate_slices(f.r1, f.r2, 917.0);
    EXPECT_NEAR(f.volume / ref.volume, 1.0, 1e-9) << "d/h = " << ratio;
    EXPECT_NEAR(f.inertia.x() / ref.ixx, 1.0, 1e-9) << "d/h = " << ratio;
    EXPECT_NEAR(f.inertia.z() / ref.izz, 1.0, 1e-9) << "d/h = " << ratio;
  }
}

TEST(FloeShape, SphereLimit) {
  const double r = 0.3;
  const FloeShape f = make_floe_shape(2 * r, 2 * r, 1000.0);
  EXPECT_EQ(f.r1, 0.0);
  const double m = 1000.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(f.mass / m, 1.0, 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.inertia[k] / (0.4 * m * r * r), 1.0, 1e-12);
}

TEST(FloeShape, NotACylinder) {
  // the rounded rim holds less mass far from the axis than a cylinder of the same d and h
  const FloeShape f = make_floe_shape(1.0, 0.167, 900.0);
  const double cylinder_volume = std::numbers::pi * 0.25 * 0.167;
  EXPECT_LT(f.volume, cylinder_volume);
  EXPECT_GT(f.volume, 0.9 * cylinder_volume);
}

}  // namespace
}  // namespace pancake
