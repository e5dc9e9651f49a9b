// The contact stages of a step: find contacts (broad phase, then narrow phase for each
// candidate) and contact forces (the contact law at every point, with the tangential spring
// of each contact carried from step to step).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/broad_phase.hpp"
#include "core/contact_law.hpp"
#include "core/floe_shape.hpp"
#include "core/integrate.hpp"
#include "core/narrow_phase.hpp"
#include "core/neighbour_list.hpp"
#include "core/parallel.hpp"
#include "core/state.hpp"

namespace pancake {

// the barrier's place in a pair of floe ids, and in a pair of keys (FloeArrays::key)
inline constexpr std::uint32_t barrier_id = 0xFFFFFFFFu;
inline constexpr std::uint32_t barrier_key = barrier_id;

// what a contact carries from one step to the next, keyed by the floes' keys (the history is
// in key order, as the contacts are; FloeArrays)
struct ContactRecord {
  std::uint32_t key_a = 0;
  std::uint32_t key_b = 0;  // barrier_key for the barrier
  // bit p: point p pressed at the last step (core/face_contact.hpp numbers them)
  std::uint64_t touching = 0;
  // N, the contact's tangential spring: its force on b (Eigen does not zero on construction: we do)
  Vec3 tangential = Vec3::Zero();
  double twist = 0.0;  // N m, its twisting spring: the moment on b about the contact normal
  // the single point's closest direction (a toward b) at the last step, where the core disks'
  // closest points were found (else zero): the next step's search starts from it
  // (disk_disk_closest). Floats: it only places the start
  Eigen::Vector3f closest = Eigen::Vector3f::Zero();
};

// records in order of (key_a, key_b), as the history keeps them
bool record_less(const ContactRecord& x, const ContactRecord& y);

// std::lower_bound(history, key, record_less), found by galloping from position hint: the
// same position, in a few probes when it lies near the hint. Contacts and their records are
// both in key order, so each contact's record is usually just past the last one found (a
// binary search over the whole history cost about 8% of the force stage in a pile)
std::vector<ContactRecord>::const_iterator find_record(const std::vector<ContactRecord>& history,
                                                       const ContactRecord& key, std::size_t hint);

// sums over the contacts of one step
struct ContactStepStats {
  std::size_t contacts = 0;           // touching pairs, barrier included
  double barrier_force = 0.0;         // N, x-force the floes push on the barrier with
  double elastic_energy = 0.0;        // J in the springs now
  double friction_loss = 0.0;         // J dissipated by friction this step (cap shrinking, sliding)
  double abs_power = 0.0;             // W, sum of |F . u| over points (energy moving through contacts)
  std::size_t interpenetrations = 0;  // pairs passing through: core disks that intersect, or a floe wholly behind the barrier
  std::uint32_t cut_a = 0, cut_b = 0;     // ids of the first such pair (cut_b: barrier_id for the barrier)
  // floes whose core disk reaches past the barrier: pressed harder than the wall's spring holds
  // over the rim's r2 (k_n r2 for a floe flat against it). The wall's normal stays +x however
  // deep, so the law still pushes them back and the force on the wall is still what the floes
  // push with; these are counted and reported, not stopped (SPEC.md section 2)
  std::size_t barrier_overruns = 0;
  double barrier_overrun_depth = 0.0;      // m, the deepest core's reach past the wall
  std::uint32_t overrun_floe = 0;          // id of that floe
  double max_overlap = 0.0;           // m, largest overlap delta
  std::uint32_t worst_a = 0, worst_b = 0;  // ids of the pair with the largest overlap
};

class ContactStage {
 public:
  // barrier_x: the wall's position, if the scene has one; parallel_cos: face-to-face threshold
  ContactStage(const ContactLaw& law, const FloeShape& shape, const MassModel& mass, double width,
               std::optional<double> barrier_x, double parallel_cos);

