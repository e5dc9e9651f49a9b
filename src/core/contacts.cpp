#include "core/contacts.hpp"

#include <algorithm>
#include <cmath>

#include "core/face_contact.hpp"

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
      candidate_geometry_[k].touching = false;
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
      if (candidate_geometry_[k].touching)
        active_.push_back({a, candidates_[k].b, false, candidates_[k].shift_y, candidate_geometry_[k], {}});
    if (barrier_x_ && !floes.fixed[a] &&
        floes.position[a].x() + shape_.outer_radius() > *barrier_x_) {
      const CoreDisk da{floes.position[a], floe_axis(floes.orientation[a]), shape_.r1};
      ContactGeometry g = floe_barrier_contact(da, shape_.r2, *barrier_x_, parallel_cos_);
      if (g.touching) active_.push_back({a, 0, true, 0.0, g, {}});
    }
  }
}

namespace {

bool key_less(std::uint32_t a1, std::uint32_t b1, std::uint32_t a2, std::uint32_t b2) {
  return a1 < a2 || (a1 == a2 && b1 < b2);
}

// a face point within the window of the other floe's face
struct FacePoint {
  Vec3 x;         // on its core disk
  Vec3 normal;    // unit, from a toward b
  Vec3 outward;   // unit, across the other's axis away from it (where dchi != 0)
  double overlap; // m, reach - height over the other's face plane
  double w;       // quadrature weight
  double chi;     // window, (0, 1]
  double dchi;    // d chi / d(distance from the other's axis), 1/m
  int bit;
};

// the band of m_z (mean axis, vertical part) where the face manifold turns from one floe's
// points to the other's: faces within 30 degrees of vertical
constexpr double beta_band = 0.5;

}  // namespace

