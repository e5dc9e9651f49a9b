// The step as a whole (src/core/world.cpp): the energy ledger closes while the inflow adds
// floes and the outflow takes them away, with every effect of the paper's scene switched on.
#include "core/world.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scene.hpp"

namespace pancake {
namespace {

// The paper's floe, contact, water, waves (H = 3.5 m), drag and added mass in a 30 m x 8.75 m
// domain with a barrier at its end and a 10 m inflow zone: floes near x = 0 follow the waves'
// orbits (radius H/2 = 1.75 m) across x = 0 and leave, the inflow refills the zone, and the
// layer drifts into the barrier.
Scene paper_inflow_scene(double duration) {
  Scene s;
  s.path = "(test)";
  s.run.duration = duration;
  s.run.threads = 1;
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
  s.output.snapshot_interval = 0.0;
  s.output.checkpoint_interval = 0.0;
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

}  // namespace
}  // namespace pancake
