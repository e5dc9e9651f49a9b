#include "core/effects/drag.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/parallel.hpp"

namespace pancake {

namespace {

// Rotational drag from quadratic drag over the face, a disk of radius R = r1 + r2 (the paper's
// eq 5 is dimensionally a force). Turning about an in-plane axis, the face element at distance
// s from the axis moves normal to the face at w s and feels the pressure 1/2 rho C_in (w s)|w s|
// with lever arm s: M = -1/2 rho C_in w|w| int |s|^3 dA, and with s = R sin(a) over the disk
// int |s|^3 dA = 4 R^5 int_0^{pi/2} sin^3 cos^2 da = 8 R^5 / 15. Spinning about the normal,
// the element at radius r slides along the face at w r and feels the shear 1/2 rho C_n (w r)^2,
// lever arm r: M = -1/2 rho C_n w|w| int r^3 dA = -1/2 rho C_n w|w| 2 pi R^5 / 5. Like the
// paper's force (A = pi R^2 once), the coefficient stands for the whole floe, both faces.
double inplane_face_moment(double r) { return 8.0 * std::pow(r, 5) / 15.0; }
double normal_face_moment(double r) { return 2.0 * std::numbers::pi * std::pow(r, 5) / 5.0; }

}  // namespace

Drag::Drag(const DragConfig& drag, double water_density, const FloeShape& shape, const Wave& wave)
    : drag_(drag), density_(water_density), shape_(shape), wave_(wave) {}

void Drag::apply(const EffectContext& ctx, FloeArrays& floes) {
  const std::size_t n = floes.size();
  // (each floe's set in the loop, on its thread: zero where the effect skips it)
  force_.resize(n);
  moment_.resize(n);
  const double r1 = shape_.r1, r2 = shape_.r2, radius = shape_.outer_radius();
  const double half_rho = 0.5 * density_;
  const double k_inplane = half_rho * drag_.rotation_inplane * inplane_face_moment(radius);
  const double k_normal = half_rho * drag_.rotation_normal * normal_face_moment(radius);
  // an OpenMP region even on one thread (not PANCAKE_FOR_EACH_INDEX): as a plain loop this
  // body compiled to code that took twice as long (the paper scene's first 3 s, one thread;
  // cause not found), and one region a step costs little beside it
#pragma omp parallel for schedule(static) if (n >= parallel_min_floes)
  for (std::size_t i = 0; i < n; ++i) {
    // a floe with another pressed under it is inside a pile, shielded from the water (unless
    // drag.interior = "wetted")
    force_[i] = moment_[i] = Vec3::Zero();
    if (floes.fixed[i] || (drag_.interior == PileDrag::shielded && (*ctx.covered)[i])) continue;
    const Vec3& x = floes.position[i];
    const Quat& q = floes.orientation[i];
    const Vec3 axis = floe_axis(q);
    // partly under water: the floe's lowest point below the surface at its x
    const double lowest = x.z() - r1 * std::sqrt(std::max(0.0, 1.0 - axis.z() * axis.z())) - r2;
    const Wave::Sample surface = ctx.surface ? (*ctx.surface)[i] : wave_.sample(x.x(), ctx.time);
    if (!(lowest < surface.elevation)) continue;

    const Vec3 rel = (*ctx.velocity)[i] - surface.velocity;
    const Vec3 vn = rel.dot(axis) * axis;
    const Vec3 vt = rel - vn;
    const Vec3 f = -half_rho * shape_.face_area * (drag_.normal * vn.norm() * vn + drag_.tangential * vt.norm() * vt);

    const Vec3 w = q.conjugate() * (*ctx.angular_velocity)[i];
    const Vec3 m_body(-k_inplane * w.x() * std::abs(w.x()), -k_inplane * w.y() * std::abs(w.y()),
                      -k_normal * w.z() * std::abs(w.z()));
    const Vec3 m = q * m_body;

    force_[i] = f;
    moment_[i] = m;
    floes.force[i] += f;
    floes.torque[i] += m;
  }
}

double Drag::power(const FloeArrays& floes) const {
  return chunked_sum(std::min(force_.size(), floes.size()), [&](std::size_t i) {
    return force_[i].dot(floes.velocity[i]) + moment_[i].dot(floes.angular_velocity[i]);
  });
}

}  // namespace pancake
