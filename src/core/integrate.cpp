#include "core/integrate.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "core/parallel.hpp"

namespace pancake {

namespace {

Quat axis_angle(const Vec3& axis_unit, double angle) {
  return Quat(Eigen::AngleAxisd(angle, axis_unit));
}

// the Cayley quaternion times 1 + a²: (1 - a², 2a), a = rotation/4
Quat cayley_unscaled(const Vec3& rotation) {
  const Vec3 a = 0.25 * rotation;
  return Quat(1.0 - a.squaredNorm(), 2.0 * a.x(), 2.0 * a.y(), 2.0 * a.z());
}

// Two floes at a time, one in each lane of packed operations, component by component: the
// integration passes' arithmetic on three-vectors and quaternions, which one floe at a time
// is mostly scalar (Eigen packs only whole pairs of components), in half the operations.
// Each lane is the same IEEE operations, so the bits are those of one floe at a time, and of
// any thread count.
using Lanes = Eigen::Array2d;

// x - x is +0 for a finite x and a NaN for a NaN or an infinity: its bits, ORed over what a
// pass wrote, stay zero exactly while every number is finite (an OR does not wait on the last
// one as a running sum waits on its additions)
inline std::uint64_t nonfinite_bits(double x) { return std::bit_cast<std::uint64_t>(x - x); }

struct Vec3Lanes {
  Lanes x, y, z;
  // floes i and k of an array (k = i fills both lanes)
  [[gnu::always_inline]] static Vec3Lanes load(const Vec3* a, std::size_t i, std::size_t k) {
    return {Lanes(a[i].x(), a[k].x()), Lanes(a[i].y(), a[k].y()), Lanes(a[i].z(), a[k].z())};
  }
  [[gnu::always_inline]] Vec3 lane(int l) const { return {x[l], y[l], z[l]}; }
  [[gnu::always_inline]] Vec3Lanes operator+(const Vec3Lanes& o) const { return {x + o.x, y + o.y, z + o.z}; }
  [[gnu::always_inline]] Vec3Lanes operator-(const Vec3Lanes& o) const { return {x - o.x, y - o.y, z - o.z}; }
  [[gnu::always_inline]] Vec3Lanes operator*(double s) const { return {s * x, s * y, s * z}; }
  [[gnu::always_inline]] Vec3Lanes times(const Vec3& c) const { return {c.x() * x, c.y() * y, c.z() * z}; }  // componentwise
  [[gnu::always_inline]] Vec3Lanes cross(const Vec3Lanes& o) const { return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x}; }
};

struct QuatLanes {
  Lanes x, y, z, w;
  [[gnu::always_inline]] static QuatLanes load(const Quat* q, std::size_t i, std::size_t k) {
    return {Lanes(q[i].x(), q[k].x()), Lanes(q[i].y(), q[k].y()), Lanes(q[i].z(), q[k].z()),
            Lanes(q[i].w(), q[k].w())};
  }
  [[gnu::always_inline]] void store(Quat& q, int l) const { q.coeffs() << x[l], y[l], z[l], w[l]; }
  // q v q*, as Eigen turns a vector: v + 2w (u x v) + u x (2 u x v), u the vector part
  [[gnu::always_inline]] Vec3Lanes rotate(const Vec3Lanes& v) const {
    const Vec3Lanes u{x, y, z};
    const Vec3Lanes uv2 = u.cross(v) * 2.0;
    return v + Vec3Lanes{w * uv2.x, w * uv2.y, w * uv2.z} + u.cross(uv2);
  }
  // q* v q
  [[gnu::always_inline]] Vec3Lanes rotate_back(const Vec3Lanes& v) const { return QuatLanes{-x, -y, -z, w}.rotate(v); }
  // this (a, a vector part) on the right, Hamilton's product
  [[gnu::always_inline]] QuatLanes times(const QuatLanes& c) const {
    return {w * c.x + x * c.w + y * c.z - z * c.y, w * c.y - x * c.z + y * c.w + z * c.x,
            w * c.z + x * c.y - y * c.x + z * c.w, w * c.w - x * c.x - y * c.y - z * c.z};
  }
  [[gnu::always_inline]] Lanes squared_norm() const { return x * x + y * y + z * z + w * w; }
};

// the Cayley quaternion times 1 + a², a = rotation/4, as cayley_unscaled
[[gnu::always_inline]] inline QuatLanes cayley_unscaled(const Vec3Lanes& rotation) {
  const Vec3Lanes a = rotation * 0.25;
  return {2.0 * a.x, 2.0 * a.y, 2.0 * a.z, 1.0 - (a.x * a.x + a.y * a.y + a.z * a.z)};
}

// unit_quaternion_scale of both lanes
[[gnu::always_inline]] inline Lanes unit_quaternion_scales(const Lanes& n2) {
  const Lanes e = n2 - 1.0;
  if ((e.abs() < 0x1p-14).all()) return 1.0 + e * (-0.5 + e * (0.375 - 0.3125 * e));
  return {unit_quaternion_scale(n2[0]), unit_quaternion_scale(n2[1])};
}

// BODY (a braced block) for floes i and k = i + 1 of n, i = 0, 2, 4, ..., on the threads as
// PANCAKE_FOR_EACH_INDEX: `second` says whether there is a floe k (when not, k = i: a lone last
// floe fills both lanes, and its second lane is not stored)
#define PANCAKE_FOR_EACH_PAIR(n, i, k, second, ...)                              \
  PANCAKE_FOR_EACH_INDEX(parallel_loop(n), pancake_pair_, ((n) + 1) / 2, {      \
    const std::size_t i = 2 * pancake_pair_;                                    \
    const bool second = i + 1 < (n);                                            \
    const std::size_t k = second ? i + 1 : i;                                   \
    __VA_ARGS__                                                                 \
  })

// Euler's equations, body frame: I dw/dt = T - w x (I w)
[[gnu::always_inline]] inline Vec3Lanes angular_acceleration(const Vec3Lanes& w, const Vec3Lanes& torque, const Vec3& inertia,
                               const Vec3& inverse_inertia) {
  return (torque - w.cross(w.times(inertia))).times(inverse_inertia);
}

// a fixed floe's velocity and angular velocity, which are zero, put back after a pass that
// changed every floe's; the flags eight at a time (nearly every floe is free)
void restore_fixed(const std::uint8_t* fixed, std::size_t n, Vec3* velocity, Vec3* angular_velocity) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t flags;
    std::memcpy(&flags, fixed + i, sizeof flags);
    if (flags == 0) continue;
    for (std::size_t m = i; m < i + 8; ++m)
      if (fixed[m]) {
        velocity[m].setZero();
        angular_velocity[m].setZero();
      }
  }
  for (; i < n; ++i)
    if (fixed[i]) {
      velocity[i].setZero();
      angular_velocity[i].setZero();
    }
}

