#include "core/effects/buoyancy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/parallel.hpp"

namespace pancake {

namespace {

constexpr double pi = std::numbers::pi;

// Gauss-Legendre nodes and weights on [0, 1]
struct GaussRule {
  std::vector<double> x, w;
};

GaussRule gauss_legendre(int n) {
  GaussRule r;
  r.x.resize(n);
  r.w.resize(n);
  for (int i = 0; i < n; ++i) {
    // Newton on P_n from the usual asymptotic guess
    double z = std::cos(pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    r.x[i] = 0.5 * (1.0 - z);
    r.w[i] = 1.0 / ((1.0 - z * z) * dp * dp);
  }
  return r;
}

const GaussRule& radial_rule() {
  static const GaussRule r = gauss_legendre(20);
  return r;
}
const GaussRule& angular_rule() {
  static const GaussRule r = gauss_legendre(8);
  return r;
}

// x in [a, b] as a + (b - a) sin^2(pi u / 2): the Jacobian vanishes at both ends, which turns
// the radial integrand's power 3/2 at a radius where the plane touches a column end into a
// smooth behaviour for Gauss-Legendre
template <class F>
void integrate_clustered(double a, double b, const GaussRule& rule, F&& f) {
  for (std::size_t k = 0; k < rule.x.size(); ++k) {
    const double u = rule.x[k];
    const double sn = std::sin(0.5 * pi * u);
    const double x = a + (b - a) * sn * sn;
    const double jacobian = (b - a) * 0.5 * pi * std::sin(pi * u);
    f(x, rule.w[k] * jacobian);
  }
}

// volume and first moments in the body frame (the y moment vanishes by symmetry)
struct Moments {
  double v = 0.0, mx = 0.0, mz = 0.0;
};

// The ring of columns at distance rho, integrated over phi in [0, 2 pi] (per unit rho d rho).
// A column (rho cos phi, rho sin phi, z), |z| <= w, lies below the plane s x + c z = -h for
// z < z* = (-h - s rho cos phi) / c: dry, partly or fully submerged, with two kinks in phi.
Moments ring(double rho, double w, double h, double s, double c) {
  // cut angles in increasing order: cos phi falls, so the larger threshold comes first
  std::array<double, 4> cuts{};
  int n = 0;
  cuts[n++] = 0.0;
  const double sr = s * rho;
  if (sr > 0.0) {
    for (const double value : {-h + c * w, -h - c * w}) {
      const double q = value / sr;
      if (q > -1.0 && q < 1.0) cuts[n++] = std::acos(q);
    }
  }
  cuts[n++] = pi;

  Moments m;
  const GaussRule& rule = angular_rule();
  for (int k = 0; k + 1 < n; ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (!(b > a)) continue;
    const double num = -h - sr * std::cos(0.5 * (a + b));
    if (num >= c * w) {
      m.v += 2.0 * w * (b - a);
      m.mx += 2.0 * w * rho * (std::sin(b) - std::sin(a));
    } else if (num > -c * w) {
      // partly submerged: the piece is only as wide as c allows, so dividing by c is safe
      for (std::size_t g = 0; g < rule.x.size(); ++g) {
        const double phi = a + (b - a) * rule.x[g];
        const double weight = (b - a) * rule.w[g];
        const double cp = std::cos(phi);
        const double top = std::clamp((-h - sr * cp) / c, -w, w);
        const double length = top + w;
        m.v += weight * length;
        m.mx += weight * rho * cp * length;
        m.mz += weight * 0.5 * (top * top - w * w);
      }
    }
  }
  // phi in [pi, 2 pi] mirrors [0, pi]
  m.v *= 2.0;
  m.mx *= 2.0;
  m.mz *= 2.0;
  return m;
}

// Where the plane's trace s x + c z = -h in the body xz-plane crosses the floe's outline:
// there the plane passes through a column's end at phi = 0 or pi, and the ring integral has a
// kink. Crossings of the flat faces (z = +-r2, |x| <= r1) come as radii in the core, crossings
// of the rims (radius r2 about x = +-r1) as the rim angle a of rho = r1 + r2 sin(a).
struct Crossings {
  std::array<double, 2> core{};
  std::array<double, 4> rim{};
  int n_core = 0, n_rim = 0;
};

Crossings outline_crossings(double r1, double r2, double h, double s, double c) {
  Crossings out;
  if (s > 0.0) {
    for (const double z : {-r2, r2}) {
      const double x = (-h - c * z) / s;
      if (std::abs(x) < r1) out.core[out.n_core++] = std::abs(x);
    }
  }
  for (const double side : {-1.0, 1.0}) {
    // rim point (side r1 + r2 cos b, r2 sin b) on the line: sin(b + tilt) = m
    const double m = (-h - s * side * r1) / r2;
    if (std::abs(m) > 1.0) continue;
    const double root = std::sqrt(1.0 - m * m);
    for (const double cos_g : {root, -root}) {
      const double cos_b = cos_g * c + m * s, sin_b = m * c - cos_g * s;
      if (side * cos_b < 0.0) continue;
      out.rim[out.n_rim++] = std::atan2(std::abs(cos_b), std::abs(sin_b));
    }
  }
  return out;
}

// integrates f over the pieces of [lo, hi] between the sorted breaks inside it
template <std::size_t N, class F>
void integrate_pieces(double lo, double hi, std::array<double, N> breaks, int n, F&& f) {
  for (int k = 1; k < n; ++k)
    for (int m = k; m > 0 && breaks[m - 1] > breaks[m]; --m) std::swap(breaks[m - 1], breaks[m]);
  const double min_piece = 1e-14 * (hi - lo);
  double a = lo;
  for (int k = 0; k <= n; ++k) {
    const double b = k < n ? std::clamp(breaks[k], lo, hi) : hi;
    if (b - a > min_piece) {
      integrate_clustered(a, b, radial_rule(), f);
      a = b;
    }
  }
}

}  // namespace

Submerged ExactBuoyancy::below_plane(double h, double sin_tilt, double cos_tilt) const {
  const double r1 = shape_.r1, r2 = shape_.r2;
  const double s = sin_tilt, c = cos_tilt;
  // half the floe's extent along the plane normal
  const double extent = r1 * s + r2;
  if (h >= extent) return {};
  if (h <= -extent) return {shape_.volume, 0.0, 0.0};

  Moments total;
  auto add = [&total](double weight, const Moments& m) {
    total.v += weight * m.v;
    total.mx += weight * m.mx;
    total.mz += weight * m.mz;
  };
  const Crossings crossings = outline_crossings(r1, r2, h, s, c);
  // the core in rho, the rim in its angle (which keeps the half height r2 cos(a) smooth)
  if (r1 > 0.0)
    integrate_pieces(0.0, r1, crossings.core, crossings.n_core, [&](double rho, double weight) {
      add(weight * rho, ring(rho, r2, h, s, c));
    });
  integrate_pieces(0.0, 0.5 * pi, crossings.rim, crossings.n_rim, [&](double a, double weight) {
    const double rho = r1 + r2 * std::sin(a), cos_a = std::cos(a);
    add(weight * rho * r2 * cos_a, ring(rho, r2 * cos_a, h, s, c));
  });
  if (!(total.v > 0.0)) return {};
  // body frame: N = (s, 0, c), T = (-c, 0, s)
  return {total.v, (-c * total.mx + s * total.mz) / total.v, (s * total.mx + c * total.mz) / total.v};
}

namespace {

// The table's coordinates, both maps of [-1, 1] and [0, 1] that cluster nodes at the ends,
// and both half-angle tangents, so that a lookup needs square roots and divisions but no
// trigonometry:
//   depth: v = tan(a / 2) with sin a = u = h / extent(tilt), so u = 2 v / (1 + v^2); the nodes
//     follow the floe's extent along the plane normal at every tilt and crowd where the plane
//     touches the floe (1 - u ~ (1 - v)^2; the volume starts there with a power 3/2 of the
//     depth, or linearly on a flat face);
//   tilt: w = tan(tilt / 2) = sin / (1 + cos) in [0, 1], and tau = sqrt(w) / (sqrt(w) +
//     sqrt(1 - w)), so w = tau^2 / (tau^2 + (1 - tau)^2) ~ tau^2 at both ends; this resolves
//     the flat floe (near tilt 0 a face meets the plane at a grazing angle, and the volume
//     changes over a depth of r1 tilt).
// At 64 x 64 nodes the worst error is half that of the sine maps this replaced (asin and atan2
// at each lookup), in two thirds of the time. Ghost nodes are plain mirrors of the nodes inside.
double extent_at(const FloeShape& shape, double sin_tilt) { return shape.r1 * sin_tilt + shape.r2; }
double depth_coordinate(double u) { return u / (1.0 + std::sqrt((1.0 - u) * (1.0 + u))); }
double tilt_coordinate(double sin_tilt, double cos_tilt) {
  const double w = std::clamp(sin_tilt / (1.0 + cos_tilt), 0.0, 1.0);
  const double a = std::sqrt(w), b = std::sqrt(1.0 - w);
  return a / (a + b);
}
// tan(tilt / 2) at node coordinate tau
double half_tilt_tangent(double tau) { return tau * tau / (tau * tau + (1.0 - tau) * (1.0 - tau)); }

// Catmull-Rom weights of the nodes -1, 0, 1, 2 at fraction x of the cell [0, 1]
std::array<double, 4> catmull_rom(double x) {
  const double x2 = x * x, x3 = x2 * x;
  return {0.5 * (-x3 + 2.0 * x2 - x), 0.5 * (3.0 * x3 - 5.0 * x2 + 2.0), 0.5 * (-3.0 * x3 + 4.0 * x2 + x),
          0.5 * (x3 - x2)};
}

}  // namespace

TableBuoyancy::TableBuoyancy(const FloeShape& shape, int n_h, int n_tilt)
    : shape_(shape), n_h_(n_h), n_tilt_(n_tilt) {
  const ExactBuoyancy exact(shape);
  // nodes with one ghost on each side: node (i, j) is stored at (i + 1, j + 1)
  const int stride = n_h + 2, rows = n_tilt + 2;
  volume_.assign(static_cast<std::size_t>(stride) * rows, 0.0);
  moment_t_ = volume_;
  moment_n_ = volume_;
  auto at = [stride](int i, int j) { return static_cast<std::size_t>(j) * stride + i; };
  for (int j = 0; j < n_tilt; ++j) {
    const double w = half_tilt_tangent(static_cast<double>(j) / (n_tilt - 1));
    const double sin_tilt = 2.0 * w / (1.0 + w * w), cos_tilt = (1.0 - w * w) / (1.0 + w * w);
    const double extent = extent_at(shape, sin_tilt);
    for (int i = 0; i < n_h; ++i) {
      const double v = -1.0 + 2.0 * i / (n_h - 1);
      const Submerged sub = exact.below_plane(extent * (2.0 * v / (1.0 + v * v)), sin_tilt, cos_tilt);
      volume_[at(i + 1, j + 1)] = sub.volume;
      moment_t_[at(i + 1, j + 1)] = sub.volume * sub.offset_t;
      moment_n_[at(i + 1, j + 1)] = sub.volume * sub.offset_n;
    }
  }
  for (auto* f : {&volume_, &moment_t_, &moment_n_}) {
    auto& g = *f;
    for (int j = 1; j <= n_tilt; ++j) {
      g[at(0, j)] = g[at(2, j)];
      g[at(n_h + 1, j)] = g[at(n_h - 1, j)];
    }
    for (int i = 0; i < stride; ++i) {
      g[at(i, 0)] = g[at(i, 2)];
      g[at(i, n_tilt + 1)] = g[at(i, n_tilt - 1)];
    }
  }
}

Submerged TableBuoyancy::below_plane(double h, double sin_tilt, double cos_tilt) const {
  const double u = h / extent_at(shape_, sin_tilt);
  if (u >= 1.0) return {};
  if (u <= -1.0) return {shape_.volume, 0.0, 0.0};

  const double x = (depth_coordinate(u) + 1.0) * 0.5 * (n_h_ - 1);
  const double y = tilt_coordinate(sin_tilt, cos_tilt) * (n_tilt_ - 1);
  const int i = std::clamp(static_cast<int>(x), 0, n_h_ - 2);
  const int j = std::clamp(static_cast<int>(y), 0, n_tilt_ - 2);
  const std::array<double, 4> wx = catmull_rom(x - i), wy = catmull_rom(y - j);

  // nodes (i - 1 .. i + 2, j - 1 .. j + 2) are stored from (i, j)
  const int stride = n_h_ + 2;
  double v = 0.0, mt = 0.0, mn = 0.0;
  for (int b = 0; b < 4; ++b) {
    const std::size_t row = static_cast<std::size_t>(j + b) * stride + i;
    double rv = 0.0, rt = 0.0, rn = 0.0;
    for (int a = 0; a < 4; ++a) {
      rv += wx[a] * volume_[row + a];
      rt += wx[a] * moment_t_[row + a];
      rn += wx[a] * moment_n_[row + a];
    }
    v += wy[b] * rv;
    mt += wy[b] * rt;
    mn += wy[b] * rn;
  }
  // the interpolant may dip just below zero next to the empty end
  if (!(v > 0.0)) return {};
  return {v, mt / v, mn / v};
}

std::unique_ptr<BuoyancyEvaluator> make_buoyancy_evaluator(const WaterConfig& water, const FloeShape& shape) {
  if (water.buoyancy == BuoyancyMethod::exact) return std::make_unique<ExactBuoyancy>(shape);
  return std::make_unique<TableBuoyancy>(shape, water.table_resolution[0], water.table_resolution[1]);
}

ForceMoment buoyancy_tangent_plane(const BuoyancyEvaluator& evaluator, const Vec3& centre,
                                   const Quat& orientation, const Wave& wave, double t,
                                   double water_density, double g) {
  return buoyancy_tangent_plane(evaluator, centre, orientation, wave.sample(centre.x(), t), water_density, g);
}

ForceMoment buoyancy_tangent_plane(const BuoyancyEvaluator& evaluator, const Vec3& centre,
                                   const Quat& orientation, const Wave::Sample& surface,
                                   double water_density, double g) {
  const double eta = surface.elevation;
  const double slope = surface.slope;
  // the plane's unit normal (-slope, 0, 1) / sqrt(1 + slope^2); square roots and divisions
  // are most of this function's time, so each is taken once
  const double inv_len = 1.0 / std::sqrt(1.0 + slope * slope);
  const Vec3 normal(-slope * inv_len, 0.0, inv_len);
  const double h = (centre.z() - eta) * inv_len;

  // the shape is symmetric under axis -> -axis: take the axis on the plane normal's side
  const Vec3 axis = floe_axis(orientation);
  const double cos_axis = axis.dot(normal);
  const double cos_tilt = std::abs(cos_axis);
  const Vec3 in_plane = std::copysign(1.0, cos_axis) * axis - cos_tilt * normal;
  const double sin_tilt = in_plane.norm();

  const Submerged sub = evaluator.below_plane(h, sin_tilt, cos_tilt);
  ForceMoment fm;
  if (!(sub.volume > 0.0)) return fm;
  fm.force = water_density * g * sub.volume * Vec3(-slope, 0.0, 1.0);
  // offset_t along the axis' projection on the plane; at tilt 0 it vanishes (any direction
  // in the plane would serve)
  const Vec3 arm = sub.offset_n * normal + (sin_tilt > 1e-300 ? Vec3((sub.offset_t / sin_tilt) * in_plane) : Vec3::Zero());
  fm.moment = arm.cross(fm.force);
  return fm;
}

namespace {

// the root of f between lo and hi (f(lo), f(hi) of opposite signs): Illinois regula falsi
template <class F>
double refine_root(F&& f, double lo, double hi, double flo, double fhi) {
  const double tolerance = 1e-15 * (hi - lo);
  double x = 0.5 * (lo + hi);
  int side = 0;
  for (int it = 0; it < 60 && hi - lo > tolerance; ++it) {
    x = (lo * fhi - hi * flo) / (fhi - flo);
    const double fx = f(x);
    if (fx == 0.0) break;
    if ((fx < 0.0) == (flo < 0.0)) {
      lo = x;
      flo = fx;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = x;
      fhi = fx;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
  }
  return x;
}

// the sign changes of f over [a, b] from samples of it, each refined; returns their count
template <class F, std::size_t N>
int sign_changes(F&& f, double a, double b, int samples, std::array<double, N>& out) {
  int n = 0;
  double xa = a, fa = f(a);
  for (int k = 1; k <= samples && n < static_cast<int>(N); ++k) {
    const double xb = a + (b - a) * k / samples;
    const double fb = f(xb);
    if ((fa < 0.0) != (fb < 0.0)) out[n++] = refine_root(f, xa, xb, fa, fb);
    xa = xb;
    fa = fb;
  }
  return n;
}

// Gauss-Kronrod 7-15 on [a, b], bisected until the two rules agree to the tolerance; f(x)
// returns the integrand's force and moment, and the Kronrod estimates are summed into sum
template <class F>
void integrate_adaptive(double a, double b, double tolerance, F&& f, ForceMoment& sum, int depth = 0) {
  static constexpr std::array<double, 8> xk{0.991455371120812639, 0.949107912342758525, 0.864864423359769073,
                                            0.741531185599394440, 0.586087235467691130, 0.405845151377397167,
                                            0.207784955007898468, 0.0};
  static constexpr std::array<double, 8> wk{0.022935322010529225, 0.063092092629978553, 0.104790010322250184,
                                            0.140653259715525919, 0.169004726639267903, 0.190350578064785410,
                                            0.204432940075298892, 0.209482141084727828};
  // the Gauss nodes are the Kronrod nodes of odd index
  static constexpr std::array<double, 4> wg{0.129484966168869693, 0.279705391489276668, 0.381830050505118945,
                                            0.417959183673469388};
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  ForceMoment kronrod, gauss;
  for (int k = 0; k < 8; ++k) {
    for (const double sign : {-1.0, 1.0}) {
      if (k == 7 && sign > 0.0) continue;
      const ForceMoment v = f(mid + sign * half * xk[k]);
      kronrod.force += (half * wk[k]) * v.force;
      kronrod.moment += (half * wk[k]) * v.moment;
      if (k % 2 == 1) {
        gauss.force += (half * wg[k / 2]) * v.force;
        gauss.moment += (half * wg[k / 2]) * v.moment;
      }
    }
  }
  const double error = std::max((kronrod.force - gauss.force).norm(), (kronrod.moment - gauss.moment).norm());
  if (error <= tolerance || depth >= 40) {
    sum.force += kronrod.force;
    sum.moment += kronrod.moment;
    return;
  }
  integrate_adaptive(a, mid, 0.5 * tolerance, f, sum, depth + 1);
  integrate_adaptive(mid, b, 0.5 * tolerance, f, sum, depth + 1);
}

}  // namespace

ForceMoment buoyancy_curved_reference(const FloeShape& shape, const Vec3& centre, const Quat& orientation,
                                      const Wave& wave, double t, double water_density, double g) {
  // Columns along the floe axis. Along each, the part below eta(x) comes from its roots and
  // Gauss-Legendre. Around each ring the column ends cross the surface at a few angles, which
  // split phi into smooth pieces. The rings go by the radius over the core and by the rim
  // angle (as in ExactBuoyancy), adaptively: their integrals have kinks where the surface
  // grazes a column end circle, at radii not known in advance. Result per unit rho_w g.
  const double r1 = shape.r1, r2 = shape.r2;
  const Mat3 rot = orientation.toRotationMatrix();
  const Vec3 axis = rot.col(2);
  static const GaussRule angular = gauss_legendre(16);
  static const GaussRule along = gauss_legendre(6);
  constexpr int phi_samples = 64, column_samples = 8;

  auto depth = [&](const Vec3& arm) {
    const Vec3 r = centre + arm;
    return r.z() - wave.elevation(r.x(), t);
  };
  // one column, per unit cross-section
  auto column = [&](double rho, double phi, double w, ForceMoment& sum, double weight) {
    const Vec3 base = rot * Vec3(rho * std::cos(phi), rho * std::sin(phi), 0.0);
    auto f = [&](double z) { return depth(base + z * axis); };
    std::array<double, 10> ends{};
    int n = 0;
    if (f(-w) < 0.0) ends[n++] = -w;
    std::array<double, 8> roots{};
    const int n_roots = sign_changes(f, -w, w, column_samples, roots);
    for (int k = 0; k < n_roots; ++k) ends[n++] = roots[k];
    if (n % 2) ends[n++] = w;
    for (int k = 0; k + 1 < n; k += 2) {
      const double a = ends[k], b = ends[k + 1];
      for (std::size_t q = 0; q < along.x.size(); ++q) {
        const Vec3 arm = base + (a + (b - a) * along.x[q]) * axis;
        const Vec3 dv = (weight * (b - a) * along.w[q]) * Vec3(-wave.slope(centre.x() + arm.x(), t), 0.0, 1.0);
        sum.force += dv;
        sum.moment += arm.cross(dv);
      }
    }
  };
  // the ring of columns at rho, per unit rho d rho
  auto ring = [&](double rho, double w) {
    std::array<double, 2 * 16 + 2> cuts{};
    int n = 0;
    cuts[n++] = 0.0;
    for (const double z : {-w, w}) {
      auto end = [&](double phi) { return depth(rot * Vec3(rho * std::cos(phi), rho * std::sin(phi), z)); };
      std::array<double, 16> roots{};
      const int n_roots = sign_changes(end, 0.0, 2.0 * pi, phi_samples, roots);
      for (int k = 0; k < n_roots; ++k) cuts[n++] = roots[k];
    }
    cuts[n++] = 2.0 * pi;
    std::sort(cuts.begin(), cuts.begin() + n);
    ForceMoment sum;
    for (int k = 0; k + 1 < n; ++k) {
      const double a = cuts[k], b = cuts[k + 1];
      for (std::size_t q = 0; q < angular.x.size(); ++q)
        column(rho, a + (b - a) * angular.x[q], w, sum, rho * (b - a) * angular.w[q]);
    }
    return sum;
  };
  const double tolerance = 1e-11 * shape.volume;
  ForceMoment total;
  if (r1 > 0.0) integrate_adaptive(0.0, r1, tolerance, [&](double rho) { return ring(rho, r2); }, total);
  integrate_adaptive(0.0, 0.5 * pi, tolerance, [&](double a) {
    ForceMoment fm = ring(r1 + r2 * std::sin(a), r2 * std::cos(a));
    const double jacobian = r2 * std::cos(a);
    return ForceMoment{jacobian * fm.force, jacobian * fm.moment};
  }, total);
  return {water_density * g * total.force, water_density * g * total.moment};
}

Buoyancy::Buoyancy(const WaterConfig& water, const FloeShape& shape, const Wave& wave, double g)
    : density_(water.density), g_(g), wave_(wave), evaluator_(make_buoyancy_evaluator(water, shape)) {}

void Buoyancy::apply(const EffectContext& ctx, FloeArrays& floes) {
  const std::size_t n = floes.size();
  // (each floe's set in the loop, on its thread: zero where the effect skips it)
  force_.resize(n);
  moment_.resize(n);
  PANCAKE_FOR_EACH_INDEX(parallel_loop(n), i, n, {
    if (floes.fixed[i]) {
      force_[i] = moment_[i] = Vec3::Zero();
      continue;
    }
    const ForceMoment fm =
        ctx.surface ? buoyancy_tangent_plane(*evaluator_, floes.position[i], floes.orientation[i], (*ctx.surface)[i], density_, g_)
                    : buoyancy_tangent_plane(*evaluator_, floes.position[i], floes.orientation[i], wave_, ctx.time, density_, g_);
    force_[i] = fm.force;
    moment_[i] = fm.moment;
    floes.force[i] += fm.force;
    floes.torque[i] += fm.moment;
  });
}

double Buoyancy::power(const FloeArrays& floes) const {
  return chunked_sum(std::min(force_.size(), floes.size()), [&](std::size_t i) {
    return force_[i].dot(floes.velocity[i]) + moment_[i].dot(floes.angular_velocity[i]);
  });
}

}  // namespace pancake
