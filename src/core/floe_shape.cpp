#include "core/floe_shape.hpp"

#include <cmath>
#include <numbers>

namespace pancake {

double sphero_disk_volume(double r1, double r2) {
  constexpr double pi = std::numbers::pi;
  // cylinder pi r1^2 (2 r2) + half torus: half-disk of area pi r2^2 / 2 whose centroid,
  // r1 + 4 r2 / (3 pi) from the axis, sweeps a circle
  return 2.0 * pi * r1 * r1 * r2 + pi * pi * r1 * r2 * r2 + 4.0 / 3.0 * pi * r2 * r2 * r2;
}

FloeShape make_floe_shape(double diameter, double thickness, double density) {
  constexpr double pi = std::numbers::pi;
  FloeShape s;
  s.r2 = 0.5 * thickness;
  s.r1 = 0.5 * diameter - s.r2;
  s.density = density;
  const double r1 = s.r1, r2 = s.r2;

  s.volume = sphero_disk_volume(r1, r2);
  s.mass = density * s.volume;

  // rim: points (rho, z) = (r1 + r cos(phi), r sin(phi)), r in [0, r2], phi in [-pi/2, pi/2],
  // dV = 2 pi rho r dr dphi. Integrals of cos^n(phi) over the half circle: pi, 2, pi/2, 4/3.
  const double r1_2 = r1 * r1, r2_2 = r2 * r2, r2_4 = r2_2 * r2_2;
  // integral of rho^2 dV
  const double rho2_cyl = pi * r1_2 * r1_2 * r2;  // 2 pi r2 * r1^4 / 4 * 2
  const double rho2_rim = 2.0 * pi *
                          (pi * r1_2 * r1 * r2_2 / 2.0 + 2.0 * r1_2 * r2_2 * r2 +
                           3.0 * pi * r1 * r2_4 / 8.0 + 4.0 * r2_4 * r2 / 15.0);
  // integral of z^2 dV
  const double z2_cyl = pi * r1_2 * (2.0 * r2_2 * r2 / 3.0);
  const double z2_rim = 2.0 * pi * (pi * r1 * r2_4 / 8.0 + 2.0 * r2_4 * r2 / 15.0);

  const double izz = density * (rho2_cyl + rho2_rim);
  const double ixx = 0.5 * izz + density * (z2_cyl + z2_rim);  // axisymmetry: int y^2 = int rho^2 / 2
  // a sphere (r1 = 0) is isotropic: the same moment about every axis, to the bit, so that
  // the integration can tell (MassModel::isotropic)
  s.inertia = r1 > 0.0 ? Vec3(ixx, ixx, izz) : Vec3(izz, izz, izz);

  s.face_area = pi * (r1 + r2) * (r1 + r2);
  s.waterline_area = s.face_area;
  return s;
}

}  // namespace pancake