void ContactStage::evaluate_contact(std::size_t k, const FloeArrays& floes, const std::vector<Vec3>& velocity,
                                    const std::vector<Vec3>& angular_velocity, double dt) {
  Active& c = active_[k];
  const ContactGeometry& g = c.geometry;
  ContactResult& r = c.result;
  r = ContactResult{};
  const std::uint32_t id_a = floes.id[c.a];
  const std::uint32_t id_b = c.barrier ? barrier_id : floes.id[c.b];

  ContactRecord& rec = next_history_[k];
  rec = ContactRecord{};
  rec.id_a = id_a;
  rec.id_b = id_b;
  // last step's record of this pair: the history is sorted by ids, as the contacts are
  const auto h = std::lower_bound(history_.begin(), history_.end(), rec, [](const ContactRecord& x, const ContactRecord& y) {
    return key_less(x.id_a, x.id_b, y.id_a, y.id_b);
  });
  std::uint64_t was_touching = 0;
  Vec3 tangential = Vec3::Zero();
  double twist = 0.0;
  if (h != history_.end() && h->id_a == id_a && h->id_b == id_b) {
    was_touching = h->touching;
    tangential = h->tangential;
    twist = h->twist;
  }

  const Vec3 ca = floes.position[c.a];
  const Vec3 va = velocity[c.a], wa = angular_velocity[c.a];
  Vec3 cb = ca, vb = Vec3::Zero(), wb = Vec3::Zero(), vb_step = Vec3::Zero(), wb_step = Vec3::Zero();
  double m_eff = mass_.translational_mass;
  if (!c.barrier) {
    cb = floes.position[c.b] + Vec3(0.0, c.shift_y, 0.0);
    vb = velocity[c.b];
    wb = angular_velocity[c.b];
    vb_step = floes.velocity[c.b];
    wb_step = floes.angular_velocity[c.b];
    if (!floes.fixed[c.a] && !floes.fixed[c.b]) m_eff = 0.5 * mass_.translational_mass;
  }
  const double viscosity = law_.viscosity(m_eff);
  const double k_n = law_.stiffness_n;
  const double r1 = shape_.r1, r2 = shape_.r2, reach = c.barrier ? r2 : 2.0 * r2;

  // velocity of b relative to a at x: w_rel + omega_rel x (x - ca)
  const Vec3 w_rel = vb + wb.cross(ca - cb) - va;
  const Vec3 omega_rel = wb - wa;
  // sums over the points, moments about a's centre
  Vec3 force = Vec3::Zero(), torque_a = Vec3::Zero(), damping = Vec3::Zero(), damping_torque = Vec3::Zero();
  Vec3 normal_sum = Vec3::Zero(), pressure_moment = Vec3::Zero();
  double normal_total = 0.0, deepest_un = 0.0;
  struct Spread {
    Vec3 arm;
    double force;
  };
  std::array<Spread, 2 * FaceQuadrature::count + 1> spread_points;
  int spread_count = 0;
  auto press = [&](const Vec3& x, const Vec3& n, double overlap, double weight, int bit) {
    rec.touching |= std::uint64_t{1} << bit;
    const Vec3 arm = x - ca;
    const double un = (w_rel + omega_rel.cross(arm)).dot(n);
    const bool fresh = !((was_touching >> bit) & 1u);
    const NormalForce f = normal_point_force(law_, weight, overlap, un, viscosity, dt, fresh);
    const Vec3 fv = f.force * n;
    force += fv;
    torque_a += arm.cross(fv);
    if (f.damping != 0.0) {
      const Vec3 dv = f.damping * n;
      damping += dv;
      damping_torque += arm.cross(dv);
    }
    normal_sum += fv;
    pressure_moment += f.force * arm;
    spread_points[spread_count++] = {arm, f.force};
    normal_total += f.force;
    r.elastic_energy += f.elastic_energy;
    r.abs_power += std::abs(f.force * un);
    if (overlap > r.max_overlap) {
      r.max_overlap = overlap;
      deepest_un = un;
    }
  };

  // the face manifold, weight 1 - s, and its energy at full weight
  double face_energy = 0.0;
  Vec3 couple_a = Vec3::Zero(), couple_b = Vec3::Zero();  // torque_on_a, torque_on_b parts
  const double face_weight = 1.0 - g.share;
  if (face_weight > 0.0 && r1 > 0.0) {
    const FaceQuadrature& q = face_quadrature();
    const Eigen::Matrix3d ra = floes.orientation[c.a].toRotationMatrix();
    const Vec3 a1 = r1 * ra.col(0), a2 = r1 * ra.col(1), a_axis = ra.col(2);
    if (c.barrier) {
      // the wall has no edge: every point is over it, and the weights sum to 1
      const Vec3 ex = Vec3::UnitX();
      for (int i = 0; i < FaceQuadrature::count; ++i) {
        const Vec3 x = ca + q.x[i] * a1 + q.y[i] * a2;
        const double overlap = r2 - (*barrier_x_ - x.x());
        if (overlap <= 0.0) continue;
        face_energy += q.weight[i] * 0.5 * k_n * overlap * overlap;
        press(x + (r2 - 0.5 * overlap) * ex, ex, overlap, face_weight * q.weight[i], i);
      }
    } else {
      const Eigen::Matrix3d rb = floes.orientation[c.b].toRotationMatrix();
      const Vec3 b1 = r1 * rb.col(0), b2 = r1 * rb.col(1), b_axis = rb.col(2);
      // The upper floe's points press on the lower floe's face: U_b (b's points against a's
      // face) where b is above a along the mean axis, U_a below, blended by beta(m_z) where
      // the faces stand near vertical:
      //   U_face = (1 - beta) U_a + beta U_b,  beta = smoothstep((m_z + e) / 2e),
      // with its couple -(U_b - U_a) dbeta/dm_z dm_z/d(turn). A point counts by its window
      // chi over the other's face: fully within the core's rim, not at all from half of r2
      // beyond it, smoothly between; each side's springs share k by chi:
      //   U_side = (k/2) sum w chi delta+^2 / sum w chi,
      // so a flat stack has stiffness k however far the faces overlap, and a floe on a
      // tilted floe feels the slope (its forces follow the lower face's normal).
      // (the rounded rim holds a flat face pressed by a floe's weight out to about half of r2
      // beyond the core: there sqrt(u^2 + z^2) - z = u^2 / 2z, at z = 2 r2 - delta, reaches
      // the static delta = m g / k for paper floes)
      const double window = 0.5 * r2;
      const Vec3 sum_axis = a_axis + g.sign_ab * b_axis;
      const double len = sum_axis.norm();
      const double mz = g.side_m * sum_axis.z() / len;
      double beta = 1.0, dbeta = 0.0;
      {
        const double t = (mz + beta_band) / (2.0 * beta_band);
        if (t <= 0.0) beta = 0.0;
        else if (t < 1.0) {
          beta = t * t * (3.0 - 2.0 * t);
          dbeta = 6.0 * t * (1.0 - t) / (2.0 * beta_band);
        }
      }
      std::array<FacePoint, FaceQuadrature::count> pts;
      // one side: the points of `disk` (centre, in-plane axes) against the face of `other`
      auto side = [&](const Vec3& centre, const Vec3& e1, const Vec3& e2, const Vec3& other, const Vec3& other_axis,
                      double side_sign, int bit0, bool of_b, double share, bool apply) {
        int count = 0;
        double total = 0.0, pressed = 0.0;
        for (int i = 0; i < FaceQuadrature::count; ++i) {
          const Vec3 x = centre + q.x[i] * e1 + q.y[i] * e2;
          const Vec3 d = x - other;
          const double h = d.dot(other_axis);
          const Vec3 lateral = d - h * other_axis;
          const double rho = lateral.norm();
          const double t = (r1 + window - rho) / window;
          if (t <= 0.0) continue;
          FacePoint& p = pts[count++];
          p.x = x;
          p.w = q.weight[i];
          p.bit = bit0 + i;
          p.overlap = reach - side_sign * h;
          // from a toward b: away from a's face for b's points, into b's face for a's
          p.normal = of_b ? Vec3(side_sign * other_axis) : Vec3(-side_sign * other_axis);
          if (t >= 1.0) {
            p.chi = 1.0;
            p.dchi = 0.0;
          } else {
            p.chi = t * t * (3.0 - 2.0 * t);
            p.dchi = -6.0 * t * (1.0 - t) / window;  // dchi/drho
            p.outward = rho > 0.0 ? Vec3(lateral / rho) : Vec3::Zero();
          }
          if (side_sign * h <= 0.0) r.cores_intersect = true;
          total += p.w * p.chi;
          if (p.overlap > 0.0) pressed += p.w * p.chi * p.overlap * p.overlap;
        }
        if (!(total > 0.0)) return 0.0;
        const double energy = 0.5 * k_n * pressed / total;
        if (!apply) return energy;
        const double mean_sq = pressed / total;
        const double weight = face_weight * share;
        for (int j = 0; j < count; ++j) {
          const FacePoint& p = pts[j];
          if (p.overlap > 0.0) {
            const Vec3 at = of_b ? Vec3(p.x - (r2 - 0.5 * p.overlap) * p.normal) : Vec3(p.x + (r2 - 0.5 * p.overlap) * p.normal);
            press(at, p.normal, p.overlap, weight * p.w * p.chi / total, p.bit);
          }
          if (p.dchi != 0.0) {
            // the change of the point's share as it crosses the window: minus dU/drho
            // outward on the point's floe; the force on b is that for b's points
            const double sq = p.overlap > 0.0 ? p.overlap * p.overlap : 0.0;
            const double mag = weight * 0.5 * k_n * p.w * (sq - mean_sq) * p.dchi / total;
            const Vec3 f = (of_b ? -mag : mag) * p.outward;
            force += f;
            torque_a += (p.x - ca).cross(f);
          }
        }
        return energy;
      };
      const double u_a = beta < 1.0 ? side(ca, a1, a2, cb, b_axis, g.side_b, 0, false, 1.0 - beta, true) : 0.0;
      const double u_b = beta > 0.0 ? side(cb, b1, b2, ca, a_axis, g.side_a, face_bit_b, true, beta, true) : 0.0;
      face_energy = (1.0 - beta) * u_a + beta * u_b;
      if (dbeta > 0.0) {
        // dm_z/d(turn of a) and of b, m = side_m (a + sign b) / |a + sign b|
        const Vec3 ez = Vec3::UnitZ();
        const double sz = sum_axis.z() / (len * len * len);
        const Vec3 dmz_a = g.side_m * (a_axis.cross(ez) / len - sz * g.sign_ab * a_axis.cross(b_axis));
        const Vec3 dmz_b = g.side_m * g.sign_ab * (b_axis.cross(ez) / len - sz * b_axis.cross(a_axis));
        const double scale = face_weight * (u_b - u_a) * dbeta;
        // torque on a is -scale dmz_a (a gets minus torque_on_a); on b -scale dmz_b
        couple_a += scale * dmz_a;
        couple_b -= scale * dmz_b;
      }
    }
  }
  // the single point, weight s
  double single_energy = 0.0;
  if (g.share > 0.0 && g.single.overlap > 0.0) {
    single_energy = 0.5 * k_n * g.single.overlap * g.single.overlap;
    press(g.single.point, g.single.normal, g.single.overlap, g.share, single_point_bit);
  }
  r.pressed = rec.touching != 0;

  // the contact's tangential spring, at the centre of pressure, in the plane across the
  // resultant normal force and capped by it; a contact that no longer presses lets it go
  if (law_.stiffness_t > 0.0 && (normal_total > 0.0 || tangential.squaredNorm() > 0.0)) {
    const double resultant = normal_sum.norm();
    const Vec3 n = resultant > 0.0 ? Vec3(normal_sum / resultant) : g.normal;
    const Vec3 arm = normal_total > 0.0 ? Vec3(pressure_moment / normal_total) : Vec3(0.5 * (cb - ca));
    const Vec3 x = ca + arm;
    const Vec3 step_velocity =
        vb_step + wb_step.cross(x - cb) - (floes.velocity[c.a] + floes.angular_velocity[c.a].cross(arm));
    // a contact that begins in this step has existed for delta / |u_n| of it (its deepest point)
    const double part = was_touching == 0 && deepest_un < 0.0 ? std::min(1.0, r.max_overlap / (-deepest_un) / dt) : 1.0;
    const TangentialForce t = tangential_spring_force(law_, n, resultant, step_velocity, dt, part, tangential);
    force += t.force;
    torque_a += arm.cross(t.force);
    r.elastic_energy += t.energy;
    r.friction_loss = t.friction_loss;
    r.abs_power += std::abs(t.force.dot(w_rel + omega_rel.cross(arm)));
    // the twisting moment about n: the pressure's spread about the centre of pressure caps
    // it (a single point cannot hold one)
    if (r1 > 0.0) {
      double spread = 0.0;
      for (int j = 0; j < spread_count; ++j) {
        const Vec3 off = spread_points[j].arm - arm;
        spread += spread_points[j].force * (off - off.dot(n) * n).norm();
      }
      const double spin = (wb_step - floes.angular_velocity[c.a]).dot(n);
      const TwistMoment m = twist_spring_moment(law_, r1, law_.friction * spread, spin, dt, part, twist);
      torque_a += m.moment * n;  // a gets minus it; b gets it (about any point: a couple)
      r.elastic_energy += m.energy;
      r.friction_loss += m.friction_loss;
      r.abs_power += std::abs(m.moment * omega_rel.dot(n));
    }
  } else {
    tangential.setZero();
    twist = 0.0;
  }
  rec.tangential = tangential;
  rec.twist = twist;

  const Vec3 offset = cb - ca;
  r.force_on_b = force;
  r.torque_on_a = torque_a;
  r.torque_on_b = torque_a - offset.cross(force);  // a couple (the twist) is the same about b
  r.torque_on_a += couple_a;
  r.torque_on_b += couple_b;
  r.damping_on_b = damping;
  r.damping_torque_a = damping_torque;
  r.damping_torque_b = damping_torque - offset.cross(damping);
  r.damping_step_loss = -(damping.dot(vb_step - floes.velocity[c.a]) + r.damping_torque_b.dot(wb_step) -
                          damping_torque.dot(floes.angular_velocity[c.a]));

  // the share's gradient: -(U_single - U_face) grad s
  if (g.share > 0.0 && g.share < 1.0) {
    const double du = single_energy - face_energy;
    if (g.rate_theta > 0.0) {
      // a gets du (1 - s_lambda) ds_theta/dtheta about theta_axis, b minus it
      const Vec3 couple = (du * (1.0 - g.share_lambda) * g.rate_theta) * g.theta_axis;
      r.torque_on_a -= couple;
      r.torque_on_b -= couple;
    }
    if (g.rate_lambda > 0.0) {
      const double scale = du * (1.0 - g.share_theta) * g.rate_lambda;
      r.force_on_b -= scale * g.rho2_by_centre_b;
      r.torque_on_a += scale * g.rho2_by_turn_a;
      r.torque_on_b -= scale * g.rho2_by_turn_b;
    }
  }
}

