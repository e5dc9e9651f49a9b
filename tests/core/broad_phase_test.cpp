// Broad phase: every pair within reach found once, with the nearest periodic image, across
// the seam too; and floes straddling the seam collide as if the domain had no seam.
#include "core/broad_phase.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "scene_builders.hpp"

namespace pancake {
namespace {

TEST(BroadPhase, MatchesAllPairsWithPeriodicImages) {
  // grids of two and three rows (every row next to the seam) and of eight (runs of three
  // rows away from it); floes in one layer, and 12 m deep as in a pile's keel, where the grid
  // cuts its columns into layers (13 on the narrowest domain, 5 on the widest)
  for (const double depth : {0.3, 6.0})
  for (const double width : {2.0, 3.0, 8.75}) {
    SCOPED_TRACE("depth " + std::to_string(2.0 * depth) + " m");
    const double reach = 1.0;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> ux(0.0, 30.0), uy(0.0, width), uz(-depth, depth);
    std::vector<Vec3> p(600);
    for (auto& x : p) x = Vec3(ux(rng), uy(rng), uz(rng));
    BroadPhase bp(reach, width);
    std::vector<CandidatePair> pairs;
    bp.find_pairs(p, pairs);

    // brute force over all pairs with the minimum image in y
    std::size_t expected = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        Vec3 d = p[j] - p[i];
        d.y() -= width * std::round(d.y() / width);
        if (d.squaredNorm() < reach * reach) ++expected;
      }
    EXPECT_EQ(pairs.size(), expected) << "width " << width;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const CandidatePair& c = pairs[k];
      EXPECT_LT(c.a, c.b);
      if (k > 0) {
        EXPECT_TRUE(pairs[k - 1].a < c.a || (pairs[k - 1].a == c.a && pairs[k - 1].b < c.b));
      }
      const Vec3 d = p[c.b] + Vec3(0, c.shift_y, 0) - p[c.a];
      EXPECT_LT(d.norm(), reach) << "width " << width;
    }
  }
}

TEST(BroadPhase, FindsPairsAcrossTheSeam) {
  BroadPhase bp(1.0, 8.75);
  std::vector<CandidatePair> pairs;
  bp.find_pairs({Vec3(5.0, 0.1, 0.0), Vec3(5.2, 8.7, 0.0)}, pairs);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_DOUBLE_EQ(pairs[0].shift_y, -8.75);
}

TEST(BroadPhase, FloesStraddlingTheSeamCollideAsWithoutIt) {
  // two floes meeting head on across y = 0 bounce with the scene's restitution, exactly as
  // the same pair in the middle of the domain
  auto rebound = [](double y0) {
    Scene s = testing::contact_scene(0.5, 0.35, 0.3);
    s.domain.width = 8.75;
    auto wrap = [&](double y) { return y < 0 ? y + 8.75 : y; };
    s.floes.place = {testing::floe_at({10, wrap(y0 - 0.505), 0}, {0, 1, 0}),
                     testing::floe_at({10, wrap(y0 + 0.505), 0}, {0, -1, 0})};
    World w(s);
    testing::run_until(w, 0.3);
    return std::array<double, 2>{w.floes().velocity[0].y(), w.floes().velocity[1].y()};
  };
  const auto across = rebound(0.0), inside = rebound(4.0);
  EXPECT_NEAR(across[0], -0.5, 0.005);
  EXPECT_NEAR(across[1], 0.5, 0.005);
  // the same up to the round-off of coordinates near 0 instead of near 4 m
  EXPECT_NEAR(across[0], inside[0], 1e-12);
  EXPECT_NEAR(across[1], inside[1], 1e-12);
}

TEST(BroadPhase, ImageTurnsIsStdRoundToTheBit) {
  // the sign of a zero included: the shift it makes is added to positions
  auto same_bits = [](double x) {
    const double a = image_turns(x), b = std::round(x);
    return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
  };
  const double edge = std::nextafter(0.5, 0.0);
  for (double x : {0.0, -0.0, 0.3, -0.3, edge, -edge, 0.5, -0.5, 0.7, -0.7, 1.0, -1.0, 1.5, -1.5, 2.5, -2.5,
                   1e-300, -1e-300, 1e300, -1e300, std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()})
    EXPECT_TRUE(same_bits(x)) << x;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 100000; ++i) {
    const double x = u(rng);
    ASSERT_TRUE(same_bits(x)) << x;
  }
}

TEST(BroadPhase, ImageShiftIsTheDivisionsShiftToTheBit) {
  // the shortcut for pairs less than a quarter of the width apart in y, against the shift
  // from the division, sign of zero included; near the quarter, the seam, and past it
  auto same_bits = [](double dy, double width) {
    const double a = image_shift(dy, width), b = -width * image_turns(dy / width);
    return std::memcmp(&a, &b, sizeof a) == 0;
  };
  for (double width : {2.0, 8.75, 9.553352243015588, 100.0}) {
    const double q = 0.25 * width;
    for (double dy : {0.0, -0.0, 1e-300, -1e-300, q, -q, std::nextafter(q, 0.0), -std::nextafter(q, 0.0),
                      std::nextafter(q, width), 0.5 * width, -0.5 * width, 0.7 * width, -0.7 * width, 1.5 * width})
      EXPECT_TRUE(same_bits(dy, width)) << dy << " of " << width;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.6 * width, 1.6 * width);
    for (int i = 0; i < 100000; ++i) {
      const double dy = u(rng);
      ASSERT_TRUE(same_bits(dy, width)) << dy << " of " << width;
    }
  }
}

}  // namespace
}  // namespace pancake
