// Contacts in whole simulations: restitution of head-on collisions (rim, face, barrier),
// Coulomb friction in sliding and oblique impacts, sticking, and face-to-face rest.
#include "core/contacts.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <optional>
#include <tuple>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/parallel.hpp"
#include "scene_builders.hpp"
#include "test_support.hpp"

namespace pancake {
namespace {

using testing::contact_scene;
using testing::floe_at;
using testing::run_until;
using testing::ScopedThreads;

const FloeShape paper = make_floe_shape(1.0, 0.167, 900.0);

// two flat floes side by side approaching rim to rim at 1 m/s each
double rim_restitution(double e) {
  Scene s = contact_scene(e, 0.35, 0.3);
  const double gap = 0.01;
  s.floes.place = {floe_at({10, 5, 0}, {1, 0, 0}), floe_at({10 + 1.0 + gap, 5, 0}, {-1, 0, 0})};
  World w(s);
  run_until(w, 0.3);
  const auto& v = w.floes().velocity;
  return (v[1].x() - v[0].x()) / 2.0;
}

// two stacked flat floes approaching face to face
double face_restitution(double e) {
  Scene s = contact_scene(e, 0.35, 0.3);
  const double gap = 0.01;
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 1}), floe_at({10, 5, 0.167 + gap}, {0, 0, -1})};
  World w(s);
  run_until(w, 0.3);
  const auto& v = w.floes().velocity;
  return (v[1].z() - v[0].z()) / 2.0;
}

// a flat floe hitting the barrier edge on
double barrier_restitution(double e) {
  Scene s = contact_scene(e, 0.35, 0.3);
  s.barrier = BarrierConfig{20.0};
  s.floes.place = {floe_at({20.0 - 0.5 - 0.01, 5, 0}, {1, 0, 0})};
  World w(s);
  run_until(w, 0.3);
  return -w.floes().velocity[0].x();
}

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, RimContactGivesTheScenesRestitution) {
  const double e = GetParam();
  const double got = rim_restitution(e);
  std::printf("[ rim     ] e = %.2f measured %.5f (%+.3f%%)\n", e, got, 100 * (got / e - 1));
  EXPECT_NEAR(got / e, 1.0, 0.01);
}

TEST_P(Restitution, FaceContactGivesTheScenesRestitution) {
  const double e = GetParam();
  const double got = face_restitution(e);
  std::printf("[ face    ] e = %.2f measured %.5f (%+.3f%%)\n", e, got, 100 * (got / e - 1));
  EXPECT_NEAR(got / e, 1.0, 0.01);
}

TEST_P(Restitution, BarrierContactGivesTheScenesRestitution) {
  const double e = GetParam();
  const double got = barrier_restitution(e);
  std::printf("[ barrier ] e = %.2f measured %.5f (%+.3f%%)\n", e, got, 100 * (got / e - 1));
  EXPECT_NEAR(got / e, 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Values, Restitution, ::testing::Values(0.1, 0.25, 0.5, 0.75, 0.9, 1.0));

TEST(Friction, SlidingFloeStopsAfterCoulombDistance) {
  // A floe sliding face down on a fixed floe stops after d = v^2 / (2 mu g). The incremental
  // spring first loads elastically over mu m g / k_t at half the Coulomb force on average,
  // which adds mu m g / (2 k_t): that term is the model's, derived, not fitted. The slide is
  // kept short (7% of the radius) because a floe overhanging the edge of the one below
  // pitches onto that edge, whose push along the tilted face is real but not Coulomb's.
  const double v = 0.5, mu = 0.35, g = 9.81;
  Scene s = contact_scene(0.25, mu, 1.0);
  s.gravity = GravityConfig{g};
  const double k = s.contact->stiffness, kt = 0.6 * k;
  const double sag = paper.mass * g / k;  // static overlap under the floe's weight
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 0}, {0, 0, 1}, true),
                   floe_at({10, 5, 0.167 - sag}, {v, 0, 0})};
  World w(s);
  // the first stop: the velocity along x changes sign
  while (w.time() < 1.0 && w.floes().velocity[1].x() > 0.0) w.step();
  const double travelled = w.floes().position[1].x() - 10.0;
  const double coulomb = v * v / (2 * mu * g);
  const double expected = coulomb + mu * paper.mass * g / (2 * kt);
  std::printf("[ slide ] stopped after %.6f m; Coulomb %.6f m + elastic loading %.6f m (%+.3f%%)\n",
              travelled, coulomb, expected - coulomb, 100 * (travelled / expected - 1));
  EXPECT_NEAR(travelled / expected, 1.0, 0.01);
  // and the floe stayed face down on the other
  EXPECT_GT(floe_axis(w.floes().orientation[1]).z(), std::cos(0.05));
}

