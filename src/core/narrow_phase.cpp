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

// the lateral offset, over r1a + r1b, from which the face manifold hands over to the single
// point (it has handed over at 1, where the projected faces stop overlapping: side by side)
constexpr double lateral_share_from = 0.75;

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
  // Newton's error after a step is of the order of the step squared (times the slope's
  // curvature ratio, ~1 per radian here): after a Newton step under 1e-5 m along the rim the
  // point is within ~1e-10 m, far below anything a contact feels, and the steps that would
  // follow only polish round-off
  const double newton_tol = 1e-5 / rim.r;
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
    if (at_x.slope == 0.0 || last_step < tol || (newton && last_step < newton_tol)) break;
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

// the local minimum of d2 reached by Newton's steps from the rim's first direction, without a
// bracket: for a start near it (the pair's closest direction at the last step, a contact's
// point moves little in a step), two or three points of the rim instead of the walk's five or
// six. False where a step is not downhill toward a minimum or is long (a start far from any),
// or where the steps do not settle; the caller then searches as without the start
bool rim_newton(const Rim& rim, const CoreDisk& other, RimPoint& out) {
  // the same stop as refine_rim's: after a step under 1e-5 m along the rim, the point is within
  // ~1e-10 m of the minimum
  const double newton_tol = 1e-5 / rim.r;
  constexpr double longest = 0.25;  // rad: a minimum farther than this is left to the walk
  Eigen::Vector2d x(1.0, 0.0);
  RimPoint at_x = rim_point(rim, 1.0, 0.0, other);
  for (int it = 0; it < 6; ++it) {
    if (at_x.slope == 0.0) break;
    if (!(at_x.curvature > 0.0)) return false;
    const double step = -at_x.slope / at_x.curvature;
    if (!(std::abs(step) < longest)) return false;
    x = (x + step * Eigen::Vector2d(-x.y(), x.x())).normalized();
    at_x = rim_point(rim, x.x(), x.y(), other);
    if (std::abs(step) < newton_tol) {
      out = at_x;
      return true;
    }
  }
  if (at_x.slope != 0.0) return false;
  out = at_x;
  return true;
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

ClosestPoints disk_disk_closest(const CoreDisk& a_world, const CoreDisk& b_world, const Vec3* start) {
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

  // from the pair's last closest direction, where given: a's rim point farthest along it
  if (start && start->squaredNorm() > 0.0) {
    RimPoint near;
    if (rim_newton(make_rim(a, *start), b, near) && proven_closest(a, b, near.p, near.q)) return pair(near.p, near.q);
  }
  const Vec3 delta = b.centre - a.centre;
  const Rim rim_a = make_rim(a, delta);
  RimPoint near;
  if (rim_downhill(rim_a, b, near) && proven_closest(a, b, near.p, near.q))
    return pair(near.p, near.q);
  // (b's rim only now: a's walk proves nearly every pair that comes this far)
  const Rim rim_b = make_rim(b, -delta);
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

ContactGeometry floe_floe_contact(const CoreDisk& a, double r2a, const CoreDisk& b, double r2b,
                                  double parallel_cos, Vec3* separation, const Vec3* start) {
  ContactGeometry g;
  const double reach = r2a + r2b;
  const Vec3 delta = b.centre - a.centre;
  // The disks' extents along the centre line bound their distance from below (convex sets).
  // Past reach no single point presses, and past pressing_distance (reach and the face
  // window, half of r2 beyond a rim, core/face_contact.hpp, as the sides of a right angle) no
  // face point either. Most pairs the neighbour list holds are of this kind, and need no more.
  const double dn = delta.norm();
  const Vec3 centre_line = dn > 0.0 ? Vec3(delta / dn) : Vec3::Zero();
  const double gap = dn > 0.0 ? dn - a.r1 * centre_line.cross(a.axis).norm() - b.r1 * centre_line.cross(b.axis).norm()
                              : -reach;
  // (g filled in place: every return below is of g, so that it is built where the caller
  // wants it, not copied there)
  auto apart = [&](double lower_bound) {
    g.distance = lower_bound;
    g.single = {a.centre + (0.5 * dn) * centre_line, centre_line, reach - lower_bound};
    g.normal = centre_line;
  };
  if (gap >= pressing_distance(r2a, r2b)) {
    g.share = g.share_theta = g.share_lambda = 1.0;
    apart(gap);
    return g;
  }
  const double cos_ab = a.axis.dot(b.axis);
  const double sign_ab = std::copysign(1.0, cos_ab);
  const Vec3 b_axis = sign_ab * b.axis;  // b's axis turned to a's side

  // the single point's share: from the angle between the axes, then the lateral offset
  const double pcos = std::clamp(parallel_cos, -1.0, 2.0);
  const double cos_theta = std::min(1.0, std::abs(cos_ab));
  g.share_theta = a.r1 + b.r1 > 0.0 ? single_point_share_cos(cos_theta, pcos) : 1.0;
  const Vec3 axb = a.axis.cross(b.axis);
  const double sin_theta = axb.norm();
  const double ha = delta.dot(a.axis);
  if (g.share_theta < 1.0) {
    const double hb = delta.dot(b_axis);
    const double rho2 = std::max(0.0, delta.squaredNorm() - 0.5 * (ha * ha + hb * hb));
    const double rho = std::sqrt(rho2);
    const double t = (rho / (a.r1 + b.r1) - lateral_share_from) / (1.0 - lateral_share_from);
    if (t >= 1.0) {
      g.share_lambda = 1.0;
    } else if (t > 0.0) {
      g.share_lambda = t * t * (3.0 - 2.0 * t);
      // ds/drho^2 = ds/dt dt/drho drho/drho^2
      g.rate_lambda = 6.0 * t * (1.0 - t) / ((1.0 - lateral_share_from) * (a.r1 + b.r1)) / (2.0 * rho);
      g.rho2_by_centre_b = 2.0 * delta - ha * a.axis - hb * b_axis;
      g.rho2_by_turn_a = -ha * a.axis.cross(delta);
      g.rho2_by_turn_b = -hb * b_axis.cross(delta);
    }
    if (g.share_theta > 0.0) {
      // theta = acos |a . b|: turning a by e changes it by -sign(a . b) e . (a x b) / sin(theta)
      const double rate = single_point_share_rate(std::acos(cos_theta), std::acos(std::min(1.0, pcos)));
      if (rate > 0.0 && sin_theta > 0.0) {
        g.rate_theta = rate;
        g.theta_axis = sign_ab * axb / sin_theta;
      }
    }
  }
  g.share = 1.0 - (1.0 - g.share_theta) * (1.0 - g.share_lambda);

  bool face = false;
  if (g.share < 1.0) {
    // the faces: each core disk lies within r1 sin(theta) of the plane through its centre
    // parallel to the other's face, so none of its points is in reach when that plane is
    // farther than reach + r1 sin(theta) from the other's centre
    const double hb = -delta.dot(b.axis);
    g.side_a = std::copysign(1.0, ha);
    g.side_b = std::copysign(1.0, hb);
    face = std::abs(hb) - a.r1 * sin_theta < reach || std::abs(ha) - b.r1 * sin_theta < reach;
    const Vec3 mean = (a.axis + b_axis).normalized();
    g.sign_ab = sign_ab;
    g.side_m = mean.dot(delta) < 0.0 ? -1.0 : 1.0;
    g.normal = g.side_m * mean;
  }
  // Out of the faces' reach, the single point presses nowhere either when the pair is apart
  // along the centre line or along either axis (on a's axis b's disk spans r1b sin(theta)
  // either side of its centre's height, a's none): a third of the pairs left in a pile
  if (!face) {
    const double along_a = std::abs(ha) - b.r1 * sin_theta;
    const double along_b = std::abs(delta.dot(b.axis)) - a.r1 * sin_theta;
    const double bound = std::max(gap, std::max(along_a, along_b));
    if (g.share == 0.0) {
      // the faces alone, out of reach: not touching, and apart by at least the same bound
      // (which the contact stage's skip of pairs proven apart reads)
      g.distance = bound;
    } else {
      if (bound >= reach) {
        apart(bound);
        return g;
      }
      // along the given direction, usually last step's closest one: the near misses of a
      // pile (rims passing within a few centimetres, their extents along the centre line and
      // the axes overlapping) barely move in a step, and this bounds most of them apart. The
      // margin is far above the bound's round-off, and the closest points' distance is never
      // below the bound, so a pair let through here would have been found apart there too
      if (separation && separation->squaredNorm() > 0.0) {
        const Vec3& n = *separation;
        const double along_n = n.dot(delta) - a.r1 * n.cross(a.axis).norm() - b.r1 * n.cross(b.axis).norm();
        if (along_n >= reach + 1e-12 * (a.r1 + b.r1 + reach)) {
          apart(along_n);
          return g;
        }
      }
    }
  }
  if (g.share > 0.0) {
    const ClosestPoints cp = disk_disk_closest(a, b, start);
    g.distance = cp.distance;
    const double scale = a.r1 + b.r1 + reach;
    Vec3 n;
    if (cp.distance > 1e-9 * scale) {
      n = (cp.on_b - cp.on_a) / cp.distance;
      if (separation) *separation = n;
    } else {
      // the cores touch or cut each other: no closest direction, fall back on the geometry
      g.cores_intersect = true;
      const double dn = delta.norm();
      n = dn > 1e-9 * scale ? Vec3(delta / dn) : b.axis;
    }
    const double overlap = reach - cp.distance;
    g.single = {cp.on_a + (r2a - 0.5 * overlap) * n, n, overlap};
    if (overlap > 0.0) g.touching = true;
    if (!face) g.normal = n;
  }
  if (face) g.touching = true;
  return g;
}

ContactGeometry sphere_sphere_contact(const Vec3& ca, const Vec3& cb, double r2a, double r2b) {
  // floe_floe_contact's steps with r1 = 0: the share is 1 (no face), and the closest points
  // of the core "disks" are their centres, as disk_disk_closest gives them (about a's centre)
  ContactGeometry g;
  const double reach = r2a + r2b;
  const Vec3 delta = cb - ca;
  const double dn = delta.norm();
  if (!(dn < reach)) {
    g.distance = dn;
    return g;
  }
  const Vec3 on_b = delta + ca;
  g.distance = dn;
  Vec3 n;
  if (g.distance > 1e-9 * reach) {
    n = (on_b - ca) / g.distance;
  } else {
    // the centres coincide: no direction to push apart along (floe_floe_contact falls back
    // on b's axis; a sphere's is its orientation's z, which this call does not have: +z)
    g.cores_intersect = true;
    n = dn > 1e-9 * reach ? Vec3(delta / dn) : Vec3::UnitZ();
  }
  const double overlap = reach - g.distance;
  g.single = {ca + (r2a - 0.5 * overlap) * n, n, overlap};
  g.normal = n;
  g.touching = overlap > 0.0;
  return g;
}

ContactGeometry floe_barrier_contact(const CoreDisk& a, double r2a, double plane_x,
                                     double parallel_cos) {
  ContactGeometry g;
  const Vec3 ex = Vec3::UnitX();
  g.normal = ex;
  const double pcos = std::clamp(parallel_cos, -1.0, 2.0);
  const double c = std::min(1.0, std::abs(a.axis.x()));
  g.share_theta = a.r1 > 0.0 ? single_point_share_cos(c, pcos) : 1.0;
  g.share = g.share_theta;
  if (g.share > 0.0 && g.share < 1.0) {
    // theta = acos |a_x|; turning the floe by e changes a by e x a and theta by
    // -sign(a_x) e . (a x e_x) / sin(theta)
    const Vec3 axe = a.axis.cross(ex);
    const double sin_theta = axe.norm();
    const double rate = single_point_share_rate(std::acos(c), std::acos(std::min(1.0, pcos)));
    if (rate > 0.0 && sin_theta > 0.0) {
      g.rate_theta = rate;
      g.theta_axis = std::copysign(1.0, a.axis.x()) * axe / sin_theta;
    }
  }
  // the face: its points reach at most r1 sqrt(1 - a_x^2) past the centre in x
  if (g.share < 1.0 && a.centre.x() + a.r1 * std::sqrt(std::max(0.0, 1.0 - c * c)) + r2a > plane_x)
    g.touching = true;
  if (g.share > 0.0) {
    const ClosestPoints cp = disk_plane_closest(a, plane_x);
    g.distance = cp.distance;
    g.cores_intersect = cp.distance <= 0.0;
    const double overlap = r2a - cp.distance;
    g.single = {cp.on_a + (r2a - 0.5 * overlap) * ex, ex, overlap};
    if (overlap > 0.0) g.touching = true;
  }
  return g;
}

}  // namespace pancake
