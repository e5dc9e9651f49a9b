#include "core/integrate.hpp"

#include <cmath>
#include <cstdint>

#include "core/parallel.hpp"

namespace pancake {

namespace {

// Euler's equations, body frame: I dw/dt = T - w x (I w)
inline Vec3 angular_acceleration(const Vec3& w, const Vec3& torque, const Vec3& inertia,
                                 const Vec3& inverse_inertia) {
  const Vec3 iw = inertia.cwiseProduct(w);
  return (torque - w.cross(iw)).cwiseProduct(inverse_inertia);
}

Quat axis_angle(const Vec3& axis_unit, double angle) {
  return Quat(Eigen::AngleAxisd(angle, axis_unit));
}

// the Cayley quaternion times 1 + a²: (1 - a², 2a), a = rotation/4
Quat cayley_unscaled(const Vec3& rotation) {
  const Vec3 a = 0.25 * rotation;
  return Quat(1.0 - a.squaredNorm(), 2.0 * a.x(), 2.0 * a.y(), 2.0 * a.z());
}

}  // namespace

Quat cayley_step(const Vec3& body_rotation) {
  // q(n+1) = q(n) (1 + a)/(1 - a) with a = rotation/4 as a pure quaternion
  Quat c = cayley_unscaled(body_rotation);
  const double s = 1.0 / (1.0 + (0.25 * body_rotation).squaredNorm());
  c.coeffs() *= s;
  return c;
}

Quat free_symmetric_rotation(const Quat& q, const Vec3& angular_momentum, const Vec3& inertia,
                             double dt) {
  const double l = angular_momentum.norm();
  if (l == 0.0) return q;
  const double ixx = inertia.x(), izz = inertia.z();
  // spin about the body axis, with L's body-z component (constant in free motion)
  const double lz_body = (q.conjugate() * angular_momentum).z();
  const Quat spin = axis_angle(Vec3::UnitZ(), (1.0 / izz - 1.0 / ixx) * lz_body * dt);
  const Quat precession = axis_angle(angular_momentum / l, l / ixx * dt);
  return (precession * q * spin).normalized();
}

void kick(FloeArrays& floes, const MassModel& mass, RotationScheme scheme, double h) {
  const double inv_m = 1.0 / mass.translational_mass;
  const Vec3 inverse_inertia = mass.inertia.cwiseInverse();
  const std::size_t n = floes.size();
  const double h_inv_m = h * inv_m;
  // the arrays' addresses in locals: Eigen's packet stores may alias anything, so through
  // `floes` every iteration would load them again
  const std::uint8_t* fixed = floes.fixed.data();
  const Vec3* force = floes.force.data();
  const Vec3* torque = floes.torque.data();
  const Quat* orientation = floes.orientation.data();
  Vec3* velocity = floes.velocity.data();
  Vec3* angular_velocity = floes.angular_velocity.data();
  if (mass.isotropic()) {
    const double h_inv_i = h / mass.inertia.z();
    PANCAKE_FOR_EACH_INDEX(parallel_loop(n), i, n, {
      if (fixed[i]) continue;
      velocity[i] += h_inv_m * force[i];
      angular_velocity[i] += h_inv_i * torque[i];
    });
    return;
  }
  // each floe on its own: any thread count gives the same bits
  PANCAKE_FOR_EACH_INDEX(parallel_loop(n), i, n, {
    if (fixed[i]) continue;
    velocity[i] += h_inv_m * force[i];

    const Quat& q = orientation[i];
    if (scheme == RotationScheme::walton_braun) {
      // predictor-corrector on Euler's equations over the half step (body frame)
      const Vec3 w = q.conjugate() * angular_velocity[i];
      const Vec3 t = q.conjugate() * torque[i];
      const Vec3 w_pred = w + h * angular_acceleration(w, t, mass.inertia, inverse_inertia);
      const Vec3 w_new = w + h * angular_acceleration(0.5 * (w + w_pred), t, mass.inertia, inverse_inertia);
      angular_velocity[i] = q * w_new;
    } else {
      // world angular momentum takes the torque impulse
      const Vec3 w_body = q.conjugate() * angular_velocity[i];
      const Vec3 l_world = q * mass.inertia.cwiseProduct(w_body) + h * torque[i];
      angular_velocity[i] = q * (q.conjugate() * l_world).cwiseQuotient(mass.inertia);
    }
  });
}

void drift(FloeArrays& floes, const MassModel& mass, RotationScheme scheme, double dt) {
  const std::size_t n = floes.size();
  const std::uint8_t* fixed = floes.fixed.data();  // in locals, as in kick
  const Vec3* velocity = floes.velocity.data();
  Vec3* angular_velocity = floes.angular_velocity.data();
  Vec3* position = floes.position.data();
  Quat* orientation = floes.orientation.data();
  if (mass.isotropic()) {
    // the angular velocity stays as it is; the orientation turns about it: the Cayley step
    // of the world-frame rotation, on the left (q c(R^T w dt) = c(w dt) q). The Cayley
    // quaternion (1 - a², 2a)/(1 + a²) is a unit one, so its scale can go with the product's
    // normalisation: one square root and one division per floe instead of three divisions
    // (the divisions were most of a sphere's step). Two floes at a time, one in each lane of
    // packed operations, component by component: the product's sixteen multiplications take
    // eight packed ones, with no shuffling within a quaternion, and the square root and the
    // division are one packed each. Each lane is the same IEEE operations, so the bits are
    // those of one floe at a time, and of any thread count
    const std::size_t pairs = (n + 1) / 2;
    const double h = 0.25 * dt;
    PANCAKE_FOR_EACH_INDEX(parallel_loop(n), j, pairs, {
      const std::size_t i = 2 * j;
      const bool second = i + 1 < n;
      const std::size_t k = second ? i + 1 : i;  // a lone last floe fills both lanes
      using Lanes = Eigen::Array2d;
      const double* w0 = angular_velocity[i].data();
      const double* w1 = angular_velocity[k].data();
      const double* q0 = orientation[i].coeffs().data();  // x, y, z, w
      const double* q1 = orientation[k].coeffs().data();
      // a = w dt / 4; the Cayley quaternion times 1 + a²: (1 - a², 2a)
      const Lanes ax = h * Lanes(w0[0], w1[0]), ay = h * Lanes(w0[1], w1[1]), az = h * Lanes(w0[2], w1[2]);
      const Lanes cw = 1.0 - (ax * ax + ay * ay + az * az), cx = 2.0 * ax, cy = 2.0 * ay, cz = 2.0 * az;
      const Lanes qx(q0[0], q1[0]), qy(q0[1], q1[1]), qz(q0[2], q1[2]), qw(q0[3], q1[3]);
      // c q, Hamilton's product
      const Lanes pw = cw * qw - cx * qx - cy * qy - cz * qz;
      const Lanes px = cw * qx + cx * qw + cy * qz - cz * qy;
      const Lanes py = cw * qy - cx * qz + cy * qw + cz * qx;
      const Lanes pz = cw * qz + cx * qy - cy * qx + cz * qw;
      const Lanes scale = 1.0 / (pw * pw + px * px + py * py + pz * pz).sqrt();
      const Lanes ux = px * scale, uy = py * scale, uz = pz * scale, uw = pw * scale;
      if (!fixed[i]) {
        position[i] += dt * velocity[i];
        orientation[i].coeffs() << ux[0], uy[0], uz[0], uw[0];
      }
      if (second && !fixed[i + 1]) {
        position[i + 1] += dt * velocity[i + 1];
        orientation[i + 1].coeffs() << ux[1], uy[1], uz[1], uw[1];
      }
    });
    return;
  }
  PANCAKE_FOR_EACH_INDEX(parallel_loop(n), i, n, {
    if (fixed[i]) continue;
    position[i] += dt * velocity[i];

    Quat& q = orientation[i];
    if (scheme == RotationScheme::walton_braun) {
      // the body-frame angular velocity is carried through the turn; Euler's equations
      // act in the kicks. The Cayley quaternion's scale 1/(1 + a²) goes with the product's
      // normalisation, which takes no square root or division near unit
      const Vec3 w_body = q.conjugate() * angular_velocity[i];
      const Quat p = q * cayley_unscaled(dt * w_body);
      q.coeffs() = p.coeffs() * unit_quaternion_scale(p.coeffs().squaredNorm());
      angular_velocity[i] = q * w_body;
    } else {
      const Vec3 w_body = q.conjugate() * angular_velocity[i];
      const Vec3 l_world = q * mass.inertia.cwiseProduct(w_body);
      q = free_symmetric_rotation(q, l_world, mass.inertia, dt);
      angular_velocity[i] = q * (q.conjugate() * l_world).cwiseQuotient(mass.inertia);
    }
  });
}

}  // namespace pancake
