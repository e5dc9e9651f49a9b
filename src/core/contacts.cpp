#include "core/contacts.hpp"

#include <algorithm>
#include <cmath>

namespace pancake {

namespace {

// skin of the neighbour list, as a fraction of the reach (two outer radii): at the paper's
// wave speeds (~1.4 m/s, 0.9 ms steps) the list lasts ~40 steps, and it lists ~20% more pairs
// than touch-candidates
constexpr double skin_fraction = 0.1;

// contacts handed to a thread at a time
constexpr int contact_chunk = 32;

}  // namespace

ContactStage::ContactStage(const ContactLaw& law, const FloeShape& shape, const MassModel& mass,
                           double width, std::optional<double> barrier_x, double parallel_cos)
    : law_(law),
      shape_(shape),
      mass_(mass),
      barrier_x_(barrier_x),
      parallel_cos_(parallel_cos),
      neighbours_(2.0 * shape.outer_radius(), width, skin_fraction * 2.0 * shape.outer_radius()) {}

void ContactStage::find_contacts(const FloeArrays& floes) {
  neighbours_.find_pairs(floes.position, floes.id, candidates_);
  const std::size_t nc = candidates_.size();
  candidate_geometry_.resize(nc);

  // narrow phase: each candidate on its own, so threads cannot change the result. Handed out
  // in small chunks as threads come free: a pile's pairs (face manifolds, several times the
  // cost of a rim contact) sit unevenly among the slots (for a long while the pile holds the
  // older, lower ids), so equal halves of the list are not equal work
#pragma omp parallel for schedule(dynamic, contact_chunk) if (nc >= parallel_min_floes)
  for (std::size_t k = 0; k < nc; ++k) {
    const CandidatePair& p = candidates_[k];
    if (floes.fixed[p.a] && floes.fixed[p.b]) {
      candidate_geometry_[k].count = 0;
      continue;
    }
    const CoreDisk da{floes.position[p.a], floe_axis(floes.orientation[p.a]), shape_.r1};
    const CoreDisk db{floes.position[p.b] + Vec3(0.0, p.shift_y, 0.0),
                      floe_axis(floes.orientation[p.b]), shape_.r1};
    candidate_geometry_[k] = floe_floe_contact(da, shape_.r2, db, shape_.r2, parallel_cos_);
  }

  active_.clear();
  std::size_t k = 0;
  const std::size_t n = floes.size();
  // in slot order: a's floe contacts (sorted by b), then a's barrier contact
  for (std::uint32_t a = 0; a < n; ++a) {
    for (; k < nc && candidates_[k].a == a; ++k)
      if (candidate_geometry_[k].count > 0)
        active_.push_back({a, candidates_[k].b, false, candidates_[k].shift_y, candidate_geometry_[k], 0, Vec3::Zero()});
    if (barrier_x_ && !floes.fixed[a] &&
        floes.position[a].x() + shape_.outer_radius() > *barrier_x_) {
      const CoreDisk da{floes.position[a], floe_axis(floes.orientation[a]), shape_.r1};
      ContactGeometry g = floe_barrier_contact(da, shape_.r2, *barrier_x_, parallel_cos_);
      if (g.count > 0) active_.push_back({a, 0, true, 0.0, g, 0, Vec3::Zero()});
    }
  }
}

namespace {

bool key_less(std::uint32_t a1, std::uint32_t b1, std::uint32_t a2, std::uint32_t b2) {
  return a1 < a2 || (a1 == a2 && b1 < b2);
}

// carry the stored springs (per unit weight) over a change in the number of points: each new
// point takes their mean
void remap_tangential(const ContactRecord& old, int count, std::array<Vec3, max_contact_points>& t) {
  for (auto& v : t) v.setZero();
  if (old.count == count) {
    t = old.tangential;
    return;
  }
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < old.count; ++i) sum += old.tangential[i];
  for (int i = 0; i < count; ++i) t[i] = sum / std::max(1, static_cast<int>(old.count));
}

}  // namespace

