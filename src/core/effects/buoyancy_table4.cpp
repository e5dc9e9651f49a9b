#include "core/effects/buoyancy_table4.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/state.hpp"

namespace pancake {

namespace {

constexpr double pi = std::numbers::pi;

// node coordinate of x in [lo, hi] over n nodes: cell index and fraction
struct Cell {
  int i;
  double f;
};
Cell cell_of(double x, double lo, double hi, int n) {
  const double u = std::clamp((x - lo) / (hi - lo), 0.0, 1.0) * (n - 1);
  const int i = std::min(static_cast<int>(u), n - 2);
  return {i, u - i};
}

}  // namespace

Table4Buoyancy::Table4Buoyancy(const FloeShape& shape, std::array<int, 4> nodes, double max_inclination)
    : shape_(shape), n_(nodes), max_inclination_(max_inclination) {
  // deep enough that the floe is dry or fully under at both ends for every inclination
  max_depth_ = shape.outer_radius() / std::cos(max_inclination) * 1.0001;
  const ExactBuoyancy exact(shape);
  const std::size_t total = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2] * n_[3];
  volume_.assign(total, 0.0);
  moment_x_ = moment_y_ = moment_z_ = volume_;
  for (int l = 0; l < n_[3]; ++l) {
    const double alpha = -max_inclination_ + 2.0 * max_inclination_ * l / (n_[3] - 1);
    // the tangent plane's unit normal for a surface inclined by alpha along x
    const Vec3 normal(-std::sin(alpha), 0.0, std::cos(alpha));
    for (int k = 0; k < n_[2]; ++k) {
      const double azimuth = pi * k / (n_[2] - 1);
      for (int j = 0; j < n_[1]; ++j) {
        const double tilt = 0.5 * pi * j / (n_[1] - 1);
        Vec3 axis(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
        if (axis.dot(normal) < 0.0) axis = -axis;
        const Vec3 in_plane = axis - axis.dot(normal) * normal;
        const double sin_t = in_plane.norm();
        const double plane_tilt = std::atan2(sin_t, axis.dot(normal));
        const Vec3 along = sin_t > 1e-300 ? Vec3(in_plane / sin_t) : Vec3(normal.cross(Vec3::UnitY()).normalized());
        for (int i = 0; i < n_[0]; ++i) {
          const double depth = -max_depth_ + 2.0 * max_depth_ * i / (n_[0] - 1);
          // distance of the centre above the plane along its normal
          const Submerged sub = exact.below_plane(-depth * normal.z(), plane_tilt);
          const Vec3 m = sub.volume * (sub.offset_t * along + sub.offset_n * normal);
          const std::size_t at = index(i, j, k, l);
          volume_[at] = sub.volume;
          moment_x_[at] = m.x();
          moment_y_[at] = m.y();
          moment_z_[at] = m.z();
        }
      }
    }
  }
}

ForceMoment Table4Buoyancy::evaluate(const Vec3& centre, const Quat& orientation, const Wave& wave, double t,
                                     double water_density, double g) const {
  const Wave::Sample surface = wave.sample(centre.x(), t);
  const double depth = surface.elevation - centre.z();
  const double alpha = std::atan(surface.slope);
  // the shape is symmetric under axis -> -axis and the wave under y -> -y: fold both
  Vec3 axis = floe_axis(orientation);
  if (axis.z() < 0.0) axis = -axis;
  const bool mirrored = axis.y() < 0.0;
  const double tilt = std::acos(std::clamp(axis.z(), -1.0, 1.0));
  const double azimuth = std::atan2(std::abs(axis.y()), axis.x());

  const Cell ci = cell_of(depth, -max_depth_, max_depth_, n_[0]);
  const Cell cj = cell_of(tilt, 0.0, 0.5 * pi, n_[1]);
  const Cell ck = cell_of(azimuth, 0.0, pi, n_[2]);
  const Cell cl = cell_of(alpha, -max_inclination_, max_inclination_, n_[3]);
  double v = 0.0, mx = 0.0, my = 0.0, mz = 0.0;
  for (int corner = 0; corner < 16; ++corner) {
    const int a = corner & 1, b = (corner >> 1) & 1, c = (corner >> 2) & 1, d = (corner >> 3) & 1;
    const double w = (a ? ci.f : 1.0 - ci.f) * (b ? cj.f : 1.0 - cj.f) * (c ? ck.f : 1.0 - ck.f) *
                     (d ? cl.f : 1.0 - cl.f);
    const std::size_t at = index(ci.i + a, cj.i + b, ck.i + c, cl.i + d);
    v += w * volume_[at];
    mx += w * moment_x_[at];
    my += w * moment_y_[at];
    mz += w * moment_z_[at];
  }
  ForceMoment fm;
  if (!(v > 0.0)) return fm;
  fm.force = water_density * g * v * Vec3(-surface.slope, 0.0, 1.0);
  const Vec3 arm = Vec3(mx, mirrored ? -my : my, mz) / v;
  fm.moment = arm.cross(fm.force);
  return fm;
}

}  // namespace pancake
