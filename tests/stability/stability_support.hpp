// The stability suite's watcher (SPEC §8): steps a World and checks, after every step, what
// a hard case must keep, independently of the core's own bookkeeping:
//   - every position, orientation and velocity is finite;
//   - no core disk touches another core disk or the barrier plane (the sphero-disk's
//     distance between cores stays > 0: overlap delta < r2a + r2b), measured here with the
//     narrow phase's closest-point routine on the nearest periodic image;
//   - no floe tunnels: for a pair within contact reach at two consecutive steps the direction
//     between the closest points never reverses, and a floe's centre that lies over another
//     floe's face (radially inside its core disk) never changes side of that floe's plane
//     (it would have passed through the core disk); no centre passes the barrier plane;
//   - the deepest overlap of each kind, the largest speed and the ledger's balance error over
//     the run, for the test to compare with the bound its physics implies.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/contact_law.hpp"
#include "core/narrow_phase.hpp"
#include "core/scene_builders.hpp"
#include "core/world.hpp"

namespace pancake::stability {

using testing::bare_scene;
using testing::contact_scene;
using testing::floe_at;

inline constexpr double inf = std::numeric_limits<double>::infinity();

// the paper's floe and contact (Hopkins & Shen, Table 1)
inline constexpr double paper_d = 1.0, paper_h = 0.167, paper_rho = 900.0;
inline constexpr double paper_k = 167e3, paper_e = 0.25, paper_mu = 0.35;

// peak overlap of a head-on no-tension spring-dashpot collision at approach speed v, with
// stiffness k, effective mass m and damping ratio zeta (zeta < 1): the overlap follows
// delta(t) = v/w_d e^{-zeta w0 t} sin(w_d t) (w0 = sqrt(k/m), w_d = w0 sqrt(1 - zeta^2)) until
// it peaks where tan(w_d t) = sqrt(1 - zeta^2)/zeta, which gives
//   delta_peak = v sqrt(m/k) exp(-zeta/sqrt(1 - zeta^2) atan(sqrt(1 - zeta^2)/zeta)).
// With zeta = 0 this is the undamped v sqrt(m/k); damping only lowers it.
inline double damped_peak_overlap(double v, double m, double k, double zeta) {
  const double s = std::sqrt(1.0 - zeta * zeta);
  return v * std::sqrt(m / k) * std::exp(-zeta / s * std::atan2(s, zeta));
}
inline double undamped_peak_overlap(double v, double m, double k) { return v * std::sqrt(m / k); }

inline Vec3 v3(const Vec3d& a) { return {a[0], a[1], a[2]}; }

// distance between the core disks of the floes in slots a and b (nearest periodic image)
inline double core_distance(const World& w, std::size_t a, std::size_t b) {
  const FloeArrays& f = w.floes();
  const CoreDisk da{f.position[a], floe_axis(f.orientation[a]), w.shape().r1};
  Vec3 cb = f.position[b];
  const double width = w.scene().domain.width;
  const double dy = cb.y() - f.position[a].y();
  cb.y() = f.position[a].y() + dy - width * std::round(dy / width);
  const CoreDisk db{cb, floe_axis(f.orientation[b]), w.shape().r1};
  return disk_disk_closest(da, db).distance;
}

// every free floe slower than `speed` (m/s, and rad/s for spin)
inline bool at_rest(const World& w, double speed) {
  for (std::size_t i = 0; i < w.floes().size(); ++i)
    if (w.floes().velocity[i].norm() > speed || w.floes().angular_velocity[i].norm() > speed) return false;
  return true;
}

struct Watch {
  explicit Watch(const World& w) : world(w) {
    const Scene& s = w.scene();
    if (s.barrier) barrier_x = s.barrier->position;
    observe();
  }

  const World& world;
  std::optional<double> barrier_x;

  // results over the run
  bool finite = true;
  double first_nonfinite_time = -1.0;
  double min_core_distance = inf;  // m, between core disks of floes within reach
  double max_overlap = 0.0;        // m, r2a + r2b - s, the deepest floe-floe overlap
  std::uint32_t worst_a = 0, worst_b = 0;
  double min_barrier_gap = inf;    // m, barrier x minus the largest x of a core disk
  double max_barrier_overlap = 0.0;  // m, r2 - gap
  double min_centre_barrier_gap = inf;
  std::size_t direction_flips = 0;  // pair directions that reversed between two steps
  std::size_t centre_crossings = 0; // a centre that changed side of a floe it lies over
  std::size_t reported_interpenetrations = 0;  // the core's own count, summed over steps
  double max_speed = 0.0;           // m/s, any floe
  double max_abs_imbalance = 0.0;   // J, |ledger imbalance| at any step
  double max_core_overlap_reported = 0.0;  // m, the contact stage's max_overlap over steps
  std::size_t steps = 0;