void ContactStage::apply_forces(FloeArrays& floes, const std::vector<Vec3>& velocity,
                                const std::vector<Vec3>& angular_velocity, double dt) {
  const std::size_t nc = active_.size();
  next_history_.resize(nc);

  // each contact's forces on their own, on any thread (in chunks, as the narrow phase)
#pragma omp parallel for schedule(dynamic, contact_chunk) if (nc >= parallel_min_floes)
  for (std::size_t k = 0; k < nc; ++k) evaluate_contact(k, floes, velocity, angular_velocity, dt);

  // then summed into the floes and the step's totals in contact order, as one thread would:
  // the bits do not depend on the thread count
  stats_ = ContactStepStats{};
  std::size_t kept = 0;
  for (std::size_t k = 0; k < nc; ++k) {
    const Active& c = active_[k];
    const ContactResult& r = c.result;
    const ContactRecord& rec = next_history_[k];
    floes.force[c.a] -= r.force_on_b;
    floes.torque[c.a] -= r.torque_on_a;
    if (c.barrier) {
      stats_.barrier_force += r.force_on_b.x();
    } else {
      floes.force[c.b] += r.force_on_b;
      floes.torque[c.b] += r.torque_on_b;
    }
    stats_.elastic_energy += r.elastic_energy;
    stats_.friction_loss += r.friction_loss;
    stats_.abs_power += r.abs_power;
    if (r.max_overlap > stats_.max_overlap) {
      stats_.max_overlap = r.max_overlap;
      stats_.worst_a = rec.id_a;
      stats_.worst_b = rec.id_b;
    }
    // passing through: core disks that cut each other have no closest direction left to push
    // apart along; against the barrier the normal stays +x however deep the overlap, so there
    // a floe is passing through once its centre reaches the wall
    const bool through = c.barrier ? floes.position[c.a].x() >= *barrier_x_
                                   : c.geometry.cores_intersect || r.cores_intersect;
    if (through && stats_.interpenetrations++ == 0) {
      stats_.cut_a = rec.id_a;
      stats_.cut_b = rec.id_b;
    }
    if (r.pressed) ++stats_.contacts;
    // a pair in reach that presses nowhere and keeps no spring leaves no record
    if (r.pressed || rec.tangential.squaredNorm() > 0.0) next_history_[kept++] = rec;
  }
  next_history_.resize(kept);
  history_.swap(next_history_);
}

