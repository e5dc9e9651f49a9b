#include "core/face_contact.hpp"

#include <cmath>
#include <numbers>

namespace pancake {

const FaceQuadrature& face_quadrature() {
  static const FaceQuadrature q = [] {
    FaceQuadrature f;
    // 2/3 (1/2)^2 + 1/3 = 1/2: the unit disk's integral of r^2 over its area
    for (int i = 0; i < FaceQuadrature::count; ++i) {
      const bool inner = i < FaceQuadrature::inner;
      const int m = inner ? FaceQuadrature::inner : FaceQuadrature::rim;
      const int j = inner ? i : i - FaceQuadrature::inner;
      // the inner ring half a step round from the rim's points
      const double t = 2.0 * std::numbers::pi * (j + (inner ? 0.5 : 0.0)) / m;
      const double r = inner ? 0.5 : 1.0;
      f.x[i] = r * std::cos(t);
      f.y[i] = r * std::sin(t);
      f.weight[i] = (inner ? 2.0 / 3.0 : 1.0 / 3.0) / m;
    }
    return f;
  }();
  return q;
}

}  // namespace pancake

namespace pancake {

namespace {

// the band of m_z (the mean axis' vertical part) where the manifold turns from one floe's
// points to the other's: faces within 30 degrees of vertical
constexpr double beta_band = 0.5;

// a face point in the band of the other floe's window
struct FacePoint {
  int i;        // its quadrature point
  double dchi;  // d chi / d(distance from the other's axis), 1/m
};

}  // namespace

FaceManifold floe_face_manifold(const Vec3& ca, const Eigen::Matrix3d& ra, const Vec3& cb,
                                const Eigen::Matrix3d& rb, double r1, double r2,
                                const ContactGeometry& g, double k_n, double face_weight) {
  // The upper floe's points press on the lower floe's face: U_b (b's points against a's
  // face) where b is above a along the mean axis, U_a below, blended by beta(m_z) where the
  // faces stand near vertical:
  //   U_face = (1 - beta) U_a + beta U_b,  beta = smoothstep((m_z + e) / 2e),
  // with its couple -(U_b - U_a) dbeta/dm_z dm_z/d(turn). A point counts by its window chi
  // over the other's face: fully within the core's rim, not at all from half of r2 beyond
  // it, smoothly between; each side's springs share k by chi:
  //   U_side = (k/2) sum w chi delta+^2 / sum w chi,
  // so a flat stack has stiffness k however far the faces overlap, and a floe on a tilted
  // floe feels the slope (its forces follow the lower face's normal). (The rounded rim holds
  // a flat face pressed by a floe's weight out to about half of r2 beyond the core: there
  // sqrt(u^2 + z^2) - z = u^2 / 2z, at z = 2 r2 - delta, reaches the static delta = m g / k
  // for paper floes.)
  FaceManifold m;
  const FaceQuadrature& q = face_quadrature();
  const double reach = 2.0 * r2;
  const double window = 0.5 * r2;
  const Vec3 a1 = r1 * ra.col(0), a2 = r1 * ra.col(1), a_axis = ra.col(2);
  const Vec3 b1 = r1 * rb.col(0), b2 = r1 * rb.col(1), b_axis = rb.col(2);
  const Vec3 sum_axis = a_axis + g.sign_ab * b_axis;
  const double len = sum_axis.norm();
  const double mz = g.side_m * sum_axis.z() / len;
  double beta = 1.0, dbeta = 0.0;
  {
    const double t = (mz + beta_band) / (2.0 * beta_band);
    if (t <= 0.0) {
      beta = 0.0;
    } else if (t < 1.0) {
      beta = t * t * (3.0 - 2.0 * t);
      dbeta = 6.0 * t * (1.0 - t) / (2.0 * beta_band);
    }
  }
  std::array<FacePoint, FaceQuadrature::count> pts;
  // The window's square root and division are needed only for points in its band: a point
  // whose squared distance from the other's axis is clearly past the band's outer edge is
  // out (t <= 0), one clearly inside its inner edge is wholly in (t >= 1). "Clearly" is a
  // relative margin of 1e-12, far above the round-off of the test it replaces, so every
  // point takes the branch it would take through rho and t: the same bits.
  const double outer = r1 + window;
  const double outer2 = outer * outer * (1.0 + 1e-12);
  const double inner = outer - window * (1.0 + 1e-12);
  const double inner2 = inner > 0.0 ? inner * inner * (1.0 - 1e-12) : -1.0;
  // one side: the points of a disk (centre, in-plane axes) against the face of `other`
  auto side = [&](const Vec3& centre, const Vec3& e1, const Vec3& e2, const Vec3& other, const Vec3& other_axis,
                  double side_sign, int bit0, bool of_b, double share) {
    // each point's place, height over the other's face and squared distance from its axis,
    // two points at a time in the lanes of packed operations: each lane the operations of
    // Eigen's three-vector expressions x = centre + qx e1 + qy e2, d = x - other,
    // h = d . axis, lateral = d - h axis, rho2 = |lateral|², in their order (the same bits)
    using Pair = Eigen::Array2d;
    constexpr int n = FaceQuadrature::count;
    static_assert(n % 2 == 0);
    std::array<double, n> px, py, pz, ph, prho2;
    for (int i = 0; i < n; i += 2) {
      const Pair qx(q.x[i], q.x[i + 1]), qy(q.y[i], q.y[i + 1]);
      const Pair x0 = (centre.x() + qx * e1.x()) + qy * e2.x();
      const Pair x1 = (centre.y() + qx * e1.y()) + qy * e2.y();
      const Pair x2 = (centre.z() + qx * e1.z()) + qy * e2.z();
      const Pair d0 = x0 - other.x(), d1 = x1 - other.y(), d2 = x2 - other.z();
      const Pair h = (d0 * other_axis.x() + d1 * other_axis.y()) + d2 * other_axis.z();
      const Pair l0 = d0 - h * other_axis.x(), l1 = d1 - h * other_axis.y(), l2 = d2 - h * other_axis.z();
      const Pair rho2 = (l0 * l0 + l1 * l1) + l2 * l2;
      Eigen::Map<Pair>(px.data() + i) = x0;
      Eigen::Map<Pair>(py.data() + i) = x1;
      Eigen::Map<Pair>(pz.data() + i) = x2;
      Eigen::Map<Pair>(ph.data() + i) = h;
      Eigen::Map<Pair>(prho2.data() + i) = rho2;
    }
    // each point within the window: a spring where it presses (placed in the middle of its
    // overlap, r2 - delta/2 from the point toward the other floe, and weighted by w chi for
    // now), a pull where the window is partial (kept for after the sums)
    FaceManifold::Side& s = m.side[m.sides];
    // from a toward b: away from a's face for b's points, into b's face for a's
    s.normal = of_b ? Vec3(side_sign * other_axis) : Vec3(-side_sign * other_axis);
    s.count = 0;
    const Vec3 toward = of_b ? Vec3(-s.normal) : s.normal;
    int band = 0;
    double total = 0.0, pressed = 0.0;
    for (int i = 0; i < n; ++i) {
      const double rho2 = prho2[i];
      if (rho2 > outer2) continue;
      double chi = 1.0;
      if (rho2 > inner2) {
        const double t = (outer - std::sqrt(rho2)) / window;
        if (t <= 0.0) continue;
        if (t < 1.0) {
          chi = t * t * (3.0 - 2.0 * t);
          pts[band++] = {i, -6.0 * t * (1.0 - t) / window};  // dchi/drho
        }
      }
      const double h = side_sign * ph[i];
      const double overlap = reach - h;
      if (h <= 0.0) m.cores_intersect = true;
      const double wchi = q.weight[i] * chi;
      total += wchi;
      if (overlap > 0.0) {
        pressed += wchi * overlap * overlap;
        const double lift = r2 - 0.5 * overlap;
        const int k = s.count++;
        s.x[k] = px[i] + lift * toward.x();
        s.y[k] = py[i] + lift * toward.y();
        s.z[k] = pz[i] + lift * toward.z();
        s.overlap[k] = overlap;
        s.weight[k] = wchi;
        s.bit[k] = bit0 + i;
      }
    }
    if (!(total > 0.0)) return 0.0;
    ++m.sides;
    const double energy = 0.5 * k_n * pressed / total;
    const double mean_sq = pressed / total;
    const double weight = face_weight * share / total;
    for (int k = 0; k < s.count; ++k) s.weight[k] *= weight;
    for (int j = 0; j < band; ++j) {
      // the change of the point's share as it crosses the window: minus dU/drho outward on
      // the point's floe; the force on b is that for b's points
      const FacePoint& p = pts[j];
      const int i = p.i;
      const Vec3 x(px[i], py[i], pz[i]);
      const Vec3 lateral = (x - other) - ph[i] * other_axis;
      const double rho = std::sqrt(prho2[i]);
      const Vec3 outward = rho > 0.0 ? Vec3(lateral / rho) : Vec3::Zero();
      const double overlap = reach - side_sign * ph[i];
      const double sq = overlap > 0.0 ? overlap * overlap : 0.0;
      const double mag = weight * 0.5 * k_n * q.weight[i] * (sq - mean_sq) * p.dchi;
      m.pull[m.pulls++] = {x, (of_b ? -mag : mag) * outward};
    }
    return energy;
  };
  const double u_a = beta < 1.0 ? side(ca, a1, a2, cb, b_axis, g.side_b, 0, false, 1.0 - beta) : 0.0;
  const double u_b = beta > 0.0 ? side(cb, b1, b2, ca, a_axis, g.side_a, face_bit_b, true, beta) : 0.0;
  m.energy = (1.0 - beta) * u_a + beta * u_b;
  if (dbeta > 0.0) {
    // dm_z/d(turn of a) and of b, m = side_m (a + sign b) / |a + sign b|
    const Vec3 ez = Vec3::UnitZ();
    const double sz = sum_axis.z() / (len * len * len);
    const Vec3 dmz_a = g.side_m * (a_axis.cross(ez) / len - sz * g.sign_ab * a_axis.cross(b_axis));
    const Vec3 dmz_b = g.side_m * g.sign_ab * (b_axis.cross(ez) / len - sz * b_axis.cross(a_axis));
    const double scale = face_weight * (u_b - u_a) * dbeta;
    // the torque on a is -scale dmz_a, on b -scale dmz_b
    m.couple_a = scale * dmz_a;
    m.couple_b = -scale * dmz_b;
  }
  return m;
}

FaceManifold barrier_face_manifold(const Vec3& ca, const Eigen::Matrix3d& ra, double r1, double r2,
                                   double plane_x, double k_n, double face_weight) {
  // the wall has no edge: every point is over it, and the weights sum to 1
  FaceManifold m;
  const FaceQuadrature& q = face_quadrature();
  const Vec3 a1 = r1 * ra.col(0), a2 = r1 * ra.col(1);
  FaceManifold::Side& s = m.side[m.sides++];
  s.normal = Vec3::UnitX();
  for (int i = 0; i < FaceQuadrature::count; ++i) {
    const Vec3 x = ca + q.x[i] * a1 + q.y[i] * a2;
    const double overlap = r2 - (plane_x - x.x());
    if (overlap <= 0.0) continue;
    m.energy += q.weight[i] * 0.5 * k_n * overlap * overlap;
    const int k = s.count++;
    s.x[k] = x.x() + (r2 - 0.5 * overlap);
    s.y[k] = x.y();
    s.z[k] = x.z();
    s.overlap[k] = overlap;
    s.weight[k] = face_weight * q.weight[i];
    s.bit[k] = i;
  }
  return m;
}

}  // namespace pancake