// x += dt v for the n floes, over the arrays' numbers in packed pairs (a fixed floe's velocity
// is zero, so its position stays as it is); returns drift's bound on how far a floe moved and
// whether every position is finite
Drift advance_positions(Vec3* position, const Vec3* velocity, std::size_t n, double dt) {
  double* x = position->data();
  const double* v = velocity->data();
  const std::size_t m = 3 * n;
  // blocks of numbers, each with its own largest |dt v| in lanes, reduced over the blocks
  constexpr std::size_t block = 512;
  const std::size_t blocks = (m + block - 1) / block;
  auto advance = [x_ = x, v_ = v, m, dt_ = dt](std::size_t b, std::uint64_t& bits) {
    // the captures in locals: the closure's own copies might alias the stores into x, and
    // were loaded again for each pair
    double* const x = x_;
    const double* const v = v_;
    const double dt = dt_;
    const std::size_t begin = b * block, end = std::min(m, begin + block);
    // (x - x is 0 for a finite x and NaN otherwise: summed, 0 while every position is finite;
    // four sums, one for each pair of an unrolled four, so that the pass does not wait on
    // each addition as it would with one)
    Lanes largest = Lanes::Zero(), watch[4] = {Lanes::Zero(), Lanes::Zero(), Lanes::Zero(), Lanes::Zero()};
    std::size_t j = begin;
    for (; j + 8 <= end; j += 8)
      for (int u = 0; u < 4; ++u) {
        const Lanes d = dt * Lanes::Map(v + j + 2 * u);
        const Lanes moved = Lanes::Map(x + j + 2 * u) + d;
        Lanes::Map(x + j + 2 * u) = moved;
        largest = largest.max(d.abs());
        watch[u] += moved - moved;
      }
    for (; j + 2 <= end; j += 2) {
      const Lanes d = dt * Lanes::Map(v + j);
      const Lanes moved = Lanes::Map(x + j) + d;
      Lanes::Map(x + j) = moved;
      largest = largest.max(d.abs());
      watch[0] += moved - moved;
    }
    const Lanes watched = (watch[0] + watch[1]) + (watch[2] + watch[3]);
    double most = largest.maxCoeff();
    if (j < end) {
      const double d = dt * v[j];
      x[j] += d;
      most = std::max(most, std::abs(d));
      bits |= nonfinite_bits(x[j]);
    }
    bits |= nonfinite_bits(watched[0]) | nonfinite_bits(watched[1]);
    return most;
  };
  double most = 0.0;
  std::uint64_t bits = 0;
  if (parallel_loop(n)) {
#pragma omp parallel for schedule(static) reduction(max : most) reduction(| : bits)
    for (std::size_t b = 0; b < blocks; ++b) most = std::max(most, advance(b, bits));
  } else {
    for (std::size_t b = 0; b < blocks; ++b) most = std::max(most, advance(b, bits));
  }
  // |move| <= sqrt(3) max |component|; the rest of the factor covers the round-off of the
  // products and sums (relative 1e-16), with room to spare
  return {1.75 * most, bits == 0};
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

void predict_velocities(const VelocityPredictor& predict, std::size_t n, std::vector<Vec3>& v, std::vector<Vec3>& w) {
  v.resize(n);
  w.resize(n);
  Vec3* v_out = v.data();
  Vec3* w_out = w.data();
  if (predict.isotropic) {
    PANCAKE_FOR_EACH_INDEX(parallel_loop(n), i, n, { predict(i, v_out[i], w_out[i]); });
    return;
  }
  // the predictor's rotational half kick, operation for operation, in lanes
  const Vec3 inertia = predict.inertia;
  const double h = predict.h;
  const Vec3* angular_velocity = predict.angular_velocity;
  const Vec3* torque = predict.torque;
  const Quat* orientation = predict.orientation;
  PANCAKE_FOR_EACH_PAIR(n, i, k, second, {
    const QuatLanes q = QuatLanes::load(orientation, i, k);
    const Vec3Lanes omega = Vec3Lanes::load(angular_velocity, i, k);
    const Vec3Lanes wb = q.rotate_back(omega);
    const Vec3Lanes t = q.rotate_back(Vec3Lanes::load(torque, i, k));
    const Vec3Lanes r = t - wb.cross(wb.times(inertia));
    const Vec3Lanes alpha{r.x / inertia.x(), r.y / inertia.y(), r.z / inertia.z()};
    const Vec3Lanes predicted = omega + q.rotate(alpha) * h;
    for (std::size_t m = i; m < i + (second ? 2 : 1); ++m) {
      if (predict.fixed[m]) {
        v_out[m].setZero();
        w_out[m].setZero();
      } else {
        v_out[m] = predict.velocity[m] + predict.h_inv_m * predict.force[m];
        w_out[m] = predicted.lane(static_cast<int>(m - i));
      }
    }
  });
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
    // the velocities, forces and torques as flat arrays of 3n numbers: the same operations
    // on each, in packed pairs (floe by floe, a three-vector takes a packed and a scalar
    // operation; BM_Integrate for spheres 27.0 -> 25.3 us); a fixed floe's velocities, which
    // are zero, are put back after
    const double h_inv_i = h / mass.inertia.z();
    double* v = velocity->data();
    double* w = angular_velocity->data();
    const double* f = force->data();
    const double* t = torque->data();
    PANCAKE_FOR_EACH_INDEX(parallel_loop(n), j, 3 * n, {
      v[j] += h_inv_m * f[j];
      w[j] += h_inv_i * t[j];
    });
    restore_fixed(fixed, n, velocity, angular_velocity);
    return;
  }
  if (scheme == RotationScheme::walton_braun) {
    // predictor-corrector on Euler's equations over the half step (body frame), two floes
    // at a time (Vec3Lanes)
    PANCAKE_FOR_EACH_PAIR(n, i, k, second, {
      const QuatLanes q = QuatLanes::load(orientation, i, k);
      const Vec3Lanes w = q.rotate_back(Vec3Lanes::load(angular_velocity, i, k));
      const Vec3Lanes t = q.rotate_back(Vec3Lanes::load(torque, i, k));
      const Vec3Lanes w_pred = w + angular_acceleration(w, t, mass.inertia, inverse_inertia) * h;
      const Vec3Lanes w_mid = (w + w_pred) * 0.5;
      const Vec3Lanes w_new = q.rotate(w + angular_acceleration(w_mid, t, mass.inertia, inverse_inertia) * h);
      if (!fixed[i]) {
        velocity[i] += h_inv_m * force[i];
        angular_velocity[i] = w_new.lane(0);
      }
      if (second && !fixed[i + 1]) {
        velocity[i + 1] += h_inv_m * force[i + 1];
        angular_velocity[i + 1] = w_new.lane(1);
      }
    });
    return;
  }
  // symmetric-split: the world angular momentum takes the torque impulse; each floe on its
  // own, so any thread count gives the same bits
  PANCAKE_FOR_EACH_INDEX(parallel_loop(n), i, n, {
    if (fixed[i]) continue;
    velocity[i] += h_inv_m * force[i];
    const Quat& q = orientation[i];
    const Vec3 w_body = q.conjugate() * angular_velocity[i];
    const Vec3 l_world = q * mass.inertia.cwiseProduct(w_body) + h * torque[i];
    angular_velocity[i] = q * (q.conjugate() * l_world).cwiseQuotient(mass.inertia);
  });
}

