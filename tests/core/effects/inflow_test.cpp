// Inflow and outflow: the zone is refilled to its target without overlaps, at rest at the
// equilibrium height; floes crossing x < 0 leave; the energy exchanged is accounted.
#include "core/effects/inflow.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "core/broad_phase.hpp"
#include "core/scene.hpp"

namespace pancake {
namespace {

const FloeShape paper = make_floe_shape(1.0, 0.167, 900.0);
const MassModel paper_mass{paper.mass, paper.mass * 1.15, paper.inertia};

TEST(Inflow, FillsTheZoneToItsTargetWithoutOverlaps) {
  InflowConfig cfg;
  cfg.concentration = 0.5;
  cfg.zone = 10.0;
  Wave wave;
  wave.height = 3.5;
  const double h_eq = equilibrium_height(paper, 1010.0);
  Inflow inflow(cfg, 8.75, paper, wave, h_eq, 1);
  FloeArrays floes;
  std::uint32_t next_id = 0;
  const Inflow::Exchange ex = inflow.apply(floes, next_id, 0.0, paper_mass, 9.81);
  EXPECT_EQ(ex.added, floes.size());
  // within one floe's share of the zone below the target
  const double share = std::numbers::pi * 0.25 / (10.0 * 8.75);
  EXPECT_LE(inflow.zone_concentration(floes), 0.5 + 1e-12);
  EXPECT_GT(inflow.zone_concentration(floes), 0.5 - share - 1e-12);
  BroadPhase bp(1.0, 8.75);
  std::vector<CandidatePair> pairs;
  bp.find_pairs(floes.position, pairs);
  EXPECT_TRUE(pairs.empty());
  for (std::size_t i = 0; i < floes.size(); ++i) {
    EXPECT_NEAR(floes.position[i].z(), wave.elevation(floes.position[i].x(), 0.0) + h_eq, 1e-12);
    EXPECT_EQ(floes.velocity[i].norm(), 0.0);
    EXPECT_EQ(floes.id[i], i);
  }
  // the energy brought in is the new floes' potential energy (at rest)
  double pe = 0.0;
  for (const Vec3& p : floes.position) pe += paper.mass * 9.81 * p.z();
  EXPECT_NEAR(ex.energy, pe, 1e-9 * std::abs(pe));
  // a full zone takes nothing more
  EXPECT_EQ(inflow.apply(floes, next_id, 0.0, paper_mass, 9.81).added, 0u);
}

TEST(Inflow, FloesCrossingXBelowZeroLeaveTakingTheirEnergy) {
  InflowConfig cfg;
  cfg.concentration = 0.01;  // nearly nothing to add
  cfg.zone = 10.0;
  Inflow inflow(cfg, 8.75, paper, Wave{}, 0.0, 1);
  FloeArrays floes;
  floes.push_back(0, Vec3(-0.1, 1, 0), Quat::Identity(), Vec3(-1, 0, 0), Vec3::Zero(), false);
  floes.push_back(1, Vec3(5.0, 1, 0), Quat::Identity(), Vec3(0, 0, 0), Vec3::Zero(), false);
  std::uint32_t next_id = 2;
  const Inflow::Exchange ex = inflow.apply(floes, next_id, 0.0, paper_mass, 9.81);
  EXPECT_EQ(ex.removed, 1u);
  ASSERT_EQ(floes.size(), 1u);
  EXPECT_EQ(floes.id[0], 1u);
  EXPECT_NEAR(ex.energy, -0.5 * paper_mass.translational_mass, 1e-12);
}

}  // namespace
}  // namespace pancake