  void step() {
    const_cast<World&>(world).step();
    observe();
  }
  void run_until(double t) {
    while (world.time() < t - 0.5 * world.dt()) {
      step();
      if (!finite) return;  // nothing more to learn
    }
  }

  double relative_error() const { return world.ledger().relative_error(); }
  // the worst imbalance at any time, relative to all the energy that has flowed by the end
  double worst_relative_error() const {
    const double f = world.ledger().flowed;
    return f > 0.0 ? max_abs_imbalance / f : 0.0;
  }

  // every check that does not depend on the case's physics
  void expect_sound(const std::string& what) const {
    EXPECT_TRUE(finite) << what << ": non-finite state at t = " << first_nonfinite_time;
    EXPECT_GT(min_core_distance, 0.0) << what << ": core disks of floes " << worst_a << " and "
                                      << worst_b << " interpenetrate";
    EXPECT_EQ(direction_flips, 0u) << what << ": a pair's closest direction reversed (tunnelling)";
    EXPECT_EQ(centre_crossings, 0u) << what << ": a centre passed through another floe";
    EXPECT_EQ(reported_interpenetrations, 0u) << what << ": the contact stage counted interpenetrations";
    if (barrier_x) {
      EXPECT_GT(min_barrier_gap, 0.0) << what << ": a core disk reached the barrier plane";
      EXPECT_GT(min_centre_barrier_gap, 0.0) << what << ": a centre passed the barrier";
    }
  }

  void print(const char* what) const {
    const EnergyLedger& l = world.ledger();
    std::printf(
        "[ %s ] t %.3f s, %zu steps of %.3g s: max overlap %.5f m (min core distance %.5f m), "
        "barrier overlap %.5f m, max speed %.3f m/s, energy error final %.2e worst %.2e of %.4g J flowed\n",
        what, world.time(), steps, world.dt(), max_overlap, min_core_distance, max_barrier_overlap,
        max_speed, l.relative_error(), worst_relative_error(), l.flowed);
  }

 private:
  // last direction between the closest points of each pair within reach, and the side of b's
  // centre relative to a's plane when it lies over a's face (0: not over it)
  struct PairState {
    Vec3 direction;
    int side_ab = 0, side_ba = 0;
    std::size_t seen = 0;
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, PairState> pairs_;

  static bool finite_vec(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

  // side of point p relative to the plane of disk d, when p projects inside the core disk
  static int side_over(const CoreDisk& d, const Vec3& p) {
    const Vec3 r = p - d.centre;
    const double axial = r.dot(d.axis);
    const double radial = (r - axial * d.axis).norm();
    if (radial >= d.r1 || axial == 0.0) return 0;
    return axial > 0.0 ? 1 : -1;
  }

  void observe() {
    const FloeArrays& f = world.floes();
    const FloeShape& shape = world.shape();
    const double width = world.scene().domain.width;
    const double r1 = shape.r1, r2 = shape.r2, reach = 2.0 * shape.outer_radius();
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Quat& q = f.orientation[i];
      if (!finite_vec(f.position[i]) || !finite_vec(f.velocity[i]) || !finite_vec(f.angular_velocity[i]) ||
          !std::isfinite(q.w()) || !std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z())) {
        if (finite) first_nonfinite_time = world.time();
        finite = false;
      }
      max_speed = std::max(max_speed, f.velocity[i].norm());
    }
    if (!std::isfinite(world.ledger().imbalance())) {
      if (finite) first_nonfinite_time = world.time();
      finite = false;
    }
    ++steps;
    if (!finite) return;
    max_abs_imbalance = std::max(max_abs_imbalance, std::abs(world.ledger().imbalance()));
    if (const ContactStepStats* cs = world.contact_stats()) {
      reported_interpenetrations += cs->interpenetrations;
      max_core_overlap_reported = std::max(max_core_overlap_reported, cs->max_overlap);
    }

