#include "core/contacts.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "core/face_contact.hpp"
#include "core/parallel.hpp"

namespace pancake {

namespace {

// skin of the neighbour list, as a fraction of the reach (two outer radii): at the paper's
// wave speeds (~1.4 m/s, 0.9 ms steps) the list lasts ~40 steps, and it lists ~20% more pairs
// than touch-candidates
constexpr double skin_fraction = 0.1;

// the velocities(i, v, w) the force and loss passes take, read from two arrays
struct StoredVelocities {
  const Vec3* v;
  const Vec3* w;
  [[gnu::always_inline]] void operator()(std::size_t i, Vec3& vi, Vec3& wi) const {
    vi = v[i];
    wi = w[i];
  }
};

}  // namespace

ContactStage::ContactStage(const ContactLaw& law, const FloeShape& shape, const MassModel& mass,
                           double width, std::optional<double> barrier_x, double parallel_cos)
    : law_(law),
      shape_(shape),
      mass_(mass),
      barrier_x_(barrier_x),
      parallel_cos_(parallel_cos),
      neighbours_(2.0 * shape.outer_radius(), width, skin_fraction * 2.0 * shape.outer_radius()),
      viscosity_one_free_(law.viscosity(mass.translational_mass)),
      viscosity_two_free_(law.viscosity(0.5 * mass.translational_mass)) {
  // (spheres keep nothing per listed pair: pairs_relisted)
  neighbours_.keep_places(shape.r1 > 0.0);
}

std::size_t ContactStage::prepare_blocks(const FloeArrays& floes) {
  neighbours_.update(floes.position, floes.id);
  if (neighbours_.rebuilds() != separation_list_) {
    pairs_relisted(floes);
    separation_list_ = neighbours_.rebuilds();
  }
  const auto n = static_cast<std::uint32_t>(floes.size());
  // each floe's axis and turn once a step where its pairs would ask for them more often than
  // that: where the last step had as many candidate pairs as floes (a pile has six a floe, a
  // loose layer of the paper's fewer than one, whose floes computed for nothing cost it 5%).
  // Either way they are the same numbers
  std::size_t candidates = 0;
  for (const Padded<std::vector<CandidatePair>>& c : block_candidates_) candidates += c.value.size();
  per_floe_ = shape_.r1 > 0.0 && candidates >= n;
  if (per_floe_) {
    axis_.resize(n);
    turned_.resize(n);
  }

  // one block of floes per thread: its thread filters the neighbour list's pairs of those
  // floes and finds their contacts. Each pair is on its own, so where the cuts fall cannot
  // change the result, only how evenly the threads are loaded: the cuts follow the time each
  // block took to find and evaluate at the last step (a pile's pairs cost several times the
  // others, and sit unevenly among the slots)
  const std::size_t nb =
      neighbours_.listed_count() >= parallel_min_floes ? static_cast<std::size_t>(std::max(1, max_threads())) : 1;
  balance_blocks(nb);
  blocks_.resize(nb);
  block_sums_.resize(nb);
  block_candidates_.resize(nb);
  if (skipped_.size() < nb) skipped_.resize(nb);
  block_floes_.assign(nb + 1, n);
  block_floes_[0] = 0;
  for (std::size_t t = 1; t < nb; ++t)
    block_floes_[t] = std::clamp(static_cast<std::uint32_t>(block_share_[t] * static_cast<double>(n)), block_floes_[t - 1], n);
  return nb;
}

namespace {

// 2 r1 |q - q_0| for a floe's four quaternion numbers q and its orientation at the list's
// rebuild q_0 (in floats), q_0 with the sign nearer q (ApartPair)
double turn_between(const Eigen::Vector4d& c, const Eigen::Vector4f& q0, double r1) {
  const Eigen::Vector4d c0 = q0.cast<double>();
  const Eigen::Vector4d d = c.dot(c0) < 0.0 ? Eigen::Vector4d(c + c0) : Eigen::Vector4d(c - c0);
  return 2.0 * r1 * d.norm();
}

}  // namespace

void ContactStage::pairs_relisted(const FloeArrays& floes) {
  const std::size_t listed = neighbours_.listed_count();
  const auto from = [this](std::size_t k) { return neighbours_.listed_before(k); };
  // a proof that a pair is apart, and its last closest direction, outlive the rebuild where
  // the list kept the pair: most pairs of a pile are proven apart, and started over they all
  // went through the narrow phase again at every rebuild (half the extra cost of its step)
  // (disks only: spheres touch along their centre line, with no closest points to search and
  // no cost worth skipping)
  if (!(shape_.r1 > 0.0)) return;
  if (separation_.size() < listed) separation_.resize(listed, Vec3::Zero());
  move_to_new_places(separation_, listed, from, Vec3(Vec3::Zero()), [](std::size_t, Vec3&) {}, outside_separation_);
  separation_.resize(listed);
  const std::size_t n = floes.size();
  const bool same_floes = rebuild_orientation_.size() == n;
  if (apart_.size() < listed) apart_.resize(listed, ApartPair{});
  if (same_floes) {
    // A proof's turn is bounded from the old orientations q_0 at the rebuild (ApartPair); from
    // the new ones q_0' it is bounded by |q - q_0'| + |q_0' - q_0| + |q_0 - q_then|, so each
    // kept proof takes the two floes' turns between the rebuilds into its own, with the margin
    // again for their floats (a proof kept across many rebuilds grows until it no longer
    // leaves room, and the pair is proven again). Each floe's turn goes to turned_ until
    // floes_of_block fills it with this step's
    const double margin = 1e-6 * (shape_.r1 + shape_.r2);
    const double r1 = shape_.r1;
    turned_.resize(n);
    double* turn = turned_.data();
    Eigen::Vector4f* q0 = rebuild_orientation_.data();
    const Quat* q = floes.orientation.data();
    PANCAKE_FOR_EACH_INDEX(parallel_loop(n), i, n, {
      const Eigen::Vector4f now = q[i].coeffs().cast<float>();
      turn[i] = turn_between(now.cast<double>(), q0[i], r1);
      q0[i] = now;
    });
    const NeighbourList& list = neighbours_;
    move_to_new_places(
        apart_, listed, from, ApartPair{},
        [&](std::size_t k, ApartPair& proof) {
          if (!(proof.spare > 0.0f)) return;
          const CandidatePair& p = list.pair(k);
          proof.turned = static_cast<float>(static_cast<double>(proof.turned) + turn[p.a] + turn[p.b] + margin);
        },
        outside_apart_);
  } else {
    std::fill(apart_.begin(), apart_.begin() + static_cast<std::ptrdiff_t>(listed), ApartPair{});
    rebuild_orientation_.resize(n);
    for (std::size_t i = 0; i < n; ++i) rebuild_orientation_[i] = floes.orientation[i].coeffs().cast<float>();
  }
  apart_.resize(listed);
}

double ContactStage::turned_since_rebuild(const FloeArrays& floes, std::uint32_t i) const {
  return turn_between(floes.orientation[i].coeffs(), rebuild_orientation_[i], shape_.r1);
}

void ContactStage::floes_of_block(const FloeArrays& floes, std::size_t t) {
  if (!per_floe_) return;
  for (std::uint32_t i = block_floes_[t]; i < block_floes_[t + 1]; ++i) {
    axis_[i] = floe_axis(floes.orientation[i]);
    turned_[i] = turned_since_rebuild(floes, i);
  }
}

void ContactStage::find_in_block(const FloeArrays& floes, std::size_t t) {
  neighbours_.pairs_of_floes(floes.position, block_floes_[t], block_floes_[t + 1], block_candidates_[t].value);
  find_block(floes, block_floes_[t], block_floes_[t + 1], block_candidates_[t].value, blocks_[t].value,
             skipped_[t].value);
}

void ContactStage::find_contacts(const FloeArrays& floes) {
  const std::size_t nb = prepare_blocks(floes);
  if (nb == 1) {
    floes_of_block(floes, 0);
    find_in_block(floes, 0);
    return;
  }
#pragma omp parallel num_threads(static_cast<int>(nb))
  {
    const auto first = static_cast<std::size_t>(thread_index()), stride = static_cast<std::size_t>(thread_count());
    if (per_floe_) {  // (the same for every thread: all of them wait, or none)
      for (std::size_t t = first; t < nb; t += stride) floes_of_block(floes, t);
#pragma omp barrier
    }
    for (std::size_t t = first; t < nb; t += stride) {
      const auto t0 = std::chrono::steady_clock::now();
      find_in_block(floes, t);
      block_seconds_[t] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
}

void ContactStage::balance_blocks(std::size_t nb) {
  if (block_share_.size() != nb + 1) {
    // even shares to start with
    block_share_.resize(nb + 1);
    for (std::size_t t = 0; t <= nb; ++t) block_share_[t] = static_cast<double>(t) / static_cast<double>(nb);
    block_seconds_.assign(nb, 0.0);
    return;
  }
  double total = 0.0;
  for (double s : block_seconds_) total += s;
  if (!(total > 0.0)) return;
  // the time per floe taken as even within each block: new cuts where the running time
  // reaches total t / nb, half way from the old cuts (a block's time wobbles from step to step)
  const std::vector<double>& share = block_share_;
  std::vector<double>& next = block_next_share_;
  next.resize(nb + 1);
  double run = 0.0;
  std::size_t b = 0;
  for (std::size_t t = 1; t < nb; ++t) {
    const double target = total * static_cast<double>(t) / static_cast<double>(nb);
    while (b < nb && run + block_seconds_[b] < target) run += block_seconds_[b++];
    const double within = b < nb && block_seconds_[b] > 0.0 ? (target - run) / block_seconds_[b] : 0.0;
    next[t] = b < nb ? share[b] + within * (share[b + 1] - share[b]) : 1.0;
  }
  for (std::size_t t = 1; t < nb; ++t) block_share_[t] = 0.5 * (block_share_[t] + next[t]);
  std::fill(block_seconds_.begin(), block_seconds_.end(), 0.0);
}

std::uint64_t ContactStage::pairs_skipped() const {
  std::uint64_t n = 0;
  for (const Padded<std::uint64_t>& s : skipped_) n += s.value;
  return n;
}

void ContactStage::find_block(const FloeArrays& floes, std::uint32_t first, std::uint32_t last,
                              const std::vector<CandidatePair>& candidates, std::vector<Active>& out,
                              std::uint64_t& skipped) {
  out.clear();
  std::size_t k = 0;
  const std::size_t end = candidates.size();
  // spheres (r1 = 0) touch along their centre line: no axes, no closest-point search
  const bool spheres = !(shape_.r1 > 0.0);
  // core disks this far apart press nowhere (floe_floe_contact's first test), with a margin
  // far above the bounds' round-off
  const double apart_distance =
      pressing_distance(shape_.r2, shape_.r2) + 1e-9 * (shape_.r1 + 2.0 * shape_.r2);
  // what the floats of an ApartPair may be off by (D's and the spare's rounding, each under
  // 1e-7 of a metre for pairs within a few metres), and the round-off of the quaternions'
  // differences: far above all of them
  const double apart_margin = 1e-6 * (shape_.r1 + shape_.r2);
  // each floe's turn since the list's rebuild and its axis: from floes_of_block, or for each
  // pair (a's once for its run of pairs)
  const bool per_floe = per_floe_;
  const double* turned_of_floe = turned_.data();
  const Vec3* axis_of_floe = axis_.data();
  std::uint32_t turned_floe = ~std::uint32_t{0};  // the floe whose turn turned_a holds
  double turned_a = 0.0;
  auto turned = [&](std::uint32_t i, bool is_a) {
    if (per_floe) return turned_of_floe[i];
    if (!is_a) return turned_since_rebuild(floes, i);
    if (i != turned_floe) {
      turned_floe = i;
      turned_a = turned_since_rebuild(floes, i);
    }
    return turned_a;
  };
  auto axis = [&](std::uint32_t i) { return per_floe ? axis_of_floe[i] : floe_axis(floes.orientation[i]); };
  // each pair's record of the last step, if it has one: its place in history_. The pairs come
  // in key order, as the records are, so each is found from where the last one was
  std::size_t hint = 0;
  auto last_record = [&](std::uint32_t a, std::uint32_t key_b) {
    ContactRecord key;
    key.key_a = floes.key[a];
    key.key_b = key_b;
    const auto h = find_record(history_, key, hint);
    hint = static_cast<std::size_t>(h - history_.begin());
    return h != history_.end() && h->key_a == key.key_a && h->key_b == key_b ? static_cast<std::uint32_t>(hint)
                                                                               : no_record;
  };
  auto pair_contact = [&](const CandidatePair& p) {
    if (floes.fixed[p.a] && floes.fixed[p.b]) return;
    if (spheres) {
      const ContactGeometry g = sphere_sphere_contact(floes.position[p.a], shifted_in_y(floes.position[p.b], p.shift_y),
                                                      shape_.r2, shape_.r2);
      if (g.touching)
        out.emplace_back(p.a, p.b, last_record(p.a, floes.key[p.b]), false, p.shift_y, g, ContactResult{}, ContactRecord{});
      return;
    }
    ApartPair& apart = apart_[p.listed];
    const Vec3 ca = floes.position[p.a];
    const Vec3 cb = shifted_in_y(floes.position[p.b], p.shift_y);
    const Vec3 offset = cb - ca;
    if (apart.spare > 0.0f) {
      // the move first: the turns' bounds only where it leaves room
      const double room = static_cast<double>(apart.spare) - static_cast<double>(apart.turned);
      const Vec3 move = offset - Vec3(apart.dx, apart.dy, apart.dz);
      const double moved2 = move.squaredNorm();
      if (moved2 < room * room && room > 0.0) {
        if (std::sqrt(moved2) + turned(p.a, true) + turned(p.b, false) < room) {
          ++skipped;
          return;
        }
      }
    }
    const CoreDisk da{ca, axis(p.a), shape_.r1};
    const CoreDisk db{cb, axis(p.b), shape_.r1};
    // the closest points' search starts from where they were at the last step, if the pair
    // kept a record of them
    const std::uint32_t last = last_record(p.a, floes.key[p.b]);
    Vec3 start = Vec3::Zero();
    if (last != no_record) start = history_[last].closest.cast<double>();
    const ContactGeometry g =
        floe_floe_contact(da, shape_.r2, db, shape_.r2, parallel_cos_, &separation_[p.listed], &start);
    if (g.touching) {
      out.emplace_back(p.a, p.b, last, false, p.shift_y, g, ContactResult{}, ContactRecord{});
    } else if (skip_apart_) {
      // (g.distance: the core disks' distance or a lower bound on it; 0 where not computed)
      const double spare = g.distance - apart_distance - apart_margin;
      if (spare > 0.0) {
        apart = {static_cast<float>(offset.x()), static_cast<float>(offset.y()), static_cast<float>(offset.z()),
                 static_cast<float>(spare), static_cast<float>(turned(p.a, true) + turned(p.b, false) + apart_margin)};
      }
    }
  };
  if (!barrier_x_) {
    // no barrier: the candidates alone, in their order (a floe without any costs nothing;
    // in a loose layer most floes have none)
    for (const CandidatePair& p : candidates) pair_contact(p);
    return;
  }
  // in slot order: a's floe contacts (sorted by b), then a's barrier contact
  for (std::uint32_t a = first; a < last; ++a) {
    for (; k < end && candidates[k].a == a; ++k) pair_contact(candidates[k]);
    if (!floes.fixed[a] &&
        floes.position[a].x() + shape_.outer_radius() > *barrier_x_) {
      const CoreDisk da{floes.position[a], spheres ? floe_axis(floes.orientation[a]) : axis(a), shape_.r1};
      const ContactGeometry g = floe_barrier_contact(da, shape_.r2, *barrier_x_, parallel_cos_);
      if (g.touching) out.emplace_back(a, 0u, last_record(a, barrier_key), true, 0.0, g, ContactResult{}, ContactRecord{});
    }
  }
}

bool record_less(const ContactRecord& x, const ContactRecord& y) {
  return x.key_a < y.key_a || (x.key_a == y.key_a && x.key_b < y.key_b);
}

std::vector<ContactRecord>::const_iterator find_record(const std::vector<ContactRecord>& history,
                                                       const ContactRecord& key, std::size_t hint) {
  const std::size_t n = history.size();
  std::size_t lo = 0, hi = n;  // the answer lies in [lo, hi]
  if (hint > n) hint = n;
  if (hint < n && record_less(history[hint], key)) {
    // forward: history[hint] < key, so the answer is past it
    std::size_t step = 1;
    lo = hint + 1;
    while (lo + step - 1 < n && record_less(history[lo + step - 1], key)) {
      lo += step;
      step *= 2;
    }
    hi = std::min(n, lo + step - 1);
  } else {
    // backward: key <= history[hint] (or hint == n), so the answer is at or before it
    std::size_t step = 1;
    hi = hint;
    while (hi >= step && !record_less(history[hi - step], key)) {
      hi -= step;
      step *= 2;
    }
    lo = hi >= step ? hi - step + 1 : 0;
  }
  return std::lower_bound(history.begin() + static_cast<std::ptrdiff_t>(lo),
                          history.begin() + static_cast<std::ptrdiff_t>(hi), key, record_less);
}

template <class Velocities>
void ContactStage::evaluate_contact(Active& c, const FloeArrays& floes, const Velocities& velocities, double dt) {
  const ContactGeometry& g = c.geometry;
  ContactResult& r = c.result;
  r = ContactResult{};
  const std::uint32_t key_a = floes.key[c.a];
  const std::uint32_t key_b = c.barrier ? barrier_key : floes.key[c.b];

  ContactRecord& rec = c.record;
  rec = ContactRecord{};
  rec.key_a = key_a;
  rec.key_b = key_b;
  // last step's record of this pair (find_block found it)
  std::uint64_t was_touching = 0;
  Vec3 tangential = Vec3::Zero();
  double twist = 0.0;
  if (c.last != no_record) {
    const ContactRecord& h = history_[c.last];
    was_touching = h.touching;
    tangential = h.tangential;
    twist = h.twist;
  }
  // where the core disks' closest points were found, the next step's search starts there
  if (!c.barrier && shape_.r1 > 0.0) rec.closest = closest_direction(g).cast<float>();

  const Vec3 ca = floes.position[c.a];
  Vec3 va, wa;
  velocities(c.a, va, wa);
  Vec3 cb = ca, vb = Vec3::Zero(), wb = Vec3::Zero(), vb_step = Vec3::Zero(), wb_step = Vec3::Zero();
  // the dashpot's viscosity for the effective mass: m against a fixed floe or the wall, m/2
  // between two free floes (each a square root, taken once in the constructor)
  double viscosity = viscosity_one_free_;
  if (!c.barrier) {
    cb = shifted_in_y(floes.position[c.b], c.shift_y);
    velocities(c.b, vb, wb);
    vb_step = floes.velocity[c.b];
    wb_step = floes.angular_velocity[c.b];
    if (!floes.fixed[c.a] && !floes.fixed[c.b]) viscosity = viscosity_two_free_;
  }
  const double k_n = law_.stiffness_n;
  const double r1 = shape_.r1, r2 = shape_.r2;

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
  // without the face manifold (every contact of spheres, and most of a pile's) only the single
  // point presses: the resultant's direction is its normal and the centre of pressure its
  // point, taken as they are instead of from the sums (which give them back only to
  // round-off, through a square root and four divisions), and no spread holds a twist
  const double face_weight = 1.0 - g.share;
  const bool one_point = !(face_weight > 0.0 && r1 > 0.0);
  Vec3 single_arm = Vec3::Zero();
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
    if (one_point) {
      single_arm = arm;
    } else {
      normal_sum += fv;
      pressure_moment += f.force * arm;
      spread_points[spread_count++] = {arm, f.force};
    }
    normal_total += f.force;
    r.elastic_energy += f.elastic_energy;
    r.abs_power += std::abs(f.force * un);
    if (overlap > r.max_overlap) {
      r.max_overlap = overlap;
      deepest_un = un;
    }
  };

  // a side of the face manifold: its springs all push along its normal n, so that each
  // point's normal speed is u0 + arm . (n x omega_rel), its force f n and moment
  // arm x f n = (f arm) x n, summed as f and f arm and crossed with n once
  auto press_side = [&](const FaceManifold::Side& s) {
    const Vec3 n = s.normal;
    const double u0 = w_rel.dot(n);
    const Vec3 spin = n.cross(omega_rel);
    double f_sum = 0.0, d_sum = 0.0;
    Vec3 moment = Vec3::Zero(), damping_moment = Vec3::Zero();
    for (int j = 0; j < s.count; ++j) {
      const int bit = s.bit[j];
      rec.touching |= std::uint64_t{1} << bit;
      const Vec3 arm(s.x[j] - ca.x(), s.y[j] - ca.y(), s.z[j] - ca.z());
      const double un = u0 + arm.dot(spin);
      const bool fresh = !((was_touching >> bit) & 1u);
      const double overlap = s.overlap[j];
      const NormalForce f = normal_point_force(law_, s.weight[j], overlap, un, viscosity, dt, fresh);
      f_sum += f.force;
      moment += f.force * arm;
      if (f.damping != 0.0) {
        d_sum += f.damping;
        damping_moment += f.damping * arm;
      }
      spread_points[spread_count++] = {arm, f.force};
      r.elastic_energy += f.elastic_energy;
      r.abs_power += std::abs(f.force * un);
      if (overlap > r.max_overlap) {
        r.max_overlap = overlap;
        deepest_un = un;
      }
    }
    const Vec3 fv = f_sum * n;
    force += fv;
    torque_a += moment.cross(n);
    damping += d_sum * n;
    damping_torque += damping_moment.cross(n);
    normal_sum += fv;
    pressure_moment += moment;
    normal_total += f_sum;
  };

  // the face manifold, weight 1 - s, and its energy at full weight
  double face_energy = 0.0;
  Vec3 couple_a = Vec3::Zero(), couple_b = Vec3::Zero();  // torque_on_a, torque_on_b parts
  if (!one_point) {
    const Eigen::Matrix3d ra = floes.orientation[c.a].toRotationMatrix();
    const FaceManifold m =
        c.barrier ? barrier_face_manifold(ca, ra, r1, r2, *barrier_x_, k_n, face_weight)
                  : floe_face_manifold(ca, ra, cb, floes.orientation[c.b].toRotationMatrix(), r1, r2, g, k_n, face_weight);
    for (int k = 0; k < m.sides; ++k) press_side(m.side[k]);
    for (int j = 0; j < m.pulls; ++j) {
      force += m.pull[j].force_on_b;
      torque_a += (m.pull[j].at - ca).cross(m.pull[j].force_on_b);
    }
    face_energy = m.energy;
    couple_a = m.couple_a;
    couple_b = m.couple_b;
    if (m.cores_intersect) r.cores_intersect = true;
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
    const double resultant = one_point ? normal_total : normal_sum.norm();
    const Vec3 n = resultant > 0.0 ? (one_point ? g.single.normal : Vec3(normal_sum / resultant)) : g.normal;
    const Vec3 arm = normal_total > 0.0 ? (one_point ? single_arm : Vec3(pressure_moment / normal_total))
                                        : Vec3(0.5 * (cb - ca));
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
  evaluate_forces(floes, velocity, angular_velocity, dt);
  sum_forces(floes, false);
}

void ContactStage::evaluate_forces(const FloeArrays& floes, const std::vector<Vec3>& velocity,
                                   const std::vector<Vec3>& angular_velocity, double dt) {
  evaluate_blocks(floes, StoredVelocities{velocity.data(), angular_velocity.data()}, dt);
}

template <class Velocities>
void ContactStage::evaluate_block(std::size_t t, const FloeArrays& floes, const Velocities& velocities, double dt) {
  std::vector<Active>& block = blocks_[t].value;
  BlockSums& sums = block_sums_[t].value;
  sums.cross.clear();
  sums.kept = sums.summed = sums.damped = 0;
  const std::uint32_t end = block_floes_[t + 1];
  for (std::size_t k = 0; k < block.size(); ++k) {
    Active& c = block[k];
    evaluate_contact(c, floes, velocities, dt);
    if (!c.barrier && c.b >= end) sums.cross.push_back(static_cast<std::uint32_t>(k));
    if (keeps_record(c)) ++sums.kept;
    if (in_sums(c)) ++sums.summed;
    if (in_damping(c)) ++sums.damped;
  }
}

template <class Velocities>
void ContactStage::evaluate_blocks(const FloeArrays& floes, const Velocities& velocities, double dt) {
  // each contact's forces on their own, each block on the thread that found it
  const std::size_t nb = blocks_.size();
  if (nb == 1) {
    evaluate_block(0, floes, velocities, dt);
  } else {
#pragma omp parallel num_threads(static_cast<int>(nb))
    for (std::size_t t = static_cast<std::size_t>(thread_index()); t < nb; t += static_cast<std::size_t>(thread_count())) {
      const auto t0 = std::chrono::steady_clock::now();
      evaluate_block(t, floes, velocities, dt);
      block_seconds_[t] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
}

ContactStage::FindEvaluateSeconds ContactStage::find_and_evaluate(const FloeArrays& floes,
                                                                  const std::vector<Vec3>& velocity,
                                                                  const std::vector<Vec3>& angular_velocity, double dt) {
  return find_and_evaluate_blocks(floes, StoredVelocities{velocity.data(), angular_velocity.data()}, dt);
}

ContactStage::FindEvaluateSeconds ContactStage::find_and_evaluate(const FloeArrays& floes,
                                                                  const VelocityPredictor& predicted, double dt) {
  return find_and_evaluate_blocks(floes, predicted, dt);
}

template <class Velocities>
ContactStage::FindEvaluateSeconds ContactStage::find_and_evaluate_blocks(const FloeArrays& floes,
                                                                         const Velocities& velocities, double dt) {
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  const auto t0 = Clock::now();
  const std::size_t nb = prepare_blocks(floes);
  FindEvaluateSeconds out;
  if (nb == 1) {
    floes_of_block(floes, 0);
    find_in_block(floes, 0);
    const auto t1 = Clock::now();
    evaluate_block(0, floes, velocities, dt);
    out.find = seconds(t0, t1);
    out.evaluate = seconds(t1, Clock::now());
    return out;
  }
  // each thread's find and evaluate times, to split the pass's wall time between the two
  find_evaluate_seconds_.assign(2 * nb, 0.0);
  const auto t1 = Clock::now();
#pragma omp parallel num_threads(static_cast<int>(nb))
  {
    const auto first = static_cast<std::size_t>(thread_index()), stride = static_cast<std::size_t>(thread_count());
    if (per_floe_) {  // (the same for every thread: all of them wait, or none)
      for (std::size_t t = first; t < nb; t += stride) floes_of_block(floes, t);
#pragma omp barrier
    }
    for (std::size_t t = first; t < nb; t += stride) {
      const auto a = Clock::now();
      find_in_block(floes, t);
      const auto b = Clock::now();
      evaluate_block(t, floes, velocities, dt);
      const auto c = Clock::now();
      find_evaluate_seconds_[2 * t] = seconds(a, b);
      find_evaluate_seconds_[2 * t + 1] = seconds(b, c);
      block_seconds_[t] = seconds(a, c);
    }
  }
  double find = 0.0, evaluate = 0.0;
  for (std::size_t t = 0; t < nb; ++t) {
    find += find_evaluate_seconds_[2 * t];
    evaluate += find_evaluate_seconds_[2 * t + 1];
  }
  const double pass = seconds(t1, Clock::now());
  const double share = find + evaluate > 0.0 ? find / (find + evaluate) : 0.5;
  out.find = seconds(t0, t1) + share * pass;
  out.evaluate = (1.0 - share) * pass;
  return out;
}

void ContactStage::sum_forces(FloeArrays& floes, bool replace) {
  // Each floe's forces and torques are summed in contact order, as one thread would sum them,
  // by the thread whose block holds its slot: block t's contacts touch floes of blocks t and
  // later only (b > a), so a floe of block t takes those of the earlier blocks' contacts that
  // reach it (their `cross` lists, in order) and then its own block's. The step's totals are
  // summed in chunks of contacts (sum_chunks): each block sums the chunks it holds whole, and
  // this thread the rest and the chunks' sums; the bits do not depend on the thread count
  const std::size_t nb = blocks_.size();
  const std::size_t n = floes.size();
  covered_.resize(track_covered_ ? n : 0);
  std::size_t kept = 0;
  for (std::size_t t = 0; t < nb; ++t) {
    block_sums_[t].value.first_record = kept;
    kept += block_sums_[t].value.kept;
  }
  next_history_.resize(kept);
  const std::size_t places = start_chunked_blocks(
      nb, [&](std::size_t t) { return block_sums_[t].value.summed; },
      [&](std::size_t t) -> ChunkedBlock<4>& { return block_sums_[t].value.sums; }, chunk_terms_);
  if (nb == 1 || n < parallel_min_floes) {
    for (std::size_t t = 0; t < nb; ++t) sum_block(t, floes, replace);
  } else {
#pragma omp parallel num_threads(static_cast<int>(nb))
    for (std::size_t t = static_cast<std::size_t>(thread_index()); t < nb; t += static_cast<std::size_t>(thread_count()))
      sum_block(t, floes, replace);
  }
  // the totals: counts and first maxima from each block in turn (a later block's maximum
  // counts only where it is larger, as in one pass), the sums in chunks of contacts
  stats_ = ContactStepStats{};
  for (std::size_t t = 0; t < nb; ++t) {
    const BlockSums& b = block_sums_[t].value;
    const ContactStepStats& x = b.stats;
    stats_.contacts += x.contacts;
    if (x.interpenetrations > 0 && stats_.interpenetrations == 0) {
      stats_.cut_a = x.cut_a;
      stats_.cut_b = x.cut_b;
    }
    stats_.interpenetrations += x.interpenetrations;
    stats_.barrier_overruns += x.barrier_overruns;
    if (x.barrier_overrun_depth > stats_.barrier_overrun_depth) {
      stats_.barrier_overrun_depth = x.barrier_overrun_depth;
      stats_.overrun_floe = x.overrun_floe;
    }
    if (x.max_overlap > stats_.max_overlap) {
      stats_.max_overlap = x.max_overlap;
      stats_.worst_a = x.worst_a;
      stats_.worst_b = x.worst_b;
    }
  }
  const std::array<double, 4> sums = chunked_total(
      nb, [&](std::size_t t) -> const ChunkedBlock<4>& { return block_sums_[t].value.sums; }, places,
      chunk_terms_.data());
  stats_.elastic_energy = sums[0];
  stats_.friction_loss = sums[1];
  stats_.abs_power = sums[2];
  stats_.barrier_force = sums[3];
  history_.swap(next_history_);
}

void ContactStage::sum_block(std::size_t t, FloeArrays& floes, bool replace) {
  const std::uint32_t first = block_floes_[t], last = block_floes_[t + 1];
  BlockSums& sums = block_sums_[t].value;
  if (replace) {
    // all bits zero is 0.0: the block's stretch of each array at once (World::clear_forces)
    std::memset(static_cast<void*>(floes.force.data() + first), 0, (last - first) * sizeof(Vec3));
    std::memset(static_cast<void*>(floes.torque.data() + first), 0, (last - first) * sizeof(Vec3));
  }
  const bool covering = track_covered_;
  if (covering) std::fill(covered_.begin() + first, covered_.begin() + last, std::uint8_t{0});
  // more than 45 degrees from the horizontal: one floe lies on the other
  const double lying = std::sqrt(0.5);
  // the earlier blocks' contacts on this block's floes
  for (std::size_t u = 0; u < t; ++u) {
    const std::vector<Active>& other = blocks_[u].value;
    for (std::uint32_t k : block_sums_[u].value.cross) {
      const Active& c = other[k];
      if (c.b < first || c.b >= last) continue;
      floes.force[c.b] += c.result.force_on_b;
      floes.torque[c.b] += c.result.torque_on_b;
      if (covering && c.result.pressed && c.geometry.normal.z() > lying) covered_[c.b] = 1;
    }
  }
  sums.stats = ContactStepStats{};
  const std::vector<Active>& block = blocks_[t].value;
  ContactRecord* record = next_history_.data() + sums.first_record;
  for (const Active& c : block) {
    const ContactResult& r = c.result;
    floes.force[c.a] -= r.force_on_b;
    floes.torque[c.a] -= r.torque_on_a;
    if (!c.barrier && c.b < last) {
      floes.force[c.b] += r.force_on_b;
      floes.torque[c.b] += r.torque_on_b;
    }
    if (covering && !c.barrier && r.pressed) {
      const double nz = c.geometry.normal.z();
      if (nz < -lying) covered_[c.a] = 1;
      else if (nz > lying && c.b < last) covered_[c.b] = 1;
    }
    sum_contact(c, floes, sums.stats);
    if (in_sums(c)) sums.sums.add({r.elastic_energy, r.friction_loss, r.abs_power, c.barrier ? r.force_on_b.x() : 0.0});
    if (keeps_record(c)) *record++ = c.record;
  }
}

void ContactStage::sum_contact(const Active& c, const FloeArrays& floes, ContactStepStats& stats) const {
  const ContactResult& r = c.result;
  // passing through: core disks that cut each other have no closest direction left to push
  // apart along. Against the barrier the normal stays +x however deep the overlap: a core
  // past the wall is an overrun, counted, and a floe is passing through only once all of it
  // is behind the wall (its rearmost point, r1 sqrt(1 - a_x^2) + r2 behind its centre)
  bool through = false;
  if (c.barrier) {
    const double ax = std::min(1.0, std::abs(floe_axis(floes.orientation[c.a]).x()));
    const double core_reach = shape_.r1 * std::sqrt(std::max(0.0, 1.0 - ax * ax));
    const double x = floes.position[c.a].x();
    const double past = x + core_reach - *barrier_x_;
    if (past > 0.0) {
      ++stats.barrier_overruns;
      if (past > stats.barrier_overrun_depth) {
        stats.barrier_overrun_depth = past;
        stats.overrun_floe = floes.id[c.a];
      }
    }
    through = x - core_reach - shape_.r2 >= *barrier_x_;
  } else {
    through = c.geometry.cores_intersect || r.cores_intersect;
  }
  if (r.max_overlap > stats.max_overlap) {
    stats.max_overlap = r.max_overlap;
    stats.worst_a = floes.id[c.a];
    stats.worst_b = c.barrier ? barrier_id : floes.id[c.b];
  }
  if (through && stats.interpenetrations++ == 0) {
    stats.cut_a = floes.id[c.a];
    stats.cut_b = c.barrier ? barrier_id : floes.id[c.b];
  }
  if (r.pressed) ++stats.contacts;
}

void ContactStage::floes_reordered(const std::vector<std::uint32_t>& old_keys, const std::vector<std::uint32_t>& order) {
  // old slot -> new slot (= new key)
  std::vector<std::uint32_t>& new_slot = reorder_slot_;
  new_slot.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_slot[order[k]] = static_cast<std::uint32_t>(k);
  // the new key of a floe's old one; false: it has left
  auto new_key = [&](std::uint32_t& key) {
    // the old keys increase along the old slots
    const auto at = std::lower_bound(old_keys.begin(), old_keys.end(), key);
    if (at == old_keys.end() || *at != key) return false;
    key = new_slot[static_cast<std::size_t>(at - old_keys.begin())];
    return true;
  };
  constexpr std::uint64_t half = (std::uint64_t{1} << face_bit_b) - 1;  // a's face points
  std::size_t out = 0;
  for (std::size_t k = 0; k < history_.size(); ++k) {
    const ContactRecord old = history_[k];
    ContactRecord r = old;
    if (!new_key(r.key_a) || (r.key_b != barrier_key && !new_key(r.key_b))) continue;
    if (r.key_b != barrier_key && r.key_b < r.key_a) {
      // the pair turned about: a is now b. The spring's force on the new b is minus that on
      // the old; the twist, the moment on b about the normal from a to b, keeps its sign (both
      // turn about); the face points' bits change halves
      std::swap(r.key_a, r.key_b);
      r.tangential = -r.tangential;
      r.closest = -r.closest;
      r.touching = (old.touching & ~((half << face_bit_b) | half)) | ((old.touching & half) << face_bit_b) |
                   ((old.touching >> face_bit_b) & half);
    }
    history_[out++] = r;
  }
  history_.resize(out);
  std::sort(history_.begin(), history_.end(), record_less);
}

ContactStage::DampingLoss ContactStage::damping_loss(const FloeArrays& floes, double dt) const {
  return damping_loss_at(StoredVelocities{floes.velocity.data(), floes.angular_velocity.data()}, dt);
}

ContactStage::DampingLoss ContactStage::damping_loss(const VelocityPredictor& kicked, double dt) const {
  return damping_loss_at(kicked, dt);
}

template <class Velocities>
ContactStage::DampingLoss ContactStage::damping_loss_at(const Velocities& velocities, double dt) const {
  // the dashpots' loss rate is minus the power of their forces and torques on the floes; each
  // contact's two terms, and their sums in contact order
  const double h = 0.5 * dt;
  // (inlined: called from the loops' own lambdas, it was not)
  auto terms = [&](const Active& c) __attribute__((always_inline)) {
    const ContactResult& r = c.result;
    Vec3 va, wa;
    velocities(c.a, va, wa);
    double rate = r.damping_on_b.dot(va) + r.damping_torque_a.dot(wa);
    if (!c.barrier) {
      Vec3 vb, wb;
      velocities(c.b, vb, wb);
      rate -= r.damping_on_b.dot(vb) + r.damping_torque_b.dot(wb);
    }
    return std::array<double, 2>{h * 0.5 * (r.damping_step_loss + rate), h * 0.5 * (3.0 * rate - r.damping_step_loss)};
  };
  const std::size_t nb = blocks_.size();
  const std::size_t places = start_chunked_blocks(
      nb, [&](std::size_t t) { return block_sums_[t].value.damped; },
      [&](std::size_t t) -> ChunkedBlock<2>& { return block_sums_[t].value.damping; }, chunk_damping_);
  auto block_terms = [&](std::size_t t) {
    const BlockSums& sums = block_sums_[t].value;
    for (const Active& c : blocks_[t].value)
      if (in_damping(c)) sums.damping.add(terms(c));
  };
  if (nb <= 1) {
    for (std::size_t t = 0; t < nb; ++t) block_terms(t);
  } else {
    // on the threads that found the contacts, whose caches hold them and their floes
#pragma omp parallel num_threads(static_cast<int>(nb))
    for (std::size_t t = static_cast<std::size_t>(thread_index()); t < nb; t += static_cast<std::size_t>(thread_count()))
      block_terms(t);
  }
  const std::array<double, 2> sum = chunked_total(
      nb, [&](std::size_t t) -> const ChunkedBlock<2>& { return block_sums_[t].value.damping; }, places,
      chunk_damping_.data());
  return DampingLoss{sum[0], sum[1]};
}

}  // namespace pancake