TEST(Friction, ObliqueRimImpactInGrossSliding) {
  // Flat floe hitting the barrier with a large sideways speed: the rim point slips throughout.
  // Normal impulse J = (1 + e) m v_n; friction impulse mu J against the slip, acting at lever
  // arm R (the rim, R = r1 + r2) about the axis: dv_y = -mu (1 + e) v_n, dw_z = -mu J R / Izz.
  // slow normal approach (small overlap, so the lever arm is the rim's to 0.3%) and a fast
  // sideways speed (the spring reaches the cap within a small part of the contact)
  const double e = 0.5, mu = 0.35, vn = 0.2, vt = 6.0;
  Scene s = contact_scene(e, mu, 0.3);
  s.barrier = BarrierConfig{20.0};
  s.floes.place = {floe_at({20.0 - 0.5 - 0.002, 5, 0}, {vn, vt, 0})};
  World w(s);
  run_until(w, 0.3);
  const Vec3& v = w.floes().velocity[0];
  const Vec3& om = w.floes().angular_velocity[0];
  const double e_got = -v.x() / vn;
  const double j = (1 + e_got) * paper.mass * vn;
  const double r = paper.outer_radius();
  const double dvy_expected = -mu * j / paper.mass;
  const double dwz_expected = -mu * j * r / paper.inertia.z();
  std::printf("[ oblique ] dv_y %.6f (Coulomb %.6f), dw_z %.6f (Coulomb %.6f)\n", v.y() - vt, dvy_expected,
              om.z(), dwz_expected);
  EXPECT_NEAR((v.y() - vt) / dvy_expected, 1.0, 0.01);
  EXPECT_NEAR(om.z() / dwz_expected, 1.0, 0.01);
  // the slip velocity of the rim point kept its sign: gross sliding held throughout
  EXPECT_GT(v.y() + om.z() * r, 0.0);
}

TEST(Friction, StickingContactDoesNotSlip) {
  // a resting floe nudged sideways below the slip threshold v < mu g sqrt(m / k_t) rides the
  // tangential spring elastically: no friction loss, displacement bounded by v sqrt(m / k_t)
  const double mu = 0.35, g = 9.81, v = 0.02;
  Scene s = contact_scene(0.25, mu, 2.0);
  s.gravity = GravityConfig{g};
  const double k = s.contact->stiffness, kt = 0.6 * k;
  ASSERT_LT(v, mu * g * std::sqrt(paper.mass / kt));
  const double sag = paper.mass * g / k;
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 0}, {0, 0, 1}, true), floe_at({10, 5, 0.167 - sag}, {v, 0, 0})};
  World w(s);
  double max_dx = 0.0;
  while (w.time() < 2.0) {
    w.step();
    max_dx = std::max(max_dx, std::abs(w.floes().position[1].x() - 10.0));
  }
  EXPECT_EQ(w.ledger().dissipated_friction, 0.0);
  // bound: the spring amplitude, plus the rocking of the floe on its manifold (10%)
  EXPECT_LT(max_dx, 1.1 * v * std::sqrt(paper.mass / kt));
}

void expect_comes_to_rest(double tilt_degrees) {
  Scene s = contact_scene(0.25, 0.35, 20.0);
  s.gravity = GravityConfig{9.81};
  const double t = tilt_degrees * M_PI / 180.0;
  const double drop = 0.02 + 0.5 * std::sin(t);
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 0}, {0, 0, 1}, true),
                   floe_at({10, 5, 0.167 + drop}, {0, 0, 0}, {std::sin(t), 0, std::cos(t)})};
  World w(s);
  run_until(w, 10.0);
  const Vec3 x10 = w.floes().position[1];
  run_until(w, 20.0);
  const double moved = (w.floes().position[1] - x10).norm();
  const double spin = w.floes().angular_velocity[1].norm();
  std::printf("[ rest %.0f deg ] moved %.3e m over the last 10 s, angular speed %.3e rad/s\n", tilt_degrees,
              moved, spin);
  EXPECT_LT(moved, 1e-3);
  EXPECT_LT(spin, 1e-3);
  // the floe ends flat on the other, with the static overlap of total stiffness k_ne
  const double overlap = 0.167 - (w.floes().position[1].z() - 0.0);
  EXPECT_NEAR(overlap / (paper.mass * 9.81 / s.contact->stiffness), 1.0, 0.01);
  EXPECT_GT(floe_axis(w.floes().orientation[1]).z(), std::cos(1e-3));
}

TEST(FaceContact, FlatFloeDroppedOnAnotherComesToRest) { expect_comes_to_rest(0.0); }
TEST(FaceContact, TiltedFloeDroppedOnAnotherComesToRest) { expect_comes_to_rest(2.0); }