    std::map<std::pair<std::uint32_t, std::uint32_t>, PairState> next;
    for (std::size_t a = 0; a < f.size(); ++a) {
      const CoreDisk da{f.position[a], floe_axis(f.orientation[a]), r1};
      if (barrier_x) {
        const ClosestPoints c = disk_plane_closest(da, *barrier_x);
        const double gap = *barrier_x - c.on_a.x();
        min_barrier_gap = std::min(min_barrier_gap, gap);
        max_barrier_overlap = std::max(max_barrier_overlap, r2 - gap);
        min_centre_barrier_gap = std::min(min_centre_barrier_gap, *barrier_x - f.position[a].x());
      }
      for (std::size_t b = a + 1; b < f.size(); ++b) {
        Vec3 cb = f.position[b];
        double dy = cb.y() - da.centre.y();
        dy -= width * std::round(dy / width);
        cb.y() = da.centre.y() + dy;
        if ((cb - da.centre).squaredNorm() > reach * reach) continue;
        const CoreDisk db{cb, floe_axis(f.orientation[b]), r1};
        const ClosestPoints c = disk_disk_closest(da, db);
        // pairs within reach are followed whether or not they touch (a floe that skipped the
        // contact altogether still reverses its direction to the other)
        if (c.distance < 2.0 * r2) {
          if (c.distance < min_core_distance) {
            min_core_distance = c.distance;
            worst_a = f.id[a];
            worst_b = f.id[b];
          }
          max_overlap = std::max(max_overlap, 2.0 * r2 - c.distance);
        }
        const auto key = std::make_pair(f.id[a], f.id[b]);
        PairState now;
        now.direction = c.distance > 0.0 ? Vec3((c.on_b - c.on_a) / c.distance) : Vec3::Zero();
        now.side_ab = side_over(da, db.centre);
        now.side_ba = side_over(db, da.centre);
        const auto it = pairs_.find(key);
        if (it != pairs_.end()) {
          const PairState& was = it->second;
          if (now.direction.dot(was.direction) < 0.0) ++direction_flips;
          if (now.side_ab != 0 && was.side_ab != 0 && now.side_ab != was.side_ab) ++centre_crossings;
          if (now.side_ba != 0 && was.side_ba != 0 && now.side_ba != was.side_ba) ++centre_crossings;
          now.seen = was.seen + 1;
        }
        next.emplace(key, now);
      }
    }
    pairs_ = std::move(next);
  }
};


// ---- piles (piles_test.cpp, timestep_test.cpp) ----

// a flat pile of n free floes on a fixed base floe at (x0, y0), each floe j placed with the
// static overlap delta_j = (n - j + 1) m g / k under it, so that it starts at rest in
// equilibrium; offsets[j] shifts floe j in x-y (shingling)
inline std::vector<FloePlacement> pile(const FloeShape& shape, double g, int n, double x0, double y0,
                                       const std::vector<Vec3>& offsets, double k) {
  std::vector<FloePlacement> p;
  p.push_back(floe_at({x0, y0, 0}, {0, 0, 0}, {0, 0, 1}, true));
  double z = 0.0;
  for (int j = 1; j <= n; ++j) {
    const double delta = (n - j + 1) * shape.mass * g / k;
    z += shape.thickness() - delta;
    const Vec3 o = offsets.empty() ? Vec3::Zero() : offsets[j - 1];
    p.push_back(floe_at({x0 + o.x(), y0 + o.y(), z}));
  }
  return p;
}

// the overlap at the contact under each floe of a pile (slot j over slot j - 1), and the
// largest of them over a run
struct PileWatch {
  std::vector<double> peak;
  void observe(const World& w) {
    peak.resize(w.floes().size(), 0.0);
    for (std::size_t j = 1; j < w.floes().size(); ++j)
      peak[j] = std::max(peak[j], w.shape().thickness() - core_distance(w, j - 1, j));
  }
};

struct Well {
  std::vector<FloePlacement> walls;  // fixed floes on edge
  double x, y;                       // pile axis
};
inline Well well_at_barrier(const FloeShape& paper, double wall, double y, int high) {
  Well w;
  const double r = paper.outer_radius(), gap = 0.001;
  w.x = wall - r - gap;
  w.y = y;
  const double off = r + gap + paper.r2;  // wall floe's centre plane from the pile axis
  for (int k = 0; k < high; ++k) {
    const double z = 0.45 + 0.95 * k;
    w.walls.push_back(floe_at({w.x - off, y, z}, {0, 0, 0}, {1, 0, 0}, true));
    w.walls.push_back(floe_at({w.x, y - off, z}, {0, 0, 0}, {0, 1, 0}, true));
    w.walls.push_back(floe_at({w.x, y + off, z}, {0, 0, 0}, {0, 1, 0}, true));
  }
  return w;
}


}  // namespace pancake::stability