  void find_contacts(const FloeArrays& floes);
  // adds contact forces to floes.force/torque and updates the contact history; velocity and
  // angular_velocity are the floes' velocities at the time of the force evaluation
  void apply_forces(FloeArrays& floes, const std::vector<Vec3>& velocity,
                    const std::vector<Vec3>& angular_velocity, double dt);
  // apply_forces in its two halves: each contact's forces from the floes' velocities, then
  // their sum into floes.force/torque (cleared in between, if the caller wishes) and the
  // history
  void evaluate_forces(const FloeArrays& floes, const std::vector<Vec3>& velocity,
                       const std::vector<Vec3>& angular_velocity, double dt);
  // replace: each floe's force and torque set to its contacts' sum instead of added to what
  // it holds (each thread clears its own floes: a whole-array clear before would move every
  // floe's line to the clearing thread's cache and back)
  void sum_forces(FloeArrays& floes, bool replace = false);
  // find_contacts then evaluate_forces, the two in one pass of the threads: each finds its
  // block's contacts and evaluates them while they are in its cache, with one wait for the
  // slower thread instead of two. The velocities must be ready before: the arrays filled
  // first, or predicted for each contact's two floes from the forces still in `floes`. Returns the seconds that went to
  // finding and to evaluating, in the shares the threads spent on each
  struct FindEvaluateSeconds {
    double find = 0.0, evaluate = 0.0;
  };
  FindEvaluateSeconds find_and_evaluate(const FloeArrays& floes, const std::vector<Vec3>& velocity,
                                        const std::vector<Vec3>& angular_velocity, double dt);
  FindEvaluateSeconds find_and_evaluate(const FloeArrays& floes, const VelocityPredictor& predicted, double dt);
  // every candidate pair through the narrow phase, none skipped for being proven apart
  // before (apart_): the same bits either way; for tests, which compare the two
  void check_every_pair() {
    skip_apart_ = false;
    apart_.assign(apart_.size(), ApartPair{});
  }
  // candidate pairs skipped so far for being proven apart at an earlier step
  std::uint64_t pairs_skipped() const;
  // every floe has moved at most `bound` (m) since the last find (NeighbourList::moved)
  void floes_moved(double bound) { neighbours_.moved(bound); }

  // Energy (J) the dashpot forces of this step take from the floes in the two half kicks they
  // act through: the one that closed this step (now) and the one that opens the next (later).
  // Each half kick of length h = dt/2 takes F_d h (u_before + u_after)/2, with u the normal
  // approach speed at the point: before this step's last kick the floes moved at the step's
  // velocities, after it at the current ones, and the next kick changes them by as much again
  // (the same forces act through both), so u after it is 2 u_now - u_step. Sliding friction is
  // booked by the contact law itself (ContactStepStats::friction_loss).
  struct DampingLoss {
    double now = 0.0;    // J, in the half kick that closed this step
    double later = 0.0;  // J, in the half kick that opens the next step
  };
  DampingLoss damping_loss(const FloeArrays& floes, double dt) const;
  // the same before the step's second half kick, at the velocities `kicked` gives each
  // floe: the kick's own numbers when it is made from the step's forces over half the step
  // and the floes are isotropic (a sphere's kick is the predictor's: the same operations)
  DampingLoss damping_loss(const VelocityPredictor& kicked, double dt) const;

  // per floe, 1 where another floe is pressed under it (a contact whose normal points mostly
  // up from the other floe to it) at the last sum_forces: the interior of a pile gets no drag
  const std::vector<std::uint8_t>& covered() const { return covered_; }
  // whether sum_forces finds the covered floes (on by default; a world whose effects do not
  // ask turns it off)
  void track_covered(bool on) { track_covered_ = on; }

  const ContactStepStats& stats() const { return stats_; }
  const std::vector<ContactRecord>& history() const { return history_; }
  void set_history(std::vector<ContactRecord> h) { history_ = std::move(h); }
  // the floes are to be reordered (FloeArrays::reorder with `order`; old_keys: their keys
  // until then, so called before it): the history follows them to their new keys, a pair whose two floes swap places turned
  // about (its spring's force on the other floe, its face points' halves swapped), and is
  // sorted again; records of floes no longer present are dropped
  void floes_reordered(const std::vector<std::uint32_t>& old_keys, const std::vector<std::uint32_t>& order);
  const ContactLaw& law() const { return law_; }
  const NeighbourList& neighbours() const { return neighbours_; }