TEST(Energy, ElasticFrictionlessCollisionConservesEnergy) {
  for (int kind = 0; kind < 2; ++kind) {
    Scene s = contact_scene(1.0, 0.0, 0.3);
    s.run.dt = 2e-5;
    if (kind == 0)
      s.floes.place = {floe_at({10, 5, 0}, {1, 0, 0}), floe_at({11.01, 5, 0}, {-1, 0, 0})};
    else
      s.floes.place = {floe_at({10, 5, 0}, {0, 0, 1}), floe_at({10, 5, 0.177}, {0, 0, -1})};
    World w(s);
    const double e0 = w.ledger().total();
    double worst = 0.0;
    while (w.time() < 0.3) {
      w.step();
      worst = std::max(worst, std::abs(w.ledger().total() / e0 - 1.0));
    }
    std::printf("[ elastic %s ] worst |E/E0 - 1| during and after contact %.2e\n", kind ? "face" : "rim", worst);
    EXPECT_LT(std::abs(w.ledger().kinetic / e0 - 1.0), 1e-6);
  }
}

TEST(Energy, LedgerClosesWithDampingAndFriction) {
  // an oblique barrier impact in gross sliding: dashpot and Coulomb slip both dissipate
  Scene s = contact_scene(0.5, 0.35, 0.3);
  s.barrier = BarrierConfig{20.0};
  s.floes.place = {floe_at({20.0 - 0.5 - 0.002, 5, 0}, {0.2, 6, 0})};
  World w(s);
  run_until(w, 0.3);
  const EnergyLedger& l = w.ledger();
  std::printf("[ ledger ] dissipated normal %.4f J, friction %.4f J, error %.2e of %.4f J flowed\n",
              l.dissipated_normal, l.dissipated_friction, l.relative_error(), l.flowed);
  EXPECT_GT(l.dissipated_normal, 0.0);
  EXPECT_GT(l.dissipated_friction, 0.0);
  EXPECT_LT(std::abs(l.relative_error()), 1e-4);
}

// the galloping search from a hint finds exactly what a binary search over the whole history
// finds, from every hint, for records present and absent, at both ends and past them
TEST(ContactHistory, FindRecordFromAnyHintIsTheLowerBound) {
  std::vector<ContactRecord> history;
  std::uint32_t a = 1;
  for (int i = 0; i < 300; ++i) {
    // gaps of 0..2 in key_a and several partners per floe, as a pile's history has
    a += static_cast<std::uint32_t>((i * 7) % 3 == 0 ? 2 : (i % 4 == 0 ? 1 : 0));
    ContactRecord r;
    r.key_a = a;
    r.key_b = a + 1 + static_cast<std::uint32_t>(i % 5) * 3;
    if (!history.empty() && !record_less(history.back(), r)) r.key_b = history.back().key_b + 1;
    history.push_back(r);
  }
  ASSERT_TRUE(std::is_sorted(history.begin(), history.end(), record_less));
  std::vector<ContactRecord> keys = history;  // present
  for (const ContactRecord& r : history) {     // absent: between and around the present ones
    ContactRecord k = r;
    k.key_b += 1;
    keys.push_back(k);
    k.key_b = 0;
    keys.push_back(k);
  }
  keys.push_back(ContactRecord{});  // before all
  ContactRecord last;
  last.key_a = a + 10;
  keys.push_back(last);  // after all
  const std::vector<ContactRecord> empty;
  int checked = 0;
  for (const std::vector<ContactRecord>* h : std::initializer_list<const std::vector<ContactRecord>*>{&history, &empty}) {
    for (const ContactRecord& key : keys) {
      const auto expected = std::lower_bound(h->begin(), h->end(), key, record_less);
      for (std::size_t hint = 0; hint <= h->size() + 2; ++hint) {
        ASSERT_EQ(find_record(*h, key, hint) - h->begin(), expected - h->begin())
            << "key (" << key.key_a << ", " << key.key_b << ") hint " << hint;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100000);
}

// Two layers of 6 x 6 disks of the given diameter under gravity (contact: e = 0.25, mu =
// 0.35), the upper one offset by half a spacing and lifted by `lift`: velocities of up to
// `speed` (0.4 of it vertically), axes tilted by up to `tilt`, spins scaled by `spin`; floe 7
// fixed
Scene two_layers(double diameter, double spacing, double lift, double speed, double tilt, double spin, int side = 6) {
  Scene s = contact_scene(0.25, 0.35, 1.0);
  s.floes.diameter = diameter;
  s.gravity = GravityConfig{};
  for (int layer = 0; layer < 2; ++layer)
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j) {
        const double k = side * j + i + 50 * side * layer / 6;
        const Vec3d p{5.0 + spacing * (i + 0.5 * layer), 2.0 + spacing * (j + 0.5 * layer), lift * layer};
        const Vec3d v{speed * std::sin(k), speed * std::cos(1.3 * k), 0.4 * speed * std::sin(0.4 * k)};
        const Vec3d n{tilt * std::sin(2.1 * k), tilt * std::cos(0.7 * k), 1.0};
        s.floes.place.push_back(floe_at(p, v, n, k == 7, {0.3 * spin * std::cos(k), 0.2 * spin * std::sin(k), 0.5 * spin}));
      }
  return s;
}

// Each thread finds and evaluates the contacts of its own block of floes, with cuts that follow
// the last step's times; the forces are then summed in contact order. A pile pressed together
// from the start (two layers, the upper one resting half on four floes of the lower, every
// floe tilted and moving a little) must step to the same bits on any number of threads,
// wherever the cuts fall, and when the count changes between steps (as run.threads = 0 does).

TEST(ContactVelocities, EachContactPredictsItsFloesAsTheWholeArrayPassDoes) {
  // Without drag each contact predicts its two floes' velocities at the force evaluation from
  // their last forces, before the step clears them; with it one pass predicts every floe's.
  // A pressed two-layer pile under gravity, tilted and spinning disks (the full rotational
  // prediction), one floe fixed: the two give the same bits at every step. Spheres too (the
  // isotropic prediction).
  for (double diameter : {1.0, 0.167}) {
    auto pile = [diameter] { return two_layers(diameter, 0.985 * diameter, 0.16, 0.05, 0.05, 1.0); };
    World per_contact(pile()), whole_pass(pile());
    whole_pass.predict_every_floe();
    std::size_t most = 0;
    for (int step = 0; step < 120; ++step) {
      per_contact.step();
      whole_pass.step();
      most = std::max(most, per_contact.contact_stats()->contacts);
      const FloeArrays& a = per_contact.floes();
      const FloeArrays& b = whole_pass.floes();
      for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.velocity[i], b.velocity[i]) << "floe " << i << ", step " << step << ", diameter " << diameter;
        ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << "floe " << i << ", step " << step;
        ASSERT_EQ(a.position[i], b.position[i]) << "floe " << i << ", step " << step;
      }
      ASSERT_EQ(per_contact.ledger().dissipated_normal, whole_pass.ledger().dissipated_normal) << "step " << step;
    }
    EXPECT_GT(most, 36u) << "diameter " << diameter;  // the layers press on each other
    EXPECT_GT(per_contact.ledger().dissipated_normal, 0.0);
  }
}