bool kick_twice(FloeArrays& floes, const MassModel& mass, double h) {
  if (!mass.isotropic()) throw std::logic_error("kick_twice: the floes are not isotropic");
  // kick's isotropic pass, each number kicked twice (the first result kept in a register)
  const double h_inv_m = h * (1.0 / mass.translational_mass);
  const double h_inv_i = h / mass.inertia.z();
  const std::size_t n = floes.size();
  double* v = floes.velocity.data()->data();
  double* w = floes.angular_velocity.data()->data();
  const double* f = floes.force.data()->data();
  const double* t = floes.torque.data()->data();
  std::uint64_t bits = 0;
  PANCAKE_FOR_EACH_INDEX_OR(parallel_loop(n), j, 3 * n, bits, {
    const double vj = v[j] + h_inv_m * f[j];
    const double wj = w[j] + h_inv_i * t[j];
    const double v_next = vj + h_inv_m * f[j];
    const double w_next = wj + h_inv_i * t[j];
    v[j] = v_next;
    w[j] = w_next;
    bits |= nonfinite_bits(v_next) | nonfinite_bits(w_next);
  });
  restore_fixed(floes.fixed.data(), n, floes.velocity.data(), floes.angular_velocity.data());
  return bits == 0;
}

Drift drift(FloeArrays& floes, const MassModel& mass, RotationScheme scheme, double dt) {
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
    // (the divisions were most of a sphere's step). Two floes at a time (Vec3Lanes), the
    // square root and the division one packed operation each
    // (written out component by component: through QuatLanes, inlined, this pass takes 3%
    // longer in BM_Integrate)
    const double h = 0.25 * dt;
    PANCAKE_FOR_EACH_PAIR(n, i, k, second, {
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
      // |c q| = (1 + a²) |q|, and q is a unit quaternion to round-off: Newton's step for
      // 1/|q| from 1, (3 - |q|²)/2, is 1/|q| to round-off (its error (|q|² - 1)² is far below it)
      // and keeps the norm from drifting; one division, no square root
      const Lanes q2 = qx * qx + qy * qy + qz * qz + qw * qw;
      const Lanes scale = (0.5 * (3.0 - q2)) / (1.0 + (ax * ax + ay * ay + az * az));
      const Lanes ux = px * scale, uy = py * scale, uz = pz * scale, uw = pw * scale;
      if (!fixed[i]) orientation[i].coeffs() << ux[0], uy[0], uz[0], uw[0];
      if (second && !fixed[i + 1]) orientation[i + 1].coeffs() << ux[1], uy[1], uz[1], uw[1];
    });
    return advance_positions(position, velocity, n, dt);
  }
  if (scheme == RotationScheme::walton_braun) {
    // the body-frame angular velocity is carried through the turn, q c(w_body dt) (Euler's
    // equations act in the kicks); the Cayley quaternion's scale 1/(1 + a²) goes with the
    // product's normalisation, which takes no square root or division near unit. Two floes
    // at a time (Vec3Lanes)
    PANCAKE_FOR_EACH_PAIR(n, i, k, second, {
      const QuatLanes q = QuatLanes::load(orientation, i, k);
      const Vec3Lanes w_body = q.rotate_back(Vec3Lanes::load(angular_velocity, i, k));
      const QuatLanes p = q.times(cayley_unscaled(w_body * dt));
      const Lanes scale = unit_quaternion_scales(p.squared_norm());
      const QuatLanes turned{p.x * scale, p.y * scale, p.z * scale, p.w * scale};
      const Vec3Lanes w = turned.rotate(w_body);
      if (!fixed[i]) {
        turned.store(orientation[i], 0);
        angular_velocity[i] = w.lane(0);
      }
      if (second && !fixed[i + 1]) {
        turned.store(orientation[i + 1], 1);
        angular_velocity[i + 1] = w.lane(1);
      }
    });
    return advance_positions(position, velocity, n, dt);
  }
  // symmetric-split: the exact free motion, each floe on its own
  PANCAKE_FOR_EACH_INDEX(parallel_loop(n), i, n, {
    if (fixed[i]) continue;
    Quat& q = orientation[i];
    const Vec3 w_body = q.conjugate() * angular_velocity[i];
    const Vec3 l_world = q * mass.inertia.cwiseProduct(w_body);
    q = free_symmetric_rotation(q, l_world, mass.inertia, dt);
    angular_velocity[i] = q * (q.conjugate() * l_world).cwiseQuotient(mass.inertia);
  });
  return advance_positions(position, velocity, n, dt);
}

}  // namespace pancake
