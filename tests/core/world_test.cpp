// The step as a whole (src/core/world.cpp): the energy ledger closes while the inflow adds
// floes and the outflow takes them away, with every effect of the paper's scene switched on.
#include "core/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/scene.hpp"
#include "scene_builders.hpp"

namespace pancake {
namespace {

// The paper's floe, contact, water, waves (H = 3.5 m), drag and added mass in a 30 m x 8.75 m
// domain with a barrier at its end and a 10 m inflow zone: floes near x = 0 follow the waves'
// orbits (radius H/2 = 1.75 m) across x = 0 and leave, the inflow refills the zone, and the
// layer drifts into the barrier.
Scene paper_inflow_scene(double duration) {
  Scene s = testing::bare_scene(duration);
  s.domain.length = 30.0;
  s.domain.width = 8.75;
  s.floes.concentration = 0.5;
  s.gravity = GravityConfig{};
  s.contact = ContactConfig{};
  s.water = WaterConfig{};
  WavesConfig waves;
  waves.height = 3.5;
  waves.length = 100.0;
  s.waves = waves;
  s.drag = DragConfig{};
  s.added_mass = AddedMassConfig{};
  BarrierConfig barrier;
  barrier.position = 30.0;
  s.barrier = barrier;
  InflowConfig inflow;
  inflow.concentration = 0.5;
  inflow.zone = 10.0;
  s.inflow = inflow;
  return s;
}

// SPEC §5: the balance error relative to the energy that has flowed is under 1e-3 at the
// default step. The energy floes bring in (at rest, at their equilibrium height) and take out
// (their kinetic and potential energy as they cross x = 0) is part of the balance, so the
// bound holds over a run in which many floes come and go.
TEST(World, LedgerClosesWithFloesComingAndGoing) {
  World w(paper_inflow_scene(24.0));  // three wave periods
  const std::size_t initial = w.floes().size();
  while (w.time() < 24.0 - 0.5 * w.dt()) w.step();

  const World::Snapshot s = w.save();
  const std::size_t created = s.next_id;
  const std::size_t removed = created - w.floes().size();
  EXPECT_GT(created - initial, 10u) << "the inflow added too few floes for the test to mean much";
  EXPECT_GT(removed, 10u) << "too few floes left the domain for the test to mean much";
  const EnergyLedger& e = w.ledger();
  EXPECT_NE(e.work_boundary, 0.0);
  // the exchange with the boundary is a sizeable part of what flowed, not a rounding term
  EXPECT_GT(std::abs(e.work_boundary), 1e-3 * e.flowed);
  EXPECT_LT(std::abs(e.relative_error()), 1e-3)
      << "imbalance " << e.imbalance() << " J of " << e.flowed << " J flowed; boundary " << e.work_boundary;
}

// Spheres (diameter = thickness) in a loose layer with in-plane velocities, colliding with
// one another and a barrier, under gravity (an effect booked as potential energy): a scene
// whose steps may run on (World::step(false)). One is fixed.
Scene sphere_layer_scene() {
  Scene s = testing::bare_scene(1.0);
  s.domain.length = 6.0;
  s.domain.width = 2.0;
  s.floes.diameter = 0.167;
  s.floes.thickness = 0.167;
  s.gravity = GravityConfig{};
  s.contact = ContactConfig{};
  BarrierConfig barrier;
  barrier.position = 2.7;  // the last column of spheres (x = 2.59, radius 0.0835) meets it at once
  s.barrier = barrier;
  for (int i = 0; i < 60; ++i) {
    FloePlacement p;
    const double a = 0.71 * i;
    p.position = {0.5 + 0.19 * (i % 12), 0.1 + 0.19 * (i / 12) + 0.01 * std::sin(a), 0.0};  // gaps of 2 cm
    p.velocity = {1.5 * std::cos(a), 1.5 * std::sin(1.3 * a), 0.0};
    p.angular_velocity = {0.0, 0.0, 2.0 * std::cos(0.5 * a)};
    p.fixed = i == 17;
    s.floes.place.push_back(p);
  }
  return s;
}

void expect_same_floes(const FloeArrays& a, const FloeArrays& b, int step) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position[i], b.position[i]) << "step " << step << " floe " << i;
    EXPECT_EQ(a.orientation[i].coeffs(), b.orientation[i].coeffs()) << "step " << step << " floe " << i;
    EXPECT_EQ(a.velocity[i], b.velocity[i]) << "step " << step << " floe " << i;
    EXPECT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << "step " << step << " floe " << i;
    EXPECT_EQ(a.force[i], b.force[i]) << "step " << step << " floe " << i;
  }
}