void ContactStage::mark_covered(std::vector<std::uint8_t>& covered) const {
  // more than 45 degrees from the horizontal: one floe lies on the other
  for (const Active& c : active_) {
    if (c.barrier || !c.result.pressed) continue;
    const double nz = c.geometry.normal.z();
    if (nz > std::sqrt(0.5)) covered[c.b] = 1;
    else if (nz < -std::sqrt(0.5)) covered[c.a] = 1;
  }
}

ContactStage::DampingLoss ContactStage::damping_loss(const FloeArrays& floes, double dt) const {
  // the dashpots' loss rate is minus the power of their forces and torques on the floes
  DampingLoss loss;
  const double h = 0.5 * dt;
  for (const Active& c : active_) {
    const ContactResult& r = c.result;
    double rate = r.damping_on_b.dot(floes.velocity[c.a]) + r.damping_torque_a.dot(floes.angular_velocity[c.a]);
    if (!c.barrier) rate -= r.damping_on_b.dot(floes.velocity[c.b]) + r.damping_torque_b.dot(floes.angular_velocity[c.b]);
    loss.now += h * 0.5 * (r.damping_step_loss + rate);
    loss.later += h * 0.5 * (3.0 * rate - r.damping_step_loss);
  }
  return loss;
}

}  // namespace pancake
