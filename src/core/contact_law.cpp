#include "core/contact_law.hpp"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <map>

namespace pancake {

namespace {

struct Rebound {
  double restitution;
  double duration;
};

// delta'' = -delta - 2 zeta delta' with delta(0) = 0, delta'(0) = 1 (omega_0 = 1, v_0 = 1),
// until the force delta + 2 zeta delta' reaches zero; RK4 with the end located by
// interpolation. Step 1e-4: the result is good to ~1e-9, far inside the 1% asked.
Rebound solve_rebound(double zeta) {
  double x = 0.0, v = 1.0, t = 0.0;
  const double h = 1e-4;
  auto acc = [zeta](double xx, double vv) { return -xx - 2.0 * zeta * vv; };
  auto force = [zeta](double xx, double vv) { return xx + 2.0 * zeta * vv; };
  double f = force(x, v);
  for (int i = 0; i < 10000000; ++i) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const double fn = force(xn, vn);
    if (fn <= 0.0 || xn <= 0.0) {
      // the force (or the overlap) crosses zero inside this step
      const double s = (fn <= 0.0) ? f / (f - fn) : x / (x - xn);
      return {-(v + s * (vn - v)), t + s * h};
    }
    x = xn;
    v = vn;
    f = fn;
    t += h;
  }
  throw std::runtime_error("restitution calibration: the collision did not end");
}

}  // namespace

double restitution_for_damping_ratio(double zeta) {
  if (zeta <= 0.0) return 1.0;
  return solve_rebound(zeta).restitution;
}

double contact_duration_for_damping_ratio(double zeta) {
  if (zeta <= 0.0) return std::acos(-1.0);
  return solve_rebound(zeta).duration;
}

double damping_ratio_for_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("restitution must be in (0, 1]");
  if (e == 1.0) return 0.0;
  // a scene asks for one or two values: remember them
  static std::mutex mutex;
  static std::map<double, double> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(e); it != cache.end()) return it->second;

  // restitution falls monotonically with zeta; bracket, then bisect
  double lo = 0.0, hi = 1.0;
  while (restitution_for_damping_ratio(hi) > e) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e6) throw std::runtime_error("restitution calibration: no damping gives e = " + std::to_string(e));
  }
  for (int i = 0; i < 60 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_damping_ratio(mid) > e ? lo : hi) = mid;
  }
  const double zeta = 0.5 * (lo + hi);
  cache[e] = zeta;
  return zeta;
}

double ContactLaw::viscosity(double m_eff) const {
  return 2.0 * damping_ratio * std::sqrt(stiffness_n * m_eff);
}

TangentialForce tangential_spring_force(const ContactLaw& law, const Vec3& n, double normal_force,
                                        const Vec3& step_velocity, double dt, double part,
                                        Vec3& tangential) {
  TangentialForce out;
  const double kt = law.stiffness_t;
  if (!(kt > 0.0)) {
    tangential.setZero();
    return out;
  }
  // keep the stored tangential force in the current tangent plane, with its magnitude (a new
  // contact's is zero and stays so: its two square roots are skipped)
  const double old_sq = tangential.squaredNorm();
  if (old_sq > 0.0) {
    // scaled back by |T| / |T - (T.n) n| = 1 / sqrt(1 - x), x = (T.n)² / |T|²: the contact's
    // normal turns little in a step, so x is tiny, and there the series 1 + x/2 + 3x²/8 is
    // that to round-off (its next term, 5x³/16, is below 2^-55 for x < 2^-18); else the two
    // square roots
    const double along = tangential.dot(n);
    tangential -= along * n;
    const double x = along * along / old_sq;
    if (x < 0x1p-18) {
      tangential *= 1.0 + x * (0.5 + 0.375 * x);
    } else {
      const double in_plane = tangential.norm();
      if (in_plane > 0.0) tangential *= std::sqrt(old_sq) / in_plane;
    }
  }

  // the spring stretches by the tangential displacement over the step just taken; a new
  // contact has existed for `part` of it: only that much stretch counts (a contact that no
  // longer presses, normal_force 0, lets its spring go, and the loss is booked)
  const Vec3 displacement = dt * (step_velocity - step_velocity.dot(n) * n);
  const Vec3 stretch = part * displacement;
  // an elastic-perfectly-plastic slider: a cap that shrank (the normal force fell) first
  // brings the spring down to it; then the step's stretch loads the spring, and what goes
  // past the cap slides at the cap.
  // (compared as squares: the magnitudes' square roots are needed only where the cap acts)
  const double cap = law.friction * normal_force;
  const double cap_sq = cap * cap;
  const Vec3 applied = tangential;  // the force of the last step, turned with the contact
  if (tangential.squaredNorm() > cap_sq) {
    tangential *= cap / tangential.norm();
    out.slipping = true;
  }
  tangential -= kt * stretch;
  if (tangential.squaredNorm() > cap_sq) {
    tangential *= cap / tangential.norm();
    out.slipping = true;
    out.sliding = true;
  }
  if (out.slipping || part < 1.0) {
    // The pair of forces +-T does work T . (dt u_t) on the floes over the step's tangential
    // displacement (all of it: the kicks apply this step's force over the whole half step,
    // even to a contact that began inside it), with T at the middle of the step,
    // (last + this) / 2, as the kicks apply it; what the spring does not keep of that work
    // is lost to friction. A spring that neither slid nor shrank keeps all of it (the same
    // sum is then exactly zero), so only slipping steps book a loss, and the booking is
    // second order in dt. A spring that began inside the step stores only the stretch since
    // then, k_t/2 |part d|^2 of the k_t/2 part |d|^2 the kick does on it: the difference,
    // k_t/2 part (1 - part) |d|^2 = O(dt^2) once per contact, is booked here too.
    out.friction_loss = -0.5 * (applied + tangential).dot(displacement) -
                        (tangential.squaredNorm() - applied.squaredNorm()) / (2.0 * kt);
  }
  out.energy = tangential.squaredNorm() / (2.0 * kt);
  out.force = tangential;
  return out;
}

TwistMoment twist_spring_moment(const ContactLaw& law, double r1, double cap, double spin, double dt,
                                double part, double& moment) {
  TwistMoment out;
  const double k = 0.5 * law.stiffness_t * r1 * r1;
  if (!(k > 0.0)) {
    moment = 0.0;
    return out;
  }
  const double turn = dt * spin;
  const double applied = moment;
  bool slipping = false;
  moment = std::clamp(moment, -cap, cap);
  slipping = moment != applied;
  const double loaded = moment - k * part * turn;
  moment = std::clamp(loaded, -cap, cap);
  slipping = slipping || moment != loaded;
  if (slipping || part < 1.0)
    out.friction_loss = -0.5 * (applied + moment) * turn - (moment * moment - applied * applied) / (2.0 * k);
  out.energy = moment * moment / (2.0 * k);
  out.moment = moment;
  return out;
}

}  // namespace pancake