void ContactStage::evaluate_contact(std::size_t k, const FloeArrays& floes, const std::vector<Vec3>& velocity,
                                    const std::vector<Vec3>& angular_velocity, double dt) {
  Active& c = active_[k];
  const std::uint32_t id_a = floes.id[c.a];
  const std::uint32_t id_b = c.barrier ? barrier_id : floes.id[c.b];

  ContactRecord& rec = next_history_[k];
  rec = ContactRecord{};
  rec.id_a = id_a;
  rec.id_b = id_b;
  rec.count = static_cast<std::uint8_t>(c.geometry.count);
  // last step's record of this pair: the history is sorted by ids, as the contacts are
  const auto h = std::lower_bound(history_.begin(), history_.end(), rec, [](const ContactRecord& x, const ContactRecord& y) {
    return key_less(x.id_a, x.id_b, y.id_a, y.id_b);
  });
  std::uint8_t was_touching = 0;
  if (h != history_.end() && h->id_a == id_a && h->id_b == id_b) {
    remap_tangential(*h, c.geometry.count, rec.tangential);
    // a change of point layout keeps the contact, not its points
    was_touching = h->count == c.geometry.count ? h->touching : 0xFF;
  }

  const BodyMotion ma{floes.position[c.a], velocity[c.a], angular_velocity[c.a], floes.velocity[c.a],
                      floes.angular_velocity[c.a]};
  BodyMotion mb{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  double m_eff = mass_.translational_mass;
  if (!c.barrier) {
    mb = {floes.position[c.b] + Vec3(0.0, c.shift_y, 0.0), velocity[c.b], angular_velocity[c.b],
          floes.velocity[c.b], floes.angular_velocity[c.b]};
    const bool fa = floes.fixed[c.a], fb = floes.fixed[c.b];
    if (!fa && !fb) m_eff = 0.5 * mass_.translational_mass;
  }
  const double viscosity = law_.viscosity(m_eff);

  for (int p = 0; p < c.geometry.count; ++p) {
    const ContactPoint& cp = c.geometry.points[p];
    const bool new_point = !(was_touching & (1u << p));
    // the record keeps each point's spring per unit weight, so that a point whose share of
    // the contact changes (the face manifold handing over to the single point) keeps a
    // spring of matching stiffness and finite energy
    Vec3 tangential = cp.weight * rec.tangential[p];
    const PointForce f = contact_point_force(law_, cp, viscosity, ma, mb, dt, new_point, tangential);
    rec.tangential[p] = cp.weight > 0.0 ? Vec3(tangential / cp.weight) : Vec3::Zero();
    if (cp.overlap > 0.0) rec.touching |= static_cast<std::uint8_t>(1u << p);
    PointResult& r = results_[c.first_result + static_cast<std::size_t>(p)];
    r.force_on_b = f.force_on_b;
    r.torque_on_a = (cp.point - ma.centre).cross(f.force_on_b);
    r.torque_on_b = (cp.point - mb.centre).cross(f.force_on_b);
    r.elastic_energy = f.elastic_energy;
    r.damping_force = f.damping_force;
    r.step_approach = -(mb.step_velocity_at(cp.point) - ma.step_velocity_at(cp.point)).dot(cp.normal);
    r.friction_loss = f.friction_loss;
    const Vec3 u = mb.velocity_at(cp.point) - ma.velocity_at(cp.point);
    r.abs_power = std::abs(f.force_on_b.dot(u));
  }

  // the hand-over's couple: the springs' energies of the whole manifold and of the single
  // point, each at full weight
  const ContactGeometry& g = c.geometry;
  c.couple_on_a.setZero();
  if (g.blend_rate > 0.0 && g.manifold_share > 0.0) {
    double manifold = 0.0;
    for (int p = 0; p < g.manifold_points; ++p) {
      const double d = std::max(0.0, g.points[p].overlap);
      manifold += 0.5 * law_.stiffness_n * (g.points[p].weight / g.manifold_share) * d * d;
    }
    const double d = std::max(0.0, g.points[g.count - 1].overlap);
    const double single = 0.5 * law_.stiffness_n * d * d;
    c.couple_on_a = ((single - manifold) * g.blend_rate) * g.blend_axis;
  }
}

void ContactStage::apply_forces(FloeArrays& floes, const std::vector<Vec3>& velocity,
                                const std::vector<Vec3>& angular_velocity, double dt) {
  const std::size_t nc = active_.size();
  next_history_.resize(nc);
  std::size_t points = 0;
  for (Active& c : active_) {
    c.first_result = points;
    points += static_cast<std::size_t>(c.geometry.count);
  }
  results_.resize(points);

  // each contact's forces on their own, on any thread (in chunks, as the narrow phase)
#pragma omp parallel for schedule(dynamic, contact_chunk) if (nc >= parallel_min_floes)
  for (std::size_t k = 0; k < nc; ++k) evaluate_contact(k, floes, velocity, angular_velocity, dt);

  // then summed into the floes and the step's totals in contact order, as one thread would:
  // the bits do not depend on the thread count
  stats_ = ContactStepStats{};
  dissipating_.clear();
  for (std::size_t k = 0; k < nc; ++k) {
    const Active& c = active_[k];
    const ContactRecord& rec = next_history_[k];
    for (int p = 0; p < c.geometry.count; ++p) {
      const ContactPoint& cp = c.geometry.points[p];
      const PointResult& r = results_[c.first_result + static_cast<std::size_t>(p)];
      floes.force[c.a] -= r.force_on_b;
      floes.torque[c.a] -= r.torque_on_a;
      if (c.barrier) {
        stats_.barrier_force += r.force_on_b.x();
      } else {
        floes.force[c.b] += r.force_on_b;
        floes.torque[c.b] += r.torque_on_b;
      }
      stats_.elastic_energy += r.elastic_energy;
      if (r.damping_force != 0.0)
        dissipating_.push_back({c.a, c.b, c.barrier, c.shift_y, cp.point, cp.normal, r.damping_force, r.step_approach});
      stats_.friction_loss += r.friction_loss;
      stats_.abs_power += r.abs_power;
      if (cp.overlap > stats_.max_overlap) {
        stats_.max_overlap = cp.overlap;
        stats_.worst_a = rec.id_a;
        stats_.worst_b = rec.id_b;
      }
    }
    floes.torque[c.a] += c.couple_on_a;
    if (!c.barrier) floes.torque[c.b] -= c.couple_on_a;
    // passing through: core disks that cut each other have no closest direction left to push
    // apart along; against the barrier the normal stays +x however deep the overlap, so there
    // a floe is passing through once its centre reaches the wall
    const bool through = c.barrier ? floes.position[c.a].x() >= *barrier_x_ : c.geometry.cores_intersect;
    if (through && stats_.interpenetrations++ == 0) {
      stats_.cut_a = rec.id_a;
      stats_.cut_b = rec.id_b;
    }
    ++stats_.contacts;
  }
  history_.swap(next_history_);
}

void ContactStage::mark_covered(std::vector<std::uint8_t>& covered) const {
  // more than 45 degrees from the horizontal: one floe lies on the other
  for (const Active& c : active_) {
    if (c.barrier || c.geometry.count == 0) continue;
    const double nz = c.geometry.points[0].normal.z();
    if (nz > std::sqrt(0.5)) covered[c.b] = 1;
    else if (nz < -std::sqrt(0.5)) covered[c.a] = 1;
  }
}

ContactStage::DampingLoss ContactStage::damping_loss(const FloeArrays& floes, double dt) const {
  DampingLoss loss;
  const double h = 0.5 * dt;
  for (const DissipatingPoint& d : dissipating_) {
    const Vec3 ua = floes.velocity[d.a] + floes.angular_velocity[d.a].cross(d.point - floes.position[d.a]);
    Vec3 ub = Vec3::Zero();
    if (!d.barrier) {
      const Vec3 cb = floes.position[d.b] + Vec3(0.0, d.shift_y, 0.0);
      ub = floes.velocity[d.b] + floes.angular_velocity[d.b].cross(d.point - cb);
    }
    const double approach = -(ub - ua).dot(d.normal);
    loss.now += d.damping_force * h * 0.5 * (d.step_approach + approach);
    loss.later += d.damping_force * h * 0.5 * (3.0 * approach - d.step_approach);
  }
  return loss;
}

}  // namespace pancake