 private:
  // what one contact did this step, kept until the in-order sum
  struct ContactResult {
    // N, N m: on b, and the torques about each centre (a gets minus force_on_b and torque_on_a)
    Vec3 force_on_b = Vec3::Zero(), torque_on_a = Vec3::Zero(), torque_on_b = Vec3::Zero();
    // the dashpots' part of the same
    Vec3 damping_on_b = Vec3::Zero(), damping_torque_a = Vec3::Zero(), damping_torque_b = Vec3::Zero();
    double damping_step_loss = 0.0;  // W, the dashpots' loss at the step's velocities
    double elastic_energy = 0.0, friction_loss = 0.0, abs_power = 0.0, max_overlap = 0.0;
    bool pressed = false;          // some point pressed
    bool cores_intersect = false;  // a face point passed the other floe's face
  };
  struct Active {
    std::uint32_t a, b;  // slots; b unused for the barrier
    std::uint32_t last;  // its record of the last step in history_, or no_record
    bool barrier;
    double shift_y;
    ContactGeometry geometry;
    ContactResult result;
    ContactRecord record;  // what the contact carries to the next step
  };
  static constexpr std::uint32_t no_record = ~std::uint32_t{0};
  // the forces of contact c into its result and its record (from last step's, c.last);
  // velocities(i, v, w): floe i's velocity and angular velocity at the force evaluation
  template <class Velocities>
  void evaluate_contact(Active& c, const FloeArrays& floes, const Velocities& velocities, double dt);
  template <class Velocities>
  void evaluate_blocks(const FloeArrays& floes, const Velocities& velocities, double dt);
  template <class Velocities>
  FindEvaluateSeconds find_and_evaluate_blocks(const FloeArrays& floes, const Velocities& velocities, double dt);
  // the neighbour list brought up to date and this step's cuts between the blocks: the
  // number of blocks
  std::size_t prepare_blocks(const FloeArrays& floes);
  // the neighbour list was rebuilt: what is known of each pair it kept (its proof of being
  // apart, its last closest direction) follows it to its new place, the rest starts over
  void pairs_relisted(const FloeArrays& floes);
  // the axis and the turn since the list's rebuild (ApartPair) of each floe in block t, which
  // the pairs of every block read: each floe's once a step, not once for each of its pairs
  // (the threads wait for one another between this and find_in_block), where prepare_blocks
  // found it worth it (per_floe_)
  void floes_of_block(const FloeArrays& floes, std::size_t t);
  // 2 r1 |q_i - q_i,0| (ApartPair)
  double turned_since_rebuild(const FloeArrays& floes, std::uint32_t i) const;
  // block t's candidate pairs filtered and its contacts found
  void find_in_block(const FloeArrays& floes, std::size_t t);
  // block t's contacts evaluated, and its contacts with floes of later blocks listed
  template <class Velocities>
  void evaluate_block(std::size_t t, const FloeArrays& floes, const Velocities& velocities, double dt);
  // the contacts of floes [first, last), whose candidate pairs (in order) are given, into out,
  // in slot order
  void find_block(const FloeArrays& floes, std::uint32_t first, std::uint32_t last,
                  const std::vector<CandidatePair>& candidates, std::vector<Active>& out, std::uint64_t& skipped);
  // the cuts between nb blocks, from the last step's times
  void balance_blocks(std::size_t nb);
  // what sum_forces keeps of each block between its parallel part and the totals
  struct BlockSums {
    std::vector<std::uint32_t> cross;  // its contacts (places in the block) with b in a later block
    std::size_t kept = 0;              // records it keeps (evaluate_block)
    // its contacts with terms in the step's sums, and with a dashpot's (evaluate_block)
    std::size_t summed = 0, damped = 0;
    std::size_t first_record = 0;      // where they go in next_history_
    // its contacts' counts and maxima, the first of each kept (the sums are the terms')
    ContactStepStats stats;
    // the step's sums (sum_chunks) over its contacts that have terms in them (in_sums):
    // elastic energy, friction loss, |power|, and the x-force on the barrier (0 for a pair of
    // floes)
    ChunkedBlock<4> sums;
    // the same of DampingLoss (damping_loss_at, which is const: scratch)
    mutable ChunkedBlock<2> damping;
  };
  // a pair in reach that presses nowhere and keeps no spring leaves no record
  static bool keeps_record(const Active& c) { return c.result.pressed || c.record.tangential.squaredNorm() > 0.0; }
  // The step's sums are in chunks of the contacts with terms in them (sum_chunks): a pair
  // skipped for being proven apart (apart_) would have none, and is not there, so the
  // contacts that count are the same whether it was skipped or not (a restored run proves its
  // pairs apart again from nothing)
  static bool in_sums(const Active& c) {
    const ContactResult& r = c.result;
    return r.elastic_energy != 0.0 || r.friction_loss != 0.0 || r.abs_power != 0.0 ||
           (c.barrier && r.force_on_b.x() != 0.0);
  }
  static bool in_damping(const Active& c) {
    const ContactResult& r = c.result;
    return r.damping_step_loss != 0.0 || r.damping_on_b.squaredNorm() > 0.0 || r.damping_torque_a.squaredNorm() > 0.0 ||
           r.damping_torque_b.squaredNorm() > 0.0;
  }
  // block t's floes: forces and torques (cleared first where `replace`) from the earlier
  // blocks' contacts that reach them and from its own, and covered_; its records into
  // next_history_, its counts and maxima into block_sums_[t], each contact's terms of the
  // step's sums, and the sums of the chunks of them it holds whole (ChunkedBlock)
  void sum_block(std::size_t t, FloeArrays& floes, bool replace);
  // contact c's counts and maxima into stats
  void sum_contact(const Active& c, const FloeArrays& floes, ContactStepStats& stats) const;
  // damping_loss with velocities(i, v, w) giving floe i's velocities
  template <class Velocities>
  DampingLoss damping_loss_at(const Velocities& velocities, double dt) const;

