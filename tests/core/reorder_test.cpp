// Putting the floes in space order (World::reorder_floes, FloeArrays::reorder,
// ContactStage::floes_reordered): every array follows the permutation, the keys are numbered
// anew, the contact history follows the floes to their new keys (a pair whose floes swap places
// turned about), and the physics goes on as if nothing had moved but the order of the sums.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/contacts.hpp"
#include "core/face_contact.hpp"
#include "core/world.hpp"
#include "io/snapshots.hpp"
#include "scene/scene_file.hpp"
#include "test_support.hpp"

namespace pancake {
namespace {

FloeArrays three_floes() {
  FloeArrays f;
  for (std::uint32_t i = 0; i < 3; ++i) {
    const double x = 10.0 - 2.0 * i;
    f.push_back(100 + i, Vec3(x, 1.0, 0.0), Quat(Eigen::AngleAxisd(0.1 * i, Vec3::UnitX())), Vec3(i, 0, 0),
                Vec3(0, 0, i), i == 2);
    f.force.back() = Vec3(0, 0, 10.0 + i);
    f.torque.back() = Vec3(0, 1.0 + i, 0);
  }
  return f;
}

TEST(FloeArrays, ReorderMovesEveryArrayAndNumbersTheKeysAnew) {
  FloeArrays f = three_floes();
  EXPECT_EQ(f.key, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(f.next_key, 3u);
  const FloeArrays before = f;
  const std::vector<std::uint32_t> order = {2, 0, 1};  // slot k takes the floe of slot order[k]
  std::vector<std::uint8_t> scratch;
  f.reorder(order, scratch);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t i = order[k];
    EXPECT_EQ(f.id[k], before.id[i]);
    EXPECT_EQ(f.position[k], before.position[i]);
    EXPECT_EQ(f.orientation[k].coeffs(), before.orientation[i].coeffs());
    EXPECT_EQ(f.velocity[k], before.velocity[i]);
    EXPECT_EQ(f.angular_velocity[k], before.angular_velocity[i]);
    EXPECT_EQ(f.force[k], before.force[i]);
    EXPECT_EQ(f.torque[k], before.torque[i]);
    EXPECT_EQ(f.fixed[k], before.fixed[i]);
    EXPECT_EQ(f.key[k], k);
  }
  EXPECT_EQ(f.next_key, 3u);
  // a new floe gets a key above them; an erased one takes its key with it
  f.push_back(7, Vec3::Zero(), Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
  EXPECT_EQ(f.key.back(), 3u);
  f.erase_flagged({0, 1, 0, 0});
  EXPECT_EQ(f.key, (std::vector<std::uint32_t>{0, 2, 3}));
  // the outputs list the floes by id, whatever their slots
  EXPECT_EQ(slots_by_id(f), (std::vector<std::uint32_t>{2, 1, 0}));
  const std::string csv = snapshot_csv(f);
  EXPECT_LT(csv.find("\n7,"), csv.find("\n101,"));
  EXPECT_LT(csv.find("\n101,"), csv.find("\n102,"));
}

ContactRecord record(std::uint32_t a, std::uint32_t b, std::uint64_t touching, const Vec3& tangential, double twist,
                     const Eigen::Vector3f& closest = Eigen::Vector3f::Zero()) {
  return {a, b, touching, tangential, twist, closest};
}

TEST(ContactStage, ReorderedFloesTakeTheirRecordsAlong) {
  // floes of keys 3, 5, 8, 9 in slots 0..3, moved to slots 2, 0, 3, 1 (new keys = new slots);
  // the floe of key 4 has left
  ContactStage stage(ContactLaw{}, make_floe_shape(1.0, 0.167, 900.0), MassModel{}, 4.0, std::nullopt, std::cos(0.1));
  const std::uint64_t a_point = std::uint64_t{1} << 2, b_point = std::uint64_t{1} << (face_bit_b + 5),
                      single = std::uint64_t{1} << single_point_bit;
  stage.set_history({record(3, 5, a_point | single, Vec3(1, 2, 3), 0.5, Eigen::Vector3f(0.6f, 0.0f, -0.8f)),  // 2, 0: turns about
                     record(3, 9, b_point, Vec3(4, 5, 6), -0.25),          // 2, 1: turns about
                     record(4, 8, a_point, Vec3(7, 8, 9), 1.0),            // gone
                     record(5, barrier_key, single, Vec3(0, 0, 1), 0.0),  // 0, barrier
                     record(8, 9, a_point | b_point, Vec3(1, 1, 1), 2.0)}); // 3, 1: turns about
  const std::vector<std::uint32_t> old_keys = {3, 5, 8, 9};
  const std::vector<std::uint32_t> order = {1, 3, 0, 2};  // new slot k: old slot order[k]
  stage.floes_reordered(old_keys, order);
  const std::vector<ContactRecord>& h = stage.history();
  ASSERT_EQ(h.size(), 4u);
  // in key order
  for (std::size_t k = 1; k < h.size(); ++k) EXPECT_TRUE(record_less(h[k - 1], h[k]));
  const std::uint64_t a_as_b = std::uint64_t{1} << (face_bit_b + 2), b_as_a = std::uint64_t{1} << 5;
  EXPECT_EQ(h[0].key_a, 0u);  // 5 and 3, turned about
  EXPECT_EQ(h[0].key_b, 2u);
  EXPECT_EQ(h[0].tangential, Vec3(-1, -2, -3));  // the spring's force on the new b
  EXPECT_EQ(h[0].twist, 0.5);                     // on b about the normal from a to b: the same
  EXPECT_EQ(h[0].touching, a_as_b | single);      // a's face point is now b's
  EXPECT_EQ(h[0].closest, Eigen::Vector3f(-0.6f, 0.0f, 0.8f));  // from the new a toward the new b
  EXPECT_EQ(h[1].key_a, 0u);  // key 5's floe and the barrier
  EXPECT_EQ(h[1].key_b, barrier_key);
  EXPECT_EQ(h[1].tangential, Vec3(0, 0, 1));
  EXPECT_EQ(h[2].key_a, 1u);                      // 9 and 3
  EXPECT_EQ(h[2].key_b, 2u);
  EXPECT_EQ(h[2].tangential, Vec3(-4, -5, -6));
  EXPECT_EQ(h[2].touching, b_as_a);
  EXPECT_EQ(h[3].key_a, 1u);  // 9 and 8
  EXPECT_EQ(h[3].key_b, 3u);
  EXPECT_EQ(h[3].touching, a_as_b | b_as_a);
  EXPECT_EQ(h[3].twist, 2.0);
}

double largest_difference(const FloeArrays& a, const FloeArrays& b, bool velocities) {
  std::map<std::uint32_t, std::size_t> slot_of;
  for (std::size_t i = 0; i < b.size(); ++i) slot_of[b.id[i]] = i;
  double most = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t j = slot_of.at(a.id[i]);
    most = std::max(most, velocities ? (a.velocity[i] - b.velocity[j]).norm() : (a.position[i] - b.position[j]).norm());
  }
  return most;
}

TEST(World, ReorderingTheFloesChangesNoPhysics) {
  // the pile's eight floes, thrown together: at step 400 they press on each other and on the
  // barrier, with tangential springs loaded. One world puts its floes in space order there
  // (its pairs turn about), the other does not; 300 steps on, every floe is where the
  // other world has it to round-off (7e-15 m and 6e-14 m/s apart, measured), moving as fast. A
  // spring lost or turned the wrong way in the reorder would push them far apart: dropping the
  // history there moves the floes by 7e-3 m, and keeping the records without turning them
  // about by 4e-3 m (both measured)
  // (placed in the file's order reversed, so that space order turns every pair about)
  Scene scene = load_scene(testing::test_scene("pile.toml"), {});
  std::reverse(scene.floes.place.begin(), scene.floes.place.end());
  World a(scene), b(scene);
  for (int i = 0; i < 400; ++i) {
    a.step();
    b.step();
  }
  const std::vector<ContactRecord> springs = a.save().contact_history;
  ASSERT_GE(springs.size(), 4u);
  ASSERT_GT(std::count_if(springs.begin(), springs.end(), [](const ContactRecord& r) { return r.tangential.norm() > 0.0; }), 2);
  const std::vector<std::uint32_t> ids_before = a.floes().id;
  a.reorder_floes();
  ASSERT_NE(a.floes().id, ids_before) << "the reorder left the floes as they were";
  EXPECT_EQ(a.save().contact_history.size(), springs.size());
  for (int i = 0; i < 300; ++i) {
    a.step();
    b.step();
  }
  EXPECT_LT(largest_difference(a.floes(), b.floes(), false), 1e-10);
  EXPECT_LT(largest_difference(a.floes(), b.floes(), true), 1e-8);
  const EnergyLedger la = a.ledger(), lb = b.ledger();
  EXPECT_NEAR(la.dissipated_friction, lb.dissipated_friction, 1e-9 * std::abs(lb.dissipated_friction) + 1e-12);
  EXPECT_NEAR(la.elastic, lb.elastic, 1e-9 * std::abs(lb.elastic) + 1e-12);
}

}  // namespace
}  // namespace pancake