TEST(ContactStage, PairsProvenApartSkipTheNarrowPhaseAndKeepTheBits) {
  // A candidate pair found apart with room to spare skips the narrow phase until the floes
  // may have closed that room (their relative move and their turns since). Two
  // layers of tilted, spinning disks with gaps of a tenth of a diameter, thrown at one another
  // under gravity, a barrier through the last column: at every step the same bits as with
  // every pair checked, while many pairs were skipped and many pressed
  auto layers = [] {
    Scene s = two_layers(1.0, 1.1, 0.17, 0.6, 0.08, 2.0);
    BarrierConfig barrier;
    barrier.position = 11.0;
    s.barrier = barrier;
    return s;
  };
  World skipping(layers()), checking(layers());
  checking.check_every_pair();
  std::size_t pressed = 0;
  for (int step = 0; step < 400; ++step) {
    skipping.step();
    checking.step();
    pressed += skipping.contact_stats()->contacts;
    const FloeArrays& a = skipping.floes();
    const FloeArrays& b = checking.floes();
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.position[i], b.position[i]) << "floe " << i << ", step " << step;
      ASSERT_EQ(a.velocity[i], b.velocity[i]) << "floe " << i << ", step " << step;
      ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << "floe " << i << ", step " << step;
      ASSERT_EQ(a.orientation[i].coeffs(), b.orientation[i].coeffs()) << "floe " << i << ", step " << step;
    }
    ASSERT_EQ(skipping.ledger().dissipated_normal, checking.ledger().dissipated_normal) << "step " << step;
    ASSERT_EQ(skipping.ledger().dissipated_friction, checking.ledger().dissipated_friction) << "step " << step;
    // the step's sums, in chunks of the contacts that have terms in them: the same chunks
    // whether the pairs proven apart were skipped or not
    const ContactStepStats& x = *skipping.contact_stats();
    const ContactStepStats& y = *checking.contact_stats();
    ASSERT_EQ(x.elastic_energy, y.elastic_energy) << "step " << step;
    ASSERT_EQ(x.abs_power, y.abs_power) << "step " << step;
    ASSERT_EQ(x.friction_loss, y.friction_loss) << "step " << step;
    ASSERT_EQ(x.barrier_force, y.barrier_force) << "step " << step;
  }
  EXPECT_EQ(checking.contact_stage()->pairs_skipped(), 0u);
  EXPECT_GT(skipping.contact_stage()->pairs_skipped(), 5000u);
  EXPECT_GT(pressed, 1000u);
}

