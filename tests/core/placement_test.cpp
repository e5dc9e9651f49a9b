// The random initial layer: the concentration asked for, no overlaps, seeded, and floating at
// the height where buoyancy carries the weight.
#include "core/placement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "core/broad_phase.hpp"
#include "core/effects/buoyancy.hpp"
#include "scene_builders.hpp"

namespace pancake {
namespace {

Scene paper_layer(double concentration) {
  Scene s = testing::bare_scene(1.0);
  s.domain.length = 600.0;
  s.domain.width = 8.75;
  s.floes.concentration = concentration;
  return s;
}

TEST(Placement, PaperDomainAtFiftyPercentHasTheConcentrationAndNoOverlap) {
  const Scene s = paper_layer(0.5);
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  const std::vector<Vec3> layer = random_layer(s, shape, {});
  const double r = shape.outer_radius();
  const double covered = layer.size() * std::numbers::pi * r * r / (600.0 * 8.75);
  EXPECT_NEAR(covered / 0.5, 1.0, 0.005);

  // no two floes closer than a diameter, across the seam too
  BroadPhase bp(2.0 * r, 8.75);
  std::vector<CandidatePair> pairs;
  bp.find_pairs(layer, pairs);
  EXPECT_TRUE(pairs.empty()) << pairs.size() << " overlapping pairs";
  for (const Vec3& p : layer) {
    EXPECT_GE(p.x(), r);
    EXPECT_LE(p.x(), 600.0 - r);
  }
}

TEST(Placement, SameSeedSameLayerOtherSeedOtherLayer) {
  Scene s = paper_layer(0.3);
  s.domain.length = 50.0;
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  const auto a = random_layer(s, shape, {}), b = random_layer(s, shape, {});
  s.run.seed = 2;
  const auto c = random_layer(s, shape, {});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
  EXPECT_NE(a[0], c[0]);
}

TEST(Placement, LayerFollowsTheDomainSoNeighboursAreNearInMemory) {
  const Scene s = paper_layer(0.5);
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  const std::vector<Vec3> layer = random_layer(s, shape, {});
  EXPECT_TRUE(std::is_sorted(layer.begin(), layer.end(),
                             [](const Vec3& a, const Vec3& b) { return a.x() < b.x(); }));
  // pairs within 1.5 diameters: a 1 m slice of the 8.75 m strip at 50% holds 5.6 floes, so
  // partners are about 1.5 x 5.6 = 8 slots apart, at most twice that where a slice happens to
  // be full; in the order of placement they would be thousands of slots apart
  BroadPhase bp(1.5 * 2.0 * shape.outer_radius(), 8.75);
  std::vector<CandidatePair> pairs;
  bp.find_pairs(layer, pairs);
  ASSERT_GT(pairs.size(), layer.size());
  std::uint32_t widest = 0;
  for (const CandidatePair& p : pairs) widest = std::max(widest, p.b - p.a);
  EXPECT_LE(widest, 30u) << "of " << layer.size() << " floes";
}

TEST(Placement, AvoidsExistingFloesEvenStackedManyToACell) {
  // a pile of twelve floes within one grid cell (1 m x 1.09 m here), more than a cell keeps
  // in place, and a row on the seam: the layer keeps a diameter from every one of them
  Scene s = paper_layer(0.45);
  s.domain.length = 40.0;
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  const double r = shape.outer_radius();
  std::vector<Vec3> existing;
  for (int k = 0; k < 12; ++k) existing.emplace_back(10.05 + 0.07 * k, 4.4 + 0.05 * k, 0.2 * k);
  for (int k = 0; k < 6; ++k) existing.emplace_back(20.0 + 1.1 * k, 8.7, 0.0);
  const std::vector<Vec3> layer = random_layer(s, shape, existing);
  ASSERT_GT(layer.size(), 0u);
  std::vector<Vec3> all = existing;
  all.insert(all.end(), layer.begin(), layer.end());
  for (Vec3& p : all) p.z() = 0.0;  // the distance in the plane: the stack stays stacked
  BroadPhase bp(2.0 * r, 8.75);
  std::vector<CandidatePair> pairs;
  bp.find_pairs(all, pairs);
  const auto given = static_cast<std::uint32_t>(existing.size());
  std::size_t with_new = 0;
  for (const CandidatePair& p : pairs) with_new += p.b >= given;
  EXPECT_EQ(with_new, 0u) << "new floes within a diameter of another floe";
}

TEST(Placement, FloatsWhereBuoyancyCarriesTheWeight) {
  Scene s = paper_layer(0.2);
  s.domain.length = 30.0;
  s.water = WaterConfig{};
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  const auto layer = random_layer(s, shape, {});
  ASSERT_FALSE(layer.empty());
  const ExactBuoyancy exact(shape);
  const double displaced = exact.below_plane(layer[0].z(), 0.0).volume;
  EXPECT_NEAR(displaced * 1010.0 / shape.mass, 1.0, 1e-12);
}

}  // namespace
}  // namespace pancake