// Steps that run on do the next step's first half kick with their second, in one pass
// (kick_twice), and the ledger takes the damping loss from the forces: at every settled step
// the state and the ledger are those of a run settled at every step, to the bit
TEST(World, StepsThatRunOnGiveTheSettledStepsBits) {
  World settled(sphere_layer_scene());
  World running(sphere_layer_scene());
  std::size_t contacts = 0;
  double barrier_peak = 0.0;
  for (int step = 1; step <= 1400; ++step) {
    settled.step();
    const bool settle = step % 7 == 0;
    running.step(settle);
    contacts += settled.contact_stats()->contacts;
    barrier_peak = std::max(barrier_peak, settled.barrier_force());
    EXPECT_EQ(running.velocities_ahead(), !settle) << "step " << step;
    if (!settle) {
      // the positions are the step's whatever the velocities are
      for (std::size_t i = 0; i < settled.floes().size(); ++i)
        ASSERT_EQ(running.floes().position[i], settled.floes().position[i]) << "step " << step;
      EXPECT_THROW(running.ledger(), std::logic_error);
      EXPECT_THROW(running.save(), std::logic_error);
      continue;
    }
    expect_same_floes(running.floes(), settled.floes(), step);
    const EnergyLedger a = running.ledger(), b = settled.ledger();
    EXPECT_EQ(a.kinetic, b.kinetic) << "step " << step;
    EXPECT_EQ(a.potential, b.potential) << "step " << step;
    EXPECT_EQ(a.elastic, b.elastic) << "step " << step;
    EXPECT_EQ(a.dissipated_normal, b.dissipated_normal) << "step " << step;
    EXPECT_EQ(a.dissipated_friction, b.dissipated_friction) << "step " << step;
    EXPECT_EQ(a.flowed, b.flowed) << "step " << step;
  }
  // the comparison means something only if the dashpots worked, against floes and the barrier
  EXPECT_GT(contacts, 1000u);
  EXPECT_GT(settled.ledger().dissipated_normal, 0.01 * settled.ledger().initial_total);
  EXPECT_GT(barrier_peak, 0.0);
}

// A floe that is not isotropic, or an effect booked by its power (buoyancy, drag), reads the
// velocities after the kick: such a world always settles
TEST(World, WorldsWhoseKicksCannotRunOnAlwaysSettle) {
  Scene paper = sphere_layer_scene();
  paper.floes.diameter = 1.0;
  paper.domain.length = 40.0;
  for (std::size_t i = 0; i < paper.floes.place.size(); ++i)
    paper.floes.place[i].position = {1.2 * static_cast<double>(i % 30) + 0.6, i < 30 ? 0.5 : 1.5, 0.0};
  paper.barrier->position = 39.0;
  Scene floating = sphere_layer_scene();
  floating.water = WaterConfig{};
  for (const Scene& s : {paper, floating}) {
    World w(s);
    w.step(false);
    EXPECT_FALSE(w.velocities_ahead());
    EXPECT_NO_THROW(w.ledger());
  }
  World spheres(sphere_layer_scene());
  spheres.step(false);
  EXPECT_TRUE(spheres.velocities_ahead());
}

// A layer of more than 1024 floes is put in space order at its first step, the random layer
// being in no such order (World::reorder_floes): then each floe's cell (across x, then y) is at
// or after the last slot's. A world restored from a save made before it reorders as the first
// one does, and the two go on to the bit: what the reorder depends on is in the save. Every
// 1000 steps the world looks again, and leaves a layer that has kept its order as it is (the
// inflow adds floes and the outflow takes them away in between: new keys, erased ones)
TEST(World, LargeLayersArePutInSpaceOrderAndResumeAcrossIt) {
  Scene scene = paper_inflow_scene(10.0);
  scene.domain.length = 200.0;
  scene.barrier->position = 200.0;
  World w(scene);
  ASSERT_GE(w.floes().size(), 1024u);
  const double cell = 2.0 * w.shape().outer_radius();
  auto in_space_order = [cell](const FloeArrays& f) {
    double x0 = f.position[0].x();
    for (const Vec3& p : f.position) x0 = std::min(x0, p.x());
    auto cell_of = [&](std::size_t i) {
      return std::make_pair(std::floor((f.position[i].x() - x0) / cell), std::floor(f.position[i].y() / cell));
    };
    for (std::size_t i = 1; i < f.size(); ++i)
      if (cell_of(i) < cell_of(i - 1)) return false;
    return true;
  };
  EXPECT_FALSE(in_space_order(w.floes()));
  World resumed(scene);
  resumed.restore(w.save());
  const std::vector<std::uint32_t> ids_before = w.floes().id;
  for (int step = 1; step <= 40; ++step) {
    w.step();
    resumed.step();
    if (step == 1) {
      EXPECT_TRUE(in_space_order(w.floes()));
      EXPECT_NE(w.floes().id, ids_before);
    }
    expect_same_floes(resumed.floes(), w.floes(), step);
  }
  EXPECT_EQ(resumed.floes().id, w.floes().id);
  EXPECT_EQ(resumed.floes().key, w.floes().key);
  EXPECT_EQ(resumed.floes().next_key, w.floes().next_key);
  const World::Snapshot a = resumed.save(), b = w.save();
  ASSERT_EQ(a.contact_history.size(), b.contact_history.size());
  for (std::size_t k = 0; k < a.contact_history.size(); ++k) {
    EXPECT_EQ(a.contact_history[k].key_a, b.contact_history[k].key_a);
    EXPECT_EQ(a.contact_history[k].key_b, b.contact_history[k].key_b);
    EXPECT_EQ(a.contact_history[k].tangential, b.contact_history[k].tangential);
  }
  EXPECT_EQ(a.ledger.dissipated_normal, b.ledger.dissipated_normal);
  // (the layer is at rest at its start: the contact history a reorder carries is checked by
  // World.ReorderingTheFloesChangesNoPhysics)
  // at step 1000 the layer has drifted with the wave, not out of its order: the floes present
  // before and after keep their slots' order
  while (w.steps() < 999) w.step();
  const std::vector<std::uint32_t> before = w.floes().id;
  w.step();
  w.step();
  std::vector<std::uint32_t> kept;
  for (std::uint32_t id : w.floes().id)
    if (std::find(before.begin(), before.end(), id) != before.end()) kept.push_back(id);
  std::vector<std::uint32_t> was;
  for (std::uint32_t id : before)
    if (std::find(kept.begin(), kept.end(), id) != kept.end()) was.push_back(id);
  EXPECT_EQ(kept, was);
}

}  // namespace
}  // namespace pancake