TEST(ContactStage, ProofsKeptThroughRebuildsOnTheThreadsAreOneThreadsProofs) {
  // The rebuild moves each kept pair's proof and closest direction to its new place, each
  // thread a stretch of the list, with copies of what its places take from the others'
  // stretches. 392 tilted, spinning disks in two layers, thrown at one another (about 1000
  // listed pairs, ten rebuilds in 150 steps): on 2, 3 and 7 threads the same pairs skipped
  // at every step as on one, and the same bits
  auto layers = [] { return two_layers(1.0, 1.1, 0.17, 0.6, 0.08, 2.0, 14); };
  if (!ScopedThreads::runs(2)) GTEST_SKIP() << "built without OpenMP: one thread only";
  for (int threads : {2, 3, 7}) {
    World one(layers()), many(layers());
    std::uint64_t rebuilds = 0;
    for (int step = 0; step < 150; ++step) {
      {
        const ScopedThreads use(1);
        one.step();
      }
      {
        const ScopedThreads use(threads);
        many.step();
      }
      ASSERT_EQ(many.contact_stage()->pairs_skipped(), one.contact_stage()->pairs_skipped())
          << "step " << step << ", " << threads << " threads";
      for (std::size_t i = 0; i < one.floes().size(); ++i)
        ASSERT_EQ(many.floes().position[i], one.floes().position[i]) << "floe " << i << ", step " << step;
      rebuilds = one.contact_stage()->neighbours().rebuilds();
    }
    EXPECT_GT(one.contact_stage()->neighbours().listed_count(), 4 * parallel_min_floes);
    EXPECT_GE(rebuilds, 10u);
    EXPECT_GT(one.contact_stage()->pairs_skipped(), 20000u);
  }
}

// a contact stage for the paper's floes (1 m by 167 mm, k_n = 167 kN/m, an 8 degree face
// angle) on a domain 20 m wide without a barrier
ContactStage paper_floe_stage() {
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  ContactLaw law;
  law.stiffness_n = 167e3;
  const MassModel mass{shape.mass, shape.mass, shape.inertia};
  return ContactStage(law, shape, mass, 20.0, std::nullopt, std::cos(8.0 * std::numbers::pi / 180.0));
}