  ContactLaw law_;
  FloeShape shape_;
  MassModel mass_;
  std::optional<double> barrier_x_;
  double parallel_cos_;
  NeighbourList neighbours_;
  double viscosity_one_free_, viscosity_two_free_;  // law_.viscosity(m), law_.viscosity(m / 2)
  // This step's contacts in blocks, one per thread: block t holds the contacts of the floes
  // in slots [block_floes_[t], block_floes_[t + 1]), found from their candidate pairs
  // (block_candidates_[t]), in slot order, so that the blocks in turn are all contacts in
  // order. A thread filters, finds and evaluates its own block: the two cores of a machine may
  // share no cache (on the 2-core machine a cache line takes ~250 ns from one to the other),
  // and handing contacts out in chunks to whichever thread came free moved most of them
  // across twice a step.
  std::vector<Padded<std::vector<Active>>> blocks_;
  std::vector<Padded<BlockSums>> block_sums_;
  // the step's sums over its contacts, in chunks of their places (sum_chunks, in_sums), so
  // that the bits do not depend on the cut into blocks: the sums of the chunks the blocks
  // hold whole (BlockSums::sums; the same of damping_loss_at's terms)
  std::vector<std::array<double, 4>> chunk_terms_;
  mutable std::vector<std::array<double, 2>> chunk_damping_;
  std::vector<std::uint8_t> covered_;  // per floe, from the last sum_forces (covered())
  bool track_covered_ = true;
  std::vector<std::uint32_t> block_floes_;
  std::vector<Padded<std::vector<CandidatePair>>> block_candidates_;
  std::vector<double> block_share_;    // the cuts, as shares of the floes (nb + 1)
  std::vector<double> block_seconds_;  // what each block took to find and evaluate, s
  std::vector<double> find_evaluate_seconds_;  // in find_and_evaluate: each block's two parts, s
  std::vector<double> block_next_share_;
  std::vector<ContactRecord> history_, next_history_;
  std::vector<std::uint32_t> reorder_slot_;  // floes_reordered: each old slot's new one
  // for each pair of the neighbour list, its closest direction when last computed (zero: not
  // yet), which bounds most near misses apart at the next step (floe_floe_contact). It only
  // saves work: a step restored without it gives the same bits. A rebuild of the list moves
  // each kept pair's to its new place (pairs_relisted).
  std::vector<Vec3> separation_;
  std::uint64_t separation_list_ = ~std::uint64_t{0};  // the list's rebuild it belongs to
  // Pairs proven apart with room to spare skip their narrow phase until the floes may have
  // closed that room. A pair found apart with its core disks at least d apart (a lower bound)
  // cannot press while they are farther than reach plus the face window: it has `spare`, d
  // less that. Since then b's centre has moved by |D - D_then| from a's (D = c_b - c_a) and
  // each disk's points by at most r1 ||R - R_then|| about its centre, so the disks are still
  // at least d - |D - D_then| - r1 (||R_a - R_a,then|| + ||R_b - R_b,then||) apart, and the pair
  // is skipped while that leaves room. ||R - R_then|| <= 2 |q - q_then| for unit quaternions
  // of either sign, which is at most |q - q_0| + |q_0 - q_then| for any four numbers q_0: each
  // floe's orientation at the list's rebuild in floats (rebuild_orientation_), taken with the
  // sign nearer q. A floe pitching with the wave turns
  // little, and neighbours ride it together, so a pair stays skipped for many steps where a
  // bound from the fastest floe's motion gave it one or two. It only saves work: a skipped pair
  // is one the narrow phase would find apart or (a face candidate) pressing at no point, whose
  // forces are zero. Per listed pair; a rebuild of the list keeps the proofs of the pairs it
  // keeps, with the floes' turns between the two rebuilds added (pairs_relisted).
  struct ApartPair {
    float dx = 0.0f, dy = 0.0f, dz = 0.0f;  // m, D then
    float spare = 0.0f;   // m, less a margin for the floats' rounding (0: not proven apart)
    float turned = 0.0f;  // m, r1 (||R_a,then - R_a,0|| + the same of b), plus that margin
  };
  std::vector<ApartPair> apart_;
  // each thread's copies of the numbers its places take from outside its stretch, as a
  // rebuild moves them (pairs_relisted)
  std::vector<Padded<std::vector<Vec3>>> outside_separation_;
  std::vector<Padded<std::vector<ApartPair>>> outside_apart_;
  std::vector<Eigen::Vector4f> rebuild_orientation_;
  // this step's, per floe (floes_of_block, where per_floe_): the axis, and 2 r1 |q - q_0|, m
  // (ApartPair)
  std::vector<Vec3> axis_;
  std::vector<double> turned_;
  bool per_floe_ = false;
  bool skip_apart_ = true;                          // check_every_pair()
  std::vector<Padded<std::uint64_t>> skipped_;      // per block: pairs_skipped()
  ContactStepStats stats_;
};

}  // namespace pancake
