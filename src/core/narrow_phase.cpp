#include "core/narrow_phase.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pancake {
namespace {

constexpr double pi = std::numbers::pi;

// below this |axis_a x axis_b| two disks are treated as parallel; the closed form then errs
// by at most r1 * 1e-12
constexpr double parallel_sin = 1e-12;

// a deterministic unit vector perpendicular to the unit vector n
Vec3 any_perpendicular(const Vec3& n) {
  const Vec3 m = n.cwiseAbs();
  const Vec3 least = m.x() <= m.y() && m.x() <= m.z() ? Vec3::UnitX()
                     : m.y() <= m.z()                 ? Vec3::UnitY()
                                                      : Vec3::UnitZ();
  return n.cross(least).normalized();
}

// unit part of v perpendicular to the unit vector n; any perpendicular when v is along n.
// n x (v x n) rather than v - (v.n) n: for v nearly along n the latter leaves a component
// along n far above round-off, which would lift rim points off their plane.
Vec3 perpendicular_unit(const Vec3& v, const Vec3& n) {
  const Vec3 w = n.cross(v.cross(n));
  const double len = w.norm();
  return len > 1e-9 * v.norm() && len > 0.0 ? Vec3(w / len) : any_perpendicular(n);
}

// ---- rim of one disk against the other filled disk ----

struct RimPoint {
  double d2;         // squared distance from the rim point to the other disk
  double slope;      // half the derivative of d2 along the rim angle
  double curvature;  // half the second derivative (one-sided where the projection switches)
  Vec3 p;            // rim point
  Vec3 q;            // closest point of the other disk
};

struct Rim {
  Vec3 centre, u, v;  // rim point at angle t: centre + r (cos t u + sin t v)
  double r;
};

RimPoint rim_point(const Rim& rim, double cs, double sn, const CoreDisk& other) {
  const Vec3 radial = rim.r * (cs * rim.u + sn * rim.v);
  const Vec3 tangent = rim.r * (cs * rim.v - sn * rim.u);
  const Vec3 p = rim.centre + radial;
  // point_disk_closest, with the rate dq at which q follows p along the rim
  const Vec3 v = p - other.centre;
  const Vec3 w = v - v.dot(other.axis) * other.axis;
  const Vec3 tw = tangent - tangent.dot(other.axis) * other.axis;
  const double rho2 = w.squaredNorm();
  Vec3 q, dq;
  if (rho2 <= other.r1 * other.r1) {
    q = other.centre + w;
    dq = tw;
  } else {
    const double rho = std::sqrt(rho2), k = other.r1 / rho;
    const Vec3 w_unit = w / rho;
    q = other.centre + k * w;
    dq = k * (tw - w_unit.dot(tw) * w_unit);
  }
  const Vec3 diff = p - q;
  // squared distance to a convex set is C1 with gradient 2 (p - q): d2' = 2 (p - q) . dp/dt
  return {diff.squaredNorm(), diff.dot(tangent), (tangent - dq).dot(tangent) - diff.dot(radial),
          p, q};
}

// 16 angles: fine enough that each local minimum of the rim distance gets its own bracket
constexpr int rim_samples = 16;
constexpr double rim_step = 2.0 * pi / rim_samples;
struct AngleTable {
  std::array<double, rim_samples> cs{}, sn{};
  AngleTable() {
    for (int i = 0; i < rim_samples; ++i) {
      cs[i] = std::cos(i * rim_step);
      sn[i] = std::sin(i * rim_step);
    }
  }
};
const AngleTable& angles() {
  static const AngleTable table;
  return table;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// local minimum of d2 between rim directions lo (slope < 0) and hi (slope >= 0), given as
// (cos, sin) less than pi apart: Newton on the slope, kept inside the bracket and replaced by
// bisection where it would leave it or stall (the slope has kinks where the rim point
// crosses the other rim). A Newton step turns the direction by atan(step) instead of step,
// which is free of trigonometry and converges as fast.
RimPoint refine_rim(const Rim& rim, const CoreDisk& other, Eigen::Vector2d lo,
                    const RimPoint& at_lo, Eigen::Vector2d hi, const RimPoint& at_hi) {
  if (at_hi.slope == 0.0) return at_hi;
  const double tol = 1e-13 / rim.r;  // angle for 1e-13 m along the rim
  const bool start_lo = -at_lo.slope <= at_hi.slope;
  Eigen::Vector2d x = start_lo ? lo : hi;
  RimPoint at_x = start_lo ? at_lo : at_hi;
  double last_step = (hi - lo).norm();  // chord, close enough to the angle
  for (int it = 0; it < 100; ++it) {
    const double step = at_x.curvature > 0.0 ? -at_x.slope / at_x.curvature : 0.0;
    Eigen::Vector2d next = (x + step * Eigen::Vector2d(-x.y(), x.x())).normalized();
    const bool newton = at_x.curvature > 0.0 && std::abs(step) < 0.5 * last_step &&
                        cross2(lo, next) > 0.0 && cross2(next, hi) > 0.0;
    if (newton) {
      last_step = std::abs(step);
    } else {
      next = (lo + hi).normalized();
      last_step = 0.5 * (hi - lo).norm();
    }
    x = next;
    at_x = rim_point(rim, x.x(), x.y(), other);
    if (at_x.slope == 0.0 || last_step < tol) break;
    if (at_x.slope < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    if ((hi - lo).norm() < tol) break;
  }
  // the last iterate, not the least d2 seen: d2 is flat at the minimum, so round-off in it
  // would pick a point up to ~1e-9 m off
  return at_x;
}

// the local minimum reached from the rim's first direction by stepping downhill, at most
// half way round
bool rim_downhill(const Rim& rim, const CoreDisk& other, RimPoint& out) {
  const AngleTable& t = angles();
  Eigen::Vector2d here(1.0, 0.0);
  RimPoint at_here = rim_point(rim, 1.0, 0.0, other);
  const double turn = at_here.slope < 0.0 ? 1.0 : -1.0;
  for (int k = 1; k <= rim_samples / 2; ++k) {
    const Eigen::Vector2d next(t.cs[k], turn * t.sn[k]);
    const RimPoint at_next = rim_point(rim, next.x(), next.y(), other);
    if (turn > 0.0 && at_next.slope >= 0.0) {
      out = refine_rim(rim, other, here, at_here, next, at_next);
      return true;
    }
    if (turn < 0.0 && at_next.slope < 0.0) {
      out = refine_rim(rim, other, next, at_next, here, at_here);
      return true;
    }
    here = next;
    at_here = at_next;
  }
  return false;
}

// closest pair between the whole rim and the other disk: refine every bracket where d2 turns
// from falling to rising (usually one or two)
RimPoint rim_global(const Rim& rim, const CoreDisk& other) {
  const AngleTable& t = angles();
  std::array<RimPoint, rim_samples> s;
  int best = 0;
  for (int i = 0; i < rim_samples; ++i) {
    s[i] = rim_point(rim, t.cs[i], t.sn[i], other);
    if (s[i].d2 < s[best].d2) best = i;
  }
  RimPoint result = s[best];
  for (int i = 0; i < rim_samples; ++i) {
    const int j = (i + 1) % rim_samples;
    if (s[i].slope < 0.0 && s[j].slope >= 0.0) {
      const RimPoint r = refine_rim(rim, other, {t.cs[i], t.sn[i]}, s[i], {t.cs[j], t.sn[j]}, s[j]);
      if (r.d2 < result.d2) result = r;
    }
  }
  return result;
}

// rim of `disk` starting toward `toward` (a sample then falls near the usual minimum)
Rim make_rim(const CoreDisk& disk, const Vec3& toward) {
  const Vec3 u = perpendicular_unit(toward, disk.axis);
  return {disk.centre, u, disk.axis.cross(u), disk.r1};
}

// the rim point of disk d lowest over the plane of disk o and its foot on o's face, when d
// lies wholly on one side of that plane (its rim spans r1 sin(angle) either side of its
// centre's height) and the foot falls on the face (else the pair would be near, not exact)
bool rim_over_face(const CoreDisk& d, const CoreDisk& o, double sin_angle, Vec3& low,
                   Vec3& under) {
  const double h = (d.centre - o.centre).dot(o.axis);
  if (std::abs(h) <= d.r1 * sin_angle) return false;
  low = d.centre - std::copysign(d.r1, h) * perpendicular_unit(o.axis, d.axis);
  const Vec3 v = low - o.centre;
  const Vec3 w = v - v.dot(o.axis) * o.axis;
  under = o.centre + w;
  return w.squaredNorm() <= o.r1 * o.r1;
}

// the gap between the two disks' extents along a unit n bounds their distance from below and
// equals it along the closest direction (convex sets): a candidate pair whose distance the
// bound along its own direction reaches is closest, globally
bool proven_closest(const CoreDisk& a, const CoreDisk& b, const Vec3& on_a, const Vec3& on_b) {
  const Vec3 diff = on_b - on_a;
  const double d = diff.norm();
  if (!(d > 0.0)) return false;
  const Vec3 n = diff / d;
  const double gap = n.dot(b.centre - a.centre) - a.r1 * n.cross(a.axis).norm() -
                     b.r1 * n.cross(b.axis).norm();
  return gap >= d - (1e-12 * d + 1e-15);
}

// parallel disks: closed form. Their faces overlap in projection (any point of the overlap
// is closest: take the middle of the overlap along the centre line) or the rims are closest.
ClosestPoints parallel_closest(const CoreDisk& a, const CoreDisk& b) {
  const Vec3& n = a.axis;
  const Vec3 delta = b.centre - a.centre;
  const double h = delta.dot(n);
  const Vec3 lateral = delta - h * n;
  const double rho = lateral.norm();
  const Vec3 dir = perpendicular_unit(delta, n);
  if (rho <= a.r1 + b.r1) {
    const double t = 0.5 * (std::max(-a.r1, rho - b.r1) + std::min(a.r1, rho + b.r1));
    const Vec3 on_a = a.centre + t * dir;
    return {on_a, on_a + h * n, std::abs(h)};
  }
  const Vec3 on_a = a.centre + a.r1 * dir, on_b = b.centre - b.r1 * dir;
  return {on_a, on_b, (on_b - on_a).norm()};
}

// non-parallel disks intersect when their chords on the line where the planes meet overlap;
// returns true and the middle of the common chord
bool disks_intersect(const CoreDisk& a, const CoreDisk& b, const Vec3& cross, Vec3& point) {
  const double sin2 = cross.squaredNorm();
  const Vec3 e = cross / std::sqrt(sin2);
  // point of the line nearest a's centre: on a's plane, and on b's plane because
  // b.axis . (cross x a.axis) = |cross|^2
  const Vec3 m = (b.axis.dot(b.centre - a.centre) / sin2) * cross.cross(a.axis);
  const double ha2 = a.r1 * a.r1 - m.squaredNorm();
  if (ha2 < 0.0) return false;
  const Vec3 mb = m - (b.centre - a.centre);
  const double tb = -mb.dot(e);
  const double hb2 = b.r1 * b.r1 - (mb.squaredNorm() - tb * tb);
  if (hb2 < 0.0) return false;
  const double ha = std::sqrt(ha2), hb = std::sqrt(hb2);
  const double lo = std::max(-ha, tb - hb), hi = std::min(ha, tb + hb);
  if (lo > hi) return false;
  point = a.centre + m + 0.5 * (lo + hi) * e;
  return true;
}

// ---- circular segments ----
//
// segment {x >= cos(alpha)} of the unit circle, half angle alpha in [0, pi]; moments about its
// chord (u = x - cos(alpha) >= 0). The strip at x = cos(t) has height 2 sin(t) and width
// sin(t) dt, so each moment is an integral over t in [0, alpha] of 2 sin^2(t) times 1,
// (cos t - cos alpha), (cos t - cos alpha)^2, and of (2/3) sin^4(t) for y^2:
//   area    = alpha - sin(2 alpha)/2
//   int u   = sin(alpha) - sin^3(alpha)/3 - alpha cos(alpha)
//   int u^2 = 3 alpha/4 + alpha cos(2 alpha)/2 - 7 sin(2 alpha)/12 - sin(4 alpha)/48
//   int y^2 = alpha/4 - sin(2 alpha)/6 + sin(4 alpha)/48
// For small alpha the terms cancel to O(alpha^3 .. alpha^7), so there their Taylor series
// (sympy) take over; at the switch both are good to ~3e-11 relative.
constexpr double series_below = 0.2;

struct Segment {
  double area, u1, u2, y2;
};

// from the half angle's sine and cosine (the half chord and the chord's offset over r)
Segment unit_segment(double s, double c) {
  const double alpha = std::atan2(s, c);
  if (alpha < series_below) {
    const double a2 = alpha * alpha, a3 = a2 * alpha, a5 = a3 * a2, a7 = a5 * a2;
    const double area =
        a3 * (2.0 / 3 + a2 * (-2.0 / 15 + a2 * (4.0 / 315 + a2 * (-2.0 / 2835 + a2 * 4.0 / 155925))));
    const double u1 =
        a5 * (2.0 / 15 + a2 * (-11.0 / 315 +
                               a2 * (17.0 / 3780 + a2 * (-461.0 / 1247400 + a2 * 8303.0 / 389188800))));
    const double u2 =
        a7 * (4.0 / 105 +
              a2 * (-4.0 / 315 + a2 * (4.0 / 1925 + a2 * (-64.0 / 289575 + a2 * 1208.0 / 70945875))));
    const double y2 =
        a5 * (2.0 / 15 +
              a2 * (-4.0 / 63 + a2 * (2.0 / 135 + a2 * (-68.0 / 31185 + a2 * 124.0 / 552825))));
    return {area, u1, u2, y2};
  }
  const double s2 = 2.0 * s * c, c2 = (c - s) * (c + s), s4 = 2.0 * s2 * c2;
  return {alpha - 0.5 * s2, s - s * s * s / 3.0 - alpha * c,
          0.75 * alpha + 0.5 * alpha * c2 - 7.0 / 12.0 * s2 - s4 / 48.0,
          0.25 * alpha - s2 / 6.0 + s4 / 48.0};
}

// ---- 4-point manifold ----

// points centroid +- sqrt(2) s1, +- sqrt(2) s2 with weights 1/4, where s1, s2 are the columns
// of the symmetric square root of the covariance (second moments / area): the rule then has
// the region's area, centroid and second moments, so it integrates a linear pressure (force
// and moment) exactly. The symmetric root in a fixed frame, rather than principal axes, keeps
// the points still when the region is (nearly) round and its principal axes are undefined.
std::array<Vec3, 4> quadrature_offsets(const Vec3& f1, const Vec3& f2, double c11, double c12,
                                       double c22) {
  // sqrt of a 2x2 symmetric positive semi-definite C: (C + sqrt(det) I) / sqrt(tr + 2 sqrt(det))
  const double sd = std::sqrt(std::max(0.0, c11 * c22 - c12 * c12));
  const double t = std::sqrt(c11 + c22 + 2.0 * sd);
  const double k = t > 0.0 ? std::numbers::sqrt2 / t : 0.0;
  const Vec3 s1 = k * ((c11 + sd) * f1 + c12 * f2);
  const Vec3 s2 = k * (c12 * f1 + (c22 + sd) * f2);
  return {s1, -s1, s2, -s2};
}

// in-plane frame of a plane with unit normal n, fixed by a world direction w
void plane_frame(const Vec3& n, const Vec3& w, Vec3& f1, Vec3& f2) {
  f1 = perpendicular_unit(w, n);
  f2 = n.cross(f1);
}

// Raw moments (area, first, second) of the part of a planar region where the linear field
// f(u, v) = f0 + fu u + fv v is positive. The region is the overlap of circle a (centre 0,
// radius ra) and circle b (centre (d, 0), radius rb), or the smaller circle when one holds
// the other. Each piece of the region is swept by chords across u, parametrised by the angle
// on the circle that bounds it (u = c + r cos t, half-width r sin t, du = r sin t dt), which
// makes the integrand smooth at the tips; each chord, clipped by the line f = 0, has
// closed-form moments in v. Gauss-Legendre with 8 nodes per piece.
struct RegionMoments {
  double area = 0, u = 0, v = 0, uu = 0, uv = 0, vv = 0;
};

RegionMoments positive_part_moments(double ra, double rb, double d, double f0, double fu, double fv) {
  static constexpr double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                   -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                   0.7966664774136267,  0.9602898564975363};
  static constexpr double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                   0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                   0.2223810344533745, 0.1012285362903763};
  RegionMoments m;
  // pressed everywhere (the field is positive on a whole circle holding the region): the
  // closed forms of the overlap
  const double grad = std::hypot(fu, fv);
  if (f0 - ra * grad > 0.0 || f0 + fu * d - rb * grad > 0.0) {
    const CircleOverlap o = circle_overlap(ra, rb, d);
    m.area = o.area;
    m.u = o.area * o.centroid_x;
    m.uu = o.i_along + o.area * o.centroid_x * o.centroid_x;
    m.vv = o.i_across;
    return m;
  }
  // one piece: u = c + sign r cos t for t in [0, t_max]
  auto piece = [&](double c, double sign, double r, double t_max) {
    const double h = 0.5 * t_max;
    for (int k = 0; k < 8; ++k) {
      const double t = h * (gx[k] + 1.0);
      const double u = c + sign * r * std::cos(t);
      const double w = r * std::sin(t);
      const double jac = gw[k] * h * r * std::sin(t);
      double lo = -w, hi = w;
      const double g = f0 + fu * u;
      if (std::abs(fv) > 1e-300) {
        const double cut = -g / fv;
        if (fv > 0.0) lo = std::max(lo, cut);
        else hi = std::min(hi, cut);
      } else if (g <= 0.0) {
        continue;
      }
      if (hi <= lo) continue;
      const double len = hi - lo, sv = 0.5 * (hi * hi - lo * lo), svv = (hi * hi * hi - lo * lo * lo) / 3.0;
      m.area += jac * len;
      m.u += jac * u * len;
      m.v += jac * sv;
      m.uu += jac * u * u * len;
      m.uv += jac * u * sv;
      m.vv += jac * svv;
    }
  };
  if (d + std::min(ra, rb) <= std::max(ra, rb)) {
    // one circle inside the other: the smaller one, whole
    if (ra <= rb) piece(0.0, 1.0, ra, pi);
    else piece(d, 1.0, rb, pi);
    return m;
  }
  if (d >= ra + rb) return m;
  const double uc = (d * d + ra * ra - rb * rb) / (2.0 * d);  // the chord through the corners
  piece(0.0, 1.0, ra, std::acos(std::clamp(uc / ra, -1.0, 1.0)));
  piece(d, -1.0, rb, std::acos(std::clamp((d - uc) / rb, -1.0, 1.0)));
  return m;
}

// Face-to-face manifold of two nearly parallel floes. The contact is a pressure proportional
// to the overlap delta(p) over the part of the faces' overlap (projected on the mid plane,
// normal m from a to b) where delta > 0. Four points with that part's area, centroid and
// second moments carry it: they
// integrate the linear delta exactly (force and moment), and as the floe tilts the part
// shrinks toward the loaded edge, so the points follow the support out to the overlap's
// boundary. Overlaps are measured along the mean axis m and the force acts along `normal`
// (the mean axis too: the closest-point direction, which flips between the two faces, made
// the energy balance worse where floes land tilted). False when nothing is pressed.
bool face_manifold(const CoreDisk& a, double r2a, const CoreDisk& b, double r2b, const Vec3& m,
                   const Vec3& normal, double weight, ContactGeometry& g) {
  const Vec3 mid = 0.5 * (a.centre + b.centre);
  const Vec3 pa = a.centre - (a.centre - mid).dot(m) * m;
  const Vec3 pb = b.centre - (b.centre - mid).dot(m) * m;
  const Vec3 line = pb - pa;
  const double d = line.norm();
  if (d >= a.r1 + b.r1) return false;

  // world y fixes the frame: degenerate only for floes standing with faces across the width
  Vec3 f1, f2;
  plane_frame(m, Vec3::UnitY(), f1, f2);
  const Vec3 e = d > 1e-12 * (a.r1 + b.r1) ? Vec3(line / d) : f1;
  const Vec3 e_across = m.cross(e);

  // |m . axis| >= 1/sqrt(2) since m is the mean of the sign-aligned axes: no division by 0
  const double ma = m.dot(a.axis), mb = m.dot(b.axis);
  const double reach = r2a + r2b;
  // overlap at p: the ray p + t m meets plane a at t_a and plane b at t_b
  auto overlap_at = [&](const Vec3& p, double& t_a) {
    t_a = (a.centre - p).dot(a.axis) / ma;
    const double t_b = (b.centre - p).dot(b.axis) / mb;
    return reach - (t_b - t_a);
  };
  double t;
  const double f0 = overlap_at(pa, t);
  const double fu = overlap_at(pa + e, t) - f0;
  const double fv = overlap_at(pa + e_across, t) - f0;
  const RegionMoments r = positive_part_moments(a.r1, b.r1, d, f0, fu, fv);
  const double full = circle_overlap(a.r1, b.r1, d).area;
  if (!(r.area > 1e-12 * full)) return false;
  // the pressure k delta / full: a flat stack has stiffness k, and the elastic energy
  // (k / full) int delta^2 / 2 over the pressed part is the potential of these forces while
  // the overlap keeps its shape (delta vanishes where the pressed part grows or shrinks)
  weight *= std::min(1.0, r.area / full);

  const double cu = r.u / r.area, cv = r.v / r.area;
  const double suu = r.uu / r.area - cu * cu, suv = r.uv / r.area - cu * cv, svv = r.vv / r.area - cv * cv;
  const Vec3 centroid = pa + cu * e + cv * e_across;
  // covariance written in (f1, f2)
  const double e1 = e.dot(f1), e2 = e.dot(f2), x1 = e_across.dot(f1), x2 = e_across.dot(f2);
  const double c11 = suu * e1 * e1 + 2 * suv * e1 * x1 + svv * x1 * x1;
  const double c12 = suu * e1 * e2 + suv * (e1 * x2 + x1 * e2) + svv * x1 * x2;
  const double c22 = suu * e2 * e2 + 2 * suv * e2 * x2 + svv * x2 * x2;
  const auto offsets = quadrature_offsets(f1, f2, c11, c12, c22);

  for (int i = 0; i < 4; ++i) {
    const Vec3 p = centroid + offsets[i];
    double t_a;
    const double overlap = overlap_at(p, t_a);
    g.points[g.count++] = {p + (t_a + r2a - 0.5 * overlap) * m, normal, overlap, 0.25 * weight};
  }
  return true;
}

// share of a contact carried by the single closest-point contact, from the angle (rad) by
// which the pair is off face to face: 0 up to half the face angle, 1 from the face angle on,
// smooth between, so nothing jumps when a tilting floe goes from face contact to rim contact
double single_point_share(double angle, double face_angle) {
  const double s = std::clamp((angle - 0.5 * face_angle) / (0.5 * face_angle), 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// d(single_point_share)/d(angle), 1/rad
double single_point_share_rate(double angle, double face_angle) {
  const double half = 0.5 * face_angle;
  const double s = (angle - half) / half;
  return s > 0.0 && s < 1.0 ? 6.0 * s * (1.0 - s) / half : 0.0;
}

// the same from the cosine of the angle off face to face, with the trigonometry only where the
// two hand over (cos(face/2) = sqrt((1 + cos face)/2))
double single_point_share_cos(double cos_off, double parallel_cos) {
  if (parallel_cos >= 1.0) return 1.0;  // no face angle: always the single point
  if (cos_off >= std::sqrt(0.5 * (1.0 + parallel_cos))) return 0.0;
  if (cos_off <= parallel_cos) return 1.0;
  return single_point_share(std::acos(cos_off), std::acos(parallel_cos));
}

}  // namespace

Vec3 point_disk_closest(const Vec3& p, const CoreDisk& d) {
  const Vec3 v = p - d.centre;
  const Vec3 w = v - v.dot(d.axis) * d.axis;
  const double rho2 = w.squaredNorm();
  if (rho2 <= d.r1 * d.r1) return d.centre + w;
  return d.centre + (d.r1 / std::sqrt(rho2)) * w;
}

ClosestPoints disk_disk_closest(const CoreDisk& a_world, const CoreDisk& b_world) {
  // work about a's centre: floe positions reach hundreds of metres, the geometry is ~1 m
  const Vec3 origin = a_world.centre;
  const CoreDisk a{Vec3::Zero(), a_world.axis, a_world.r1};
  const CoreDisk b{b_world.centre - origin, b_world.axis, b_world.r1};
  auto pair = [&](const Vec3& on_a, const Vec3& on_b) {
    return ClosestPoints{on_a + origin, on_b + origin, (on_b - on_a).norm()};
  };

  // a point (sphere limit) against a disk: closed form
  if (a.r1 <= 0.0) return pair(a.centre, point_disk_closest(a.centre, b));
  if (b.r1 <= 0.0) return pair(point_disk_closest(b.centre, a), b.centre);

  const Vec3 cross = a.axis.cross(b.axis);
  if (cross.squaredNorm() <= parallel_sin * parallel_sin) {
    const ClosestPoints c = parallel_closest(a, b);
    return pair(c.on_a, c.on_b);
  }
  Vec3 common;
  if (disks_intersect(a, b, cross, common)) return pair(common, common);

  // disjoint and not parallel: a closest pair interior to both faces would need the
  // separation along both axes, so one of the two points is on a rim. Cheap candidates
  // first, each taken only when proven closest: the rim point lowest over the other's face
  // (a tilted floe resting on another), then the rim minimum found downhill from the
  // direction toward the other disk (side by side)
  const double sin_ab = cross.norm();
  Vec3 low, under;
  if (rim_over_face(a, b, sin_ab, low, under) && proven_closest(a, b, low, under))
    return pair(low, under);
  if (rim_over_face(b, a, sin_ab, low, under) && proven_closest(a, b, under, low))
    return pair(under, low);

  const Vec3 delta = b.centre - a.centre;
  const Rim rim_a = make_rim(a, delta), rim_b = make_rim(b, -delta);
  RimPoint near;
  if (rim_downhill(rim_a, b, near) && proven_closest(a, b, near.p, near.q))
    return pair(near.p, near.q);
  if (rim_downhill(rim_b, a, near) && proven_closest(a, b, near.q, near.p))
    return pair(near.q, near.p);

  // otherwise search both rims whole
  const RimPoint from_a = rim_global(rim_a, b), from_b = rim_global(rim_b, a);
  return from_a.d2 <= from_b.d2 ? pair(from_a.p, from_a.q) : pair(from_b.q, from_b.p);
}

ClosestPoints disk_plane_closest(const CoreDisk& a, double plane_x) {
  const Vec3 ex = Vec3::UnitX();
  const Vec3 w = ex - ex.dot(a.axis) * a.axis;
  const double len = w.norm();
  // a disk flat against the plane: every face point is extreme, take the centre
  const Vec3 extreme = len > 1e-12 ? Vec3(a.centre + (a.r1 / len) * w) : a.centre;
  return {extreme, Vec3(plane_x, extreme.y(), extreme.z()), plane_x - extreme.x()};
}

CircleOverlap circle_overlap(double r_a, double r_b, double d) {
  CircleOverlap o;
  if (!(r_a > 0.0 && r_b > 0.0) || d >= r_a + r_b) return o;
  if (d <= std::abs(r_a - r_b)) {
    // the smaller circle lies inside the larger one
    const double r = std::min(r_a, r_b);
    o.area = pi * r * r;
    o.centroid_x = r_a <= r_b ? 0.0 : d;
    o.i_along = o.i_across = 0.25 * pi * r * r * r * r;
    return o;
  }
  // lens: the segment of a beyond the radical line x = x_r plus the segment of b before it,
  // the half chord by Heron's formula and the half angles by atan2 (accurate for thin lenses).
  // Each factor is a difference of inputs taken once, so d near 0, |r_a - r_b| or r_a + r_b
  // loses nothing; the half angles' (sin, cos) are normalised so that they agree.
  const double sum = r_a + r_b, diff = r_a - r_b;
  const double x_r = 0.5 * (d + diff * sum / d);
  const double chord2 = (sum - d) * (sum + d) * (d - diff) * (d + diff) / (4.0 * d * d);
  const double half_chord = std::sqrt(std::max(0.0, chord2));
  auto segment = [&](double offset) {
    const double len = std::sqrt(half_chord * half_chord + offset * offset);
    return unit_segment(half_chord / len, offset / len);
  };
  const Segment sa = segment(x_r), sb = segment(d - x_r);
  const double a2 = r_a * r_a, b2 = r_b * r_b;
  o.area = a2 * sa.area + b2 * sb.area;
  if (!(o.area > 0.0)) return CircleOverlap{};
  // moments in xi = x - x_r: segment a lies at xi >= 0, segment b (mirrored) at xi <= 0
  const double xi1 = a2 * r_a * sa.u1 - b2 * r_b * sb.u1;
  const double xi2 = a2 * a2 * sa.u2 + b2 * b2 * sb.u2;
  const double xi_bar = xi1 / o.area;
  o.centroid_x = x_r + xi_bar;
  o.i_along = std::max(0.0, xi2 - o.area * xi_bar * xi_bar);
  o.i_across = a2 * a2 * sa.y2 + b2 * b2 * sb.y2;
  return o;
}

ContactGeometry floe_floe_contact(const CoreDisk& a, double r2a, const CoreDisk& b, double r2b,
                                  double parallel_cos) {
  ContactGeometry g;
  const ClosestPoints cp = disk_disk_closest(a, b);
  g.distance = cp.distance;
  const double reach = r2a + r2b;
  if (cp.distance >= reach) return g;

  const double cos_ab = a.axis.dot(b.axis);
  const bool parallel = std::abs(cos_ab) >= parallel_cos;
  // |a + b| >= sqrt(2) once b is turned to the side of a
  Vec3 mean = (a.axis + std::copysign(1.0, cos_ab) * b.axis).normalized();
  const Vec3 delta = b.centre - a.centre;
  const double scale = a.r1 + b.r1 + reach;

  Vec3 n;
  if (cp.distance > 1e-9 * scale) {
    n = (cp.on_b - cp.on_a) / cp.distance;
  } else {
    // the cores touch or cut each other: no closest direction, fall back on the geometry
    g.cores_intersect = true;
    const double dn = delta.norm();
    n = parallel ? mean : dn > 1e-9 * scale ? Vec3(delta / dn) : b.axis;
    if (n.dot(delta) < 0.0) n = -n;
  }
  if (mean.dot(n) < 0.0) mean = -mean;

  // face to face: parallel axes, and the closest direction along them (not side by side);
  // between half the face angle and the face angle the manifold hands over to the single point
  const double overlap = reach - cp.distance;
  const ContactPoint single{cp.on_a + (r2a - 0.5 * overlap) * n, n, overlap, 1.0};
  // off by the larger of the two angles: between the axes, and between the mean axis and n
  const double cos_off = std::min(std::min(1.0, std::abs(cos_ab)), std::clamp(mean.dot(n), -1.0, 1.0));
  const double share = single_point_share_cos(cos_off, std::clamp(parallel_cos, -1.0, 1.0));
  if (share < 1.0 && face_manifold(a, r2a, b, r2b, mean, mean, 1.0 - share, g)) {
    if (share > 0.0) {
      const int manifold = g.count;
      g.points[g.count++] = {single.point, single.normal, single.overlap, share};
      // the hand-over's couple, where the angle between the axes sets the share (theta =
      // acos |a . b|: turning a by e changes it by -sign(a . b) e . (a x b) / sin(theta), b
      // the other way). Where the angle between the mean axis and n sets it (floes sliding
      // apart side by side) the share moves with the positions too; that part has no couple.
      const Vec3 axb = a.axis.cross(b.axis);
      const double sin_theta = axb.norm();
      if (std::abs(cos_ab) <= mean.dot(n) && sin_theta > 0.0) {
        const double rate = single_point_share_rate(std::acos(std::min(1.0, std::abs(cos_ab))),
                                                    std::acos(std::clamp(parallel_cos, -1.0, 1.0)));
        if (rate > 0.0) {
          g.manifold_points = manifold;
          g.manifold_share = 1.0 - share;
          g.blend_rate = rate;
          g.blend_axis = std::copysign(1.0, cos_ab) * axb / sin_theta;
        }
      }
    }
    return g;
  }
  g.count = 1;
  g.points[0] = single;
  return g;
}

ContactGeometry floe_barrier_contact(const CoreDisk& a, double r2a, double plane_x,
                                     double parallel_cos) {
  ContactGeometry g;
  const ClosestPoints cp = disk_plane_closest(a, plane_x);
  g.distance = cp.distance;
  if (cp.distance >= r2a) return g;
  g.cores_intersect = cp.distance <= 0.0;
  const Vec3 ex = Vec3::UnitX();
  const double overlap = r2a - cp.distance;
  const ContactPoint single{cp.on_a + (r2a - 0.5 * overlap) * ex, ex, overlap, 1.0};

  const double share = single_point_share_cos(std::min(1.0, std::abs(a.axis.x())), std::clamp(parallel_cos, -1.0, 1.0));
  if (a.r1 > 0.0 && share < 1.0) {
    // nearly flat against the wall: the pressed part of the face (where r2 reaches past the
    // wall), world z fixing the face's frame, carried by four points as in face_manifold
    Vec3 f1, f2;
    plane_frame(a.axis, Vec3::UnitZ(), f1, f2);
    const double f0 = r2a - (plane_x - a.centre.x());
    const RegionMoments r = positive_part_moments(a.r1, a.r1, 0.0, f0, f1.x(), f2.x());
    const double full = std::numbers::pi * a.r1 * a.r1;
    if (r.area > 1e-12 * full) {
      const double pressed = std::min(1.0, r.area / full);
      const double cu = r.u / r.area, cv = r.v / r.area;
      const auto offsets = quadrature_offsets(f1, f2, r.uu / r.area - cu * cu, r.uv / r.area - cu * cv,
                                              r.vv / r.area - cv * cv);
      const Vec3 centroid = a.centre + cu * f1 + cv * f2;
      for (int i = 0; i < 4; ++i) {
        const Vec3 q = centroid + offsets[i];
        const double o = r2a - (plane_x - q.x());
        g.points[g.count++] = {q + (r2a - 0.5 * o) * ex, ex, o, 0.25 * (1.0 - share) * pressed};
      }
      if (share > 0.0) {
        ContactPoint s = single;
        s.weight = share;
        g.points[g.count++] = s;
        // the hand-over's couple: theta = acos |a_x|; turning the floe by e changes a by
        // e x a and theta by -sign(a_x) e . (a x e_x) / sin(theta)
        const double c = std::min(1.0, std::abs(a.axis.x()));
        const Vec3 axe = a.axis.cross(ex);
        const double sin_theta = axe.norm();
        const double rate = single_point_share_rate(std::acos(c), std::acos(std::clamp(parallel_cos, -1.0, 1.0)));
        if (rate > 0.0 && sin_theta > 0.0) {
          g.manifold_points = 4;
          g.manifold_share = 1.0 - share;
          g.blend_rate = rate;
          g.blend_axis = std::copysign(1.0, a.axis.x()) * axe / sin_theta;
        }
      }
      return g;
    }
  }
  g.count = 1;
  g.points[0] = single;
  return g;
}

}  // namespace pancake