TEST(ContactStage, APairProvenApartIsCheckedAgainOnceItsFloesMayHaveClosedTheRoom) {
  // Disk b lies flat over a, their faces overlapping in projection and their core disks
  // 0.2095 m apart: past the pressing distance (reach 0.167 m plus the face window, 0.20875 m)
  // by 0.75 mm, which is the pair's room. Moving both floes together leaves the room as it
  // was: the pair is skipped. Then lowering b by 44 mm (its points then 1.5 mm into reach), or
  // tilting it by 0.13 rad about its centre (its rim over a then dips 54 mm), closes the room
  // and more: the pair is checked and found pressing, though the first leaves the floes' turns
  // and the second their relative position as they were. (Every move stays within the
  // neighbour list's skin, so that the list is not rebuilt: the next test rebuilds it.)
  const std::vector<Vec3> rest(2, Vec3::Zero());
  for (int closing = 0; closing < 2; ++closing) {
    FloeArrays f;
    f.push_back(0, Vec3(5.0, 5.0, 0.0), Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
    f.push_back(1, Vec3(5.6, 5.0, 0.2095), Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
    ContactStage stage = paper_floe_stage();
    auto contacts = [&] {
      stage.find_contacts(f);
      stage.apply_forces(f, rest, rest, 1e-3);
      return stage.stats().contacts;
    };
    ASSERT_EQ(contacts(), 0u);
    ASSERT_EQ(stage.pairs_skipped(), 0u);
    for (Vec3& x : f.position) x += Vec3(0.0, 0.0, 0.01);  // together
    EXPECT_EQ(contacts(), 0u);
    EXPECT_EQ(stage.pairs_skipped(), 1u) << "the pair's room is the same after a common move";
    if (closing == 0) {
      f.position[1].z() -= 0.044;
    } else {
      f.orientation[1] = Quat(Eigen::AngleAxisd(-0.13, Vec3::UnitY()));  // its rim over a down
    }
    EXPECT_EQ(contacts(), 1u) << (closing == 0 ? "b lowered" : "b tilted");
    EXPECT_EQ(stage.pairs_skipped(), 1u);
  }
}

TEST(ContactStage, AProofOfBeingApartOutlivesTheNeighbourListsRebuildWithTheTurnsBetween) {
  // The pair of the test before, proven apart with its 0.75 mm of room. Moving both floes
  // together by more than half the list's skin (0.1 m) rebuilds the list, and the proof
  // follows the pair to its new place in it: skipped again. A third floe that comes into the
  // list beside them at the rebuild, in a lower slot, puts the pair last instead of first:
  // the proof must still find it. Then b is tilted by 0.13 rad (its rim over a dips 54 mm)
  // at the same time as the rebuild: the new list starts its turns from the new
  // orientations, so only the turn the kept proof took in at the rebuild can say that
  // the room has closed. Each time the counts are those of a stage that checks every pair.
  const std::vector<Vec3> rest(3, Vec3::Zero());
  for (int third = 0; third < 2; ++third) {
    FloeArrays f;
    // floe 0 far off (no pairs) or, from the first rebuild on, beside the pair
    f.push_back(0, Vec3(50.0, 5.0, 0.0), Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
    f.push_back(1, Vec3(5.0, 5.0, 0.0), Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
    f.push_back(2, Vec3(5.6, 5.0, 0.2095), Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
    ContactStage stage = paper_floe_stage(), every = paper_floe_stage();
    every.check_every_pair();
    auto contacts = [&] {
      FloeArrays a = f, b = f;
      for (FloeArrays* x : {&a, &b}) {
        std::fill(x->force.begin(), x->force.end(), Vec3::Zero());
        std::fill(x->torque.begin(), x->torque.end(), Vec3::Zero());
      }
      stage.find_contacts(a);
      stage.apply_forces(a, rest, rest, 1e-3);
      every.find_contacts(b);
      every.apply_forces(b, rest, rest, 1e-3);
      EXPECT_EQ(stage.stats().contacts, every.stats().contacts);
      EXPECT_EQ(a.force, b.force);
      EXPECT_EQ(a.torque, b.torque);
      return stage.stats().contacts;
    };
    ASSERT_EQ(contacts(), 0u);
    ASSERT_EQ(stage.pairs_skipped(), 0u);
    const std::uint64_t rebuilds = stage.neighbours().rebuilds();
    for (std::size_t i = 1; i < 3; ++i) f.position[i] += Vec3(0.3, 0.0, 0.01);  // together, past half the skin
    if (third == 1) f.position[0] = Vec3(5.6, 6.03, 0.1);  // within the list's reach of both, apart
    EXPECT_EQ(contacts(), 0u);
    ASSERT_EQ(stage.neighbours().rebuilds(), rebuilds + 1);
    ASSERT_EQ(stage.neighbours().listed_count(), third == 1 ? 3u : 1u);
    EXPECT_EQ(stage.pairs_skipped(), 1u) << "the proof kept through the rebuild, third floe " << third;
    // tilted during the next rebuild
    for (std::size_t i = 1; i < 3; ++i) f.position[i] += Vec3(0.3, 0.0, 0.0);
    f.position[0] += Vec3(0.3, 0.0, 0.0);
    f.orientation[2] = Quat(Eigen::AngleAxisd(-0.13, Vec3::UnitY()));
    EXPECT_EQ(contacts(), 1u) << "b tilted as the list was rebuilt, third floe " << third;
    ASSERT_EQ(stage.neighbours().rebuilds(), rebuilds + 2);
    EXPECT_EQ(every.pairs_skipped(), 0u);
  }
}

// Tilted, spinning disks in two layers that press on each other (the upper layer lies on the
// lower: covered), with velocities to evaluate them at, and the paper's law with friction
struct PressedLayers {
  FloeArrays floes;
  std::vector<Vec3> v, w;
};
PressedLayers pressed_layers() {
  PressedLayers p;
  for (int layer = 0; layer < 2; ++layer)
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 8; ++j) {
        const double k = 20 * j + i + 300 * layer;
        const Vec3 axis = Vec3(0.05 * std::sin(2.1 * k), 0.05 * std::cos(0.7 * k), 1.0).normalized();
        p.floes.push_back(static_cast<std::uint32_t>(p.floes.size()),
                          Vec3(0.5 + 0.985 * (i + 0.5 * layer), 0.985 * (j + 0.5 * layer), 0.16 * layer),
                          Quat::FromTwoVectors(Vec3::UnitZ(), axis), Vec3::Zero(), Vec3::Zero(), false);
        p.v.emplace_back(0.05 * std::sin(k), 0.05 * std::cos(1.3 * k), 0.02 * std::sin(0.4 * k));
        p.w.emplace_back(0.3 * std::cos(k), 0.2 * std::sin(k), 0.5);
      }
  return p;
}
ContactLaw pressed_layers_law() {
  ContactLaw law;
  law.stiffness_n = 167e3;
  law.stiffness_t = 100e3;
  law.friction = 0.35;
  law.damping_ratio = 0.4;
  return law;
}

TEST(ContactBlocks, FindingAndEvaluatingInOnePassGivesTheTwoPassesBits) {
  // The stepping code finds each block's contacts and evaluates them in one pass of the
  // threads; the stage's two calls, one after the other, must give the same forces, torques,
  // energies and history, on one thread and on several. Tilted, spinning disks in two layers
  // that press on each other, a barrier through the first column, two steps (the second reads
  // the first's history)
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  const ContactLaw law = pressed_layers_law();
  const MassModel mass{shape.mass, shape.mass, shape.inertia};
  const PressedLayers layers = pressed_layers();
  const FloeArrays& f = layers.floes;
  const std::vector<Vec3>& v = layers.v;
  const std::vector<Vec3>& w = layers.w;
  const double face_cos = std::cos(8.0 * std::acos(-1.0) / 180.0);
  for (int threads : {1, 2, 3}) {
    if (!ScopedThreads::runs(threads)) continue;
    const ScopedThreads use(threads);
    ContactStage two(law, shape, mass, 7.88, 0.9, face_cos), one(law, shape, mass, 7.88, 0.9, face_cos);
    FloeArrays a = f, b = f;
    for (int step = 0; step < 2; ++step) {
      for (FloeArrays* x : {&a, &b})
        for (std::size_t i = 0; i < f.size(); ++i) {
          x->force[i].setZero();
          x->torque[i].setZero();
        }
      two.find_contacts(a);
      two.evaluate_forces(a, v, w, 1e-3);
      two.sum_forces(a);
      one.find_and_evaluate(b, v, w, 1e-3);
      one.sum_forces(b);
      ASSERT_GT(two.stats().contacts, 200u);
      for (std::size_t i = 0; i < f.size(); ++i) {
        ASSERT_EQ(a.force[i], b.force[i]) << "floe " << i << ", step " << step << ", " << threads << " threads";
        ASSERT_EQ(a.torque[i], b.torque[i]) << "floe " << i << ", step " << step << ", " << threads << " threads";
      }
      EXPECT_EQ(two.stats().contacts, one.stats().contacts);
      EXPECT_EQ(two.stats().elastic_energy, one.stats().elastic_energy);
      EXPECT_EQ(two.stats().friction_loss, one.stats().friction_loss);
      EXPECT_EQ(two.stats().barrier_force, one.stats().barrier_force);
      ASSERT_EQ(two.history().size(), one.history().size());
      for (std::size_t k = 0; k < two.history().size(); ++k)
        EXPECT_EQ(two.history()[k].tangential, one.history()[k].tangential) << "record " << k;
    }
    EXPECT_GT(two.stats().barrier_force, 0.0);
  }
}

TEST(ContactBlocks, EachThreadSumsItsOwnFloesToTheOneThreadBits) {
  // The sum runs on the threads: each sums the floes of its own block, from the earlier
  // blocks' contacts that reach them and then its own, and the totals are summed in contact
  // order after. On 2, 3 and 7 threads, every force, torque, total, maximum, record, covered
  // floe and damping loss must be those of one thread, over two steps (the second reads the
  // first's history), with the floes' forces replaced or added to
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  const MassModel mass{shape.mass, shape.mass, shape.inertia};
  const PressedLayers layers = pressed_layers();
  const double face_cos = std::cos(8.0 * std::acos(-1.0) / 180.0);
  struct Sums {
    FloeArrays floes;
    std::vector<ContactStepStats> stats;
    std::vector<std::vector<ContactRecord>> history;
    std::vector<std::vector<std::uint8_t>> covered;
    std::vector<ContactStage::DampingLoss> damping;
  };
  auto run = [&](int threads) {
    const ScopedThreads use(threads);
    ContactStage stage(pressed_layers_law(), shape, mass, 7.88, 0.9, face_cos);
    Sums out{layers.floes, {}, {}, {}, {}};
    out.floes.velocity = layers.v;
    out.floes.angular_velocity = layers.w;
    for (std::size_t i = 0; i < out.floes.size(); ++i) out.floes.force[i] = Vec3(1.0, 2.0, 3.0);
    for (int step = 0; step < 2; ++step) {
      stage.find_and_evaluate(out.floes, layers.v, layers.w, 1e-3);
      stage.sum_forces(out.floes, step == 1);
      out.stats.push_back(stage.stats());
      out.history.push_back(stage.history());
      out.covered.push_back(stage.covered());
      out.damping.push_back(stage.damping_loss(out.floes, 1e-3));
    }
    return out;
  };
  const Sums one = run(1);
  // the upper layer lies on the lower: covered, and no lower floe is
  std::size_t covered = 0;
  for (std::size_t i = 0; i < one.covered[1].size(); ++i) {
    if (one.covered[1][i]) ++covered;
    EXPECT_EQ(one.covered[1][i] != 0, i >= 160) << "floe " << i;
  }
  EXPECT_GT(covered, 100u);
  ASSERT_GT(one.stats[1].contacts, 2 * parallel_min_floes);
  ASSERT_GT(one.stats[1].barrier_force, 0.0);
  ASSERT_GT(one.damping[1].now, 0.0);
  if (!ScopedThreads::runs(2)) GTEST_SKIP() << "built without OpenMP: one thread only";
  for (int threads : {2, 3, 7}) {
    const Sums other = run(threads);
    for (std::size_t i = 0; i < one.floes.size(); ++i) {
      ASSERT_EQ(other.floes.force[i], one.floes.force[i]) << "floe " << i << ", " << threads << " threads";
      ASSERT_EQ(other.floes.torque[i], one.floes.torque[i]) << "floe " << i << ", " << threads << " threads";
    }
    for (int step = 0; step < 2; ++step) {
      // every total, count and maximum, and what it names
      auto totals = [](const ContactStepStats& t, const ContactStage::DampingLoss& d) {
        return std::tuple(t.contacts, t.barrier_force, t.elastic_energy, t.friction_loss, t.abs_power,
                          t.interpenetrations, t.cut_a, t.cut_b, t.barrier_overruns, t.barrier_overrun_depth,
                          t.overrun_floe, t.max_overlap, t.worst_a, t.worst_b, d.now, d.later);
      };
      const std::string where = std::to_string(threads) + " threads, step " + std::to_string(step);
      EXPECT_EQ(totals(other.stats[step], other.damping[step]), totals(one.stats[step], one.damping[step])) << where;
      EXPECT_EQ(other.covered[step], one.covered[step]) << where;
      ASSERT_EQ(other.history[step].size(), one.history[step].size()) << where;
      for (std::size_t k = 0; k < one.history[step].size(); ++k) {
        const ContactRecord& a = other.history[step][k];
        const ContactRecord& b = one.history[step][k];
        EXPECT_TRUE(a.key_a == b.key_a && a.key_b == b.key_b && a.touching == b.touching &&
                    a.tangential == b.tangential && a.twist == b.twist)
            << "record " << k << ", " << where;
      }
    }
  }
}

TEST(ContactBlocks, SameBitsForAnyThreadCount) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP: one thread only";
#else
  auto pile = [] {
    Scene s = contact_scene(0.25, 0.35, 1.0);
    const double spacing = 0.985;  // 1.5 cm rim overlaps
    for (int layer = 0; layer < 2; ++layer)
      for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 12; ++j) {
          const double k = 16 * j + i + 200 * layer;
          const Vec3d p{5.0 + spacing * (i + 0.5 * layer), 2.0 + spacing * (j + 0.5 * layer), 0.16 * layer};
          const Vec3d v{0.05 * std::sin(k), 0.05 * std::cos(1.3 * k), 0.0};
          const Vec3d n{0.03 * std::sin(2.1 * k), 0.03 * std::cos(0.7 * k), 1.0};
          s.floes.place.push_back(floe_at(p, v, n));
        }
    return s;
  };
  struct Result {
    std::vector<Vec3> x, v, w;
    std::vector<Quat> q;
    double dissipated = 0.0, elastic = 0.0;
    std::size_t contacts = 0;
  };
  // threads_at(k): the thread count for step k (an automatic run changes it between steps)
  auto run_with = [&](const std::function<int(int)>& threads_at) {
    omp_set_num_threads(threads_at(0));
    World w(pile());
    Result r;
    for (int k = 0; k < 150; ++k) {
      omp_set_num_threads(threads_at(k));
      w.step();
      r.contacts = std::max(r.contacts, w.contact_stats()->contacts);
    }
    r.x = w.floes().position;
    r.v = w.floes().velocity;
    r.w = w.floes().angular_velocity;
    r.q = w.floes().orientation;
    r.dissipated = w.ledger().dissipated_normal;
    r.elastic = w.contact_stats()->elastic_energy;
    return r;
  };
  auto run = [&](int threads) { return run_with([threads](int) { return threads; }); };
  const int before = omp_get_max_threads();
  const Result one = run(1);
  omp_set_num_threads(before);
  // more contacts than the size from which the contacts are split into blocks
  ASSERT_GT(one.contacts, 2 * parallel_min_floes);
  ASSERT_GT(one.dissipated, 0.0);
  // 0: the count changed every 10 steps, 1, 2, 3, 7, 2, ...
  for (int threads : {2, 3, 4, 7, 0}) {
    const Result other =
        threads > 0 ? run(threads) : run_with([](int k) { return std::array<int, 4>{1, 2, 3, 7}[(k / 10) % 4]; });
    omp_set_num_threads(before);
    ASSERT_EQ(other.x.size(), one.x.size());
    for (std::size_t i = 0; i < one.x.size(); ++i) {
      ASSERT_EQ(other.x[i], one.x[i]) << "floe " << i << " on " << threads << " threads";
      ASSERT_EQ(other.v[i], one.v[i]) << "floe " << i << " on " << threads << " threads";
      ASSERT_EQ(other.w[i], one.w[i]) << "floe " << i << " on " << threads << " threads";
      ASSERT_EQ(other.q[i].coeffs(), one.q[i].coeffs()) << "floe " << i << " on " << threads << " threads";
    }
    EXPECT_EQ(other.dissipated, one.dissipated) << threads << " threads";
    EXPECT_EQ(other.elastic, one.elastic) << threads << " threads";
    EXPECT_EQ(other.contacts, one.contacts) << threads << " threads";
  }
#endif
}

}  // namespace
}  // namespace pancake
