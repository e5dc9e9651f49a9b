// Neighbour list: at every step it returns exactly the grid's pairs (same order, same image
// shifts) while floes wander, cross the seam, leave and arrive, jump, or turn non-finite; and
// it reuses the list between rebuilds (otherwise it would cost more than the grid).
#include "core/neighbour_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "test_support.hpp"

namespace pancake {
namespace {

constexpr double reach = 1.0, width = 8.75, skin = 0.1;

void expect_same_pairs(const std::vector<CandidatePair>& got, const std::vector<CandidatePair>& want,
                       int step) {
  ASSERT_EQ(got.size(), want.size()) << "step " << step;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].a, want[k].a) << "step " << step << " pair " << k;
    EXPECT_EQ(got[k].b, want[k].b) << "step " << step << " pair " << k;
    // bit for bit: the list must not change a step's result
    EXPECT_EQ(got[k].shift_y, want[k].shift_y) << "step " << step << " pair " << k;
  }
}

// 500 floes at random over 25 m x the width, ids 0..499
struct RandomLayer {
  std::vector<Vec3> p = std::vector<Vec3>(500);
  std::vector<std::uint32_t> ids = std::vector<std::uint32_t>(500);
  explicit RandomLayer(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> ux(0.0, 25.0), uy(0.0, width), uz(-0.2, 0.2);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p[i] = Vec3(ux(rng), uy(rng), uz(rng));
      ids[i] = static_cast<std::uint32_t>(i);
    }
  }
};

TEST(NeighbourList, ReturnsTheGridsPairsAtEveryStepOfARandomWalk) {
  std::mt19937_64 rng(11);
  RandomLayer layer(rng);
  std::vector<Vec3>& p = layer.p;
  std::vector<std::uint32_t>& ids = layer.ids;
  std::uniform_real_distribution<double> step(-0.004, 0.004);
  NeighbourList list(reach, width, skin);
  BroadPhase grid(reach, width);
  std::vector<CandidatePair> got, want;
  std::uint32_t next_id = static_cast<std::uint32_t>(p.size());
  const int steps = 600;
  for (int s = 0; s < steps; ++s) {
    for (auto& x : p) {
      x += Vec3(step(rng), step(rng), 0.1 * step(rng));
      x.y() = wrap_periodic(x.y(), width);  // across the seam, as the world wraps them
    }
    if (s % 97 == 50) {
      // one floe leaves (the last slot takes its place) and a new one arrives near by
      const std::size_t gone = static_cast<std::size_t>(s) % p.size();
      p[gone] = p.back();
      ids[gone] = ids.back();
      p.back() = p[gone] + Vec3(0.02, 0.0, 0.0);
      ids.back() = next_id++;
    }
    if (s % 131 == 70) {
      // two floes swap slots: the same positions under other ids
      std::swap(p[3], p[4]);
      std::swap(ids[3], ids[4]);
    }
    list.find_pairs(p, ids, got);
    grid.find_pairs(p, want);
    expect_same_pairs(got, want, s);
    // the same pairs, floe range by floe range, as the contact blocks ask for them: joined,
    // the whole list again, each pair at the same place in the list
    const auto n = static_cast<std::uint32_t>(p.size());
    const std::uint32_t cuts[] = {0, static_cast<std::uint32_t>(s) % n, std::min(n, static_cast<std::uint32_t>(s) % n + 37), n};
    std::vector<CandidatePair> joined, part;
    for (int r = 0; r < 3; ++r) {
      list.pairs_of_floes(p, cuts[r], cuts[r + 1], part);
      for (const CandidatePair& c : part) EXPECT_TRUE(c.a >= cuts[r] && c.a < cuts[r + 1]) << "step " << s;
      joined.insert(joined.end(), part.begin(), part.end());
    }
    expect_same_pairs(joined, got, s);
    for (std::size_t k = 0; k < joined.size() && k < got.size(); ++k)
      EXPECT_EQ(joined[k].listed, got[k].listed) << "step " << s << " pair " << k;
  }
  // each floe wanders ~0.0023 m a step per axis: the farthest of 500 needs tens of steps to
  // cover half the skin (0.05 m), so most steps reuse the list
  EXPECT_LT(list.rebuilds(), static_cast<std::uint64_t>(steps / 4));
  EXPECT_GT(list.rebuilds(), 1u);
}

TEST(NeighbourList, EachPairKnowsItsPlaceInTheListBeforeARebuildOfTheSameFloes) {
  // The random layer drifts apart and across the seam: at each rebuild, a pair the old list
  // held with the same image shift names its old place, every other pair not_listed; a
  // rebuild after a floe left and another took its slot names none
  std::mt19937_64 rng(5);
  RandomLayer layer(rng);
  std::vector<Vec3>& p = layer.p;
  std::uniform_real_distribution<double> step(-0.01, 0.01);
  NeighbourList list(reach, width, skin);
  std::vector<CandidatePair> got, before;
  list.find_pairs(p, layer.ids, got);
  int rebuilds = 0, kept = 0, new_pairs = 0;
  for (int s = 0; s < 300; ++s) {
    before.clear();
    for (std::size_t k = 0; k < list.listed_count(); ++k) before.push_back(list.pair(k));
    const std::uint64_t r = list.rebuilds();
    for (std::size_t i = 0; i < p.size(); ++i) {
      p[i] += Vec3(step(rng) + 0.002 * std::sin(0.1 * static_cast<double>(i)), step(rng), 0.0);
      p[i].y() = wrap_periodic(p[i].y(), width);
    }
    const bool leave = s == 150;
    if (leave) {
      p[7] += Vec3(0.5, 0.0, 0.0);
      layer.ids[7] = 1000;
    }
    list.find_pairs(p, layer.ids, got);
    if (list.rebuilds() == r) continue;
    ++rebuilds;
    for (std::size_t k = 0; k < list.listed_count(); ++k) {
      const CandidatePair& c = list.pair(k);
      const std::uint32_t f = list.listed_before(k);
      const auto it = std::find_if(before.begin(), before.end(), [&](const CandidatePair& o) {
        return o.a == c.a && o.b == c.b && o.shift_y == c.shift_y;
      });
      if (leave || it == before.end()) {
        EXPECT_EQ(f, not_listed) << "step " << s << " pair " << k;
        ++new_pairs;
      } else {
        EXPECT_EQ(f, static_cast<std::uint32_t>(it - before.begin())) << "step " << s << " pair " << k;
        ++kept;
      }
    }
  }
  EXPECT_GT(rebuilds, 10);
  EXPECT_GT(kept, 10 * new_pairs);  // most pairs outlive a rebuild, some are new at each
  EXPECT_GT(new_pairs, rebuilds);
}

TEST(NeighbourList, WhatIsKeptPerPairMovesToTheNewPlacesOnAnyThreadCount) {
  // 20 000 old places and a new list that drops some pairs and takes in others, in runs of up
  // to 400 (so the values shift far across the threads' stretches, both ways): moved in place
  // on 1, 2, 3 and 7 threads, every place holds what it takes from its old place (or
  // `none`), and each taken value was touched once before it moved. Eight such lists: a
  // thread that read another's stretch after the copies would read it before or after its
  // owner moved it, as the threads happen to run, so one list could miss it
  for (unsigned seed = 1; seed <= 8; ++seed) {
    std::mt19937 rng(seed);
    std::vector<std::uint32_t> from;
    std::uint32_t old = 0;
    const std::uint32_t old_count = 20000;
    while (old < old_count) {
      const int run = static_cast<int>(rng() % 400) + 1;
      switch (rng() % 3) {
        case 0:  // kept
          for (int r = 0; r < run && old < old_count; ++r) from.push_back(old++);
          break;
        case 1:  // dropped
          old += static_cast<std::uint32_t>(run);
          break;
        default:  // new
          for (int r = 0; r < run; ++r) from.push_back(not_listed);
      }
    }
    const std::size_t count = from.size();
    std::vector<double> start(std::max<std::size_t>(count, old_count));
    for (std::size_t k = 0; k < start.size(); ++k) start[k] = static_cast<double>(k) + 0.5;
    std::vector<double> expected(count);
    for (std::size_t k = 0; k < count; ++k) expected[k] = from[k] == not_listed ? -1.0 : 1000.0 * start[from[k]];
    for (int threads : {1, 2, 3, 7}) {
      if (!testing::ScopedThreads::runs(threads)) continue;
      const testing::ScopedThreads use(threads);
      std::vector<double> values = start;
      std::vector<Padded<std::vector<double>>> copies;
      move_to_new_places(
          values, count, [&](std::size_t k) { return from[k]; }, -1.0, [](std::size_t, double& v) { v *= 1000.0; },
          copies);
      values.resize(count);
      EXPECT_EQ(values, expected) << "list " << seed << ", " << threads << " threads";
    }
  }
}

TEST(NeighbourList, FloesCrossingTheSeamDoNotRebuildIt) {
  // a layer drifting steadily in +y, 1 mm a step, crossing the seam all the time: the list
  // keeps the grid's pairs and shifts at every step, and rebuilds only as often as the drift
  // covers (a little under) half the skin, not once per crossing
  std::mt19937_64 rng(17);
  RandomLayer layer(rng);
  std::vector<Vec3>& p = layer.p;
  const std::vector<std::uint32_t>& ids = layer.ids;
  NeighbourList list(reach, width, skin);
  BroadPhase grid(reach, width);
  std::vector<CandidatePair> got, want;
  const int steps = 400;
  const double drift = 0.001;
  int crossings = 0;
  for (int s = 0; s < steps; ++s) {
    for (auto& x : p) {
      x.y() += drift;
      if (x.y() >= width) ++crossings;
      x.y() = wrap_periodic(x.y(), width);
    }
    list.find_pairs(p, ids, got);
    grid.find_pairs(p, want);
    expect_same_pairs(got, want, s);
  }
  // 0.4 m of drift across 8.75 m: about 23 floes cross, at about as many steps
  EXPECT_GT(crossings, 10);
  // the first build, then one per 0.049 m of drift (0.4 / 0.049 = 8.2)
  EXPECT_LE(list.rebuilds(), static_cast<std::uint64_t>(1 + steps * drift / (0.49 * skin) + 1));
}

TEST(NeighbourList, ReportedMovesSkipTheTestAndKeepTheGridsPairs) {
  // floes in free flight, each at its own constant velocity (up to 2 mm a step per axis),
  // with each step's bound on the moves reported, as the world does from its drift: most steps
  // skip the floe-by-floe test, and every step still returns the grid's pairs. Five times, on
  // the step after a rebuild (when the reports alone would let it skip the test), one floe
  // jumps 0.3 m (more than the skin) without a report: that update tests every floe, and sees
  // it
  std::mt19937_64 rng(23);
  RandomLayer layer(rng);
  std::vector<Vec3>& p = layer.p;
  const std::vector<std::uint32_t>& ids = layer.ids;
  const double most = 0.002;  // m, per axis and step
  std::uniform_real_distribution<double> u(-most, most);
  std::vector<Vec3> velocity(p.size());
  for (Vec3& v : velocity) v = Vec3(u(rng), u(rng), u(rng));
  NeighbourList list(reach, width, skin);
  BroadPhase grid(reach, width);
  std::vector<CandidatePair> got, want;
  const int steps = 400;
  std::uint64_t last_rebuilds = 0;
  int jumps = 0, last_jump = -1000;
  for (int s = 0; s < steps; ++s) {
    const bool jump = list.rebuilds() != last_rebuilds && s - last_jump > 50 && jumps < 5;
    last_rebuilds = list.rebuilds();
    for (std::size_t i = 0; i < p.size(); ++i) {
      p[i] += velocity[i];
      p[i].y() = wrap_periodic(p[i].y(), width);
    }
    if (jump) {
      p[static_cast<std::size_t>(7 * ++jumps)].x() += 0.3;
      last_jump = s;
    } else {
      list.moved(1.75 * most);  // |move| <= sqrt(3) most
    }
    list.find_pairs(p, ids, got);
    grid.find_pairs(p, want);
    expect_same_pairs(got, want, s);
  }
  EXPECT_EQ(jumps, 5);
  // a skipped step needs the reports since the last rebuild under 0.45 skin = 0.045 m: the 12
  // steps after each rebuild (12 x 0.0035 m), of the 14 to 16 a list lasts here (its fastest
  // floe covers 0.49 skin in them)
  EXPECT_GT(list.tests_skipped(), static_cast<std::uint64_t>(steps / 2));
  EXPECT_LT(list.tests_skipped(), static_cast<std::uint64_t>(steps));
}

TEST(NeighbourList, SeesAPairThatClosesInOneLongJump) {
  // a floe that moves farther than the skin in one step (a fast one, or a checkpoint restore)
  std::vector<Vec3> p = {Vec3(5.0, 4.0, 0.0), Vec3(8.0, 4.0, 0.0)};
  const std::vector<std::uint32_t> ids = {1, 2};
  NeighbourList list(reach, width, skin);
  std::vector<CandidatePair> pairs;
  list.find_pairs(p, ids, pairs);
  EXPECT_TRUE(pairs.empty());
  p[1] = Vec3(5.9, 4.0, 0.0);
  list.find_pairs(p, ids, pairs);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].b, 1u);
}

TEST(NeighbourList, DropsANonFiniteFloeAndKeepsTheOthers) {
  std::vector<Vec3> p = {Vec3(5.0, 4.0, 0.0), Vec3(5.5, 4.0, 0.0), Vec3(5.0, 4.6, 0.0)};
  const std::vector<std::uint32_t> ids = {1, 2, 3};
  NeighbourList list(reach, width, skin);
  std::vector<CandidatePair> pairs;
  list.find_pairs(p, ids, pairs);
  EXPECT_EQ(pairs.size(), 3u);
  p[1].x() = std::numeric_limits<double>::quiet_NaN();
  list.find_pairs(p, ids, pairs);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].a, 0u);
  EXPECT_EQ(pairs[0].b, 2u);
}

TEST(NeighbourList, NarrowestDomainLeavesNoSkinAndStillMatches) {
  // width 2 reach: one nearest image needs the whole width, so no skin is left
  NeighbourList list(reach, 2.0 * reach, skin);
  EXPECT_EQ(list.skin(), 0.0);
  BroadPhase grid(reach, 2.0 * reach);
  std::vector<Vec3> p = {Vec3(1.0, 0.1, 0.0), Vec3(1.3, 1.9, 0.0), Vec3(1.6, 1.0, 0.0)};
  const std::vector<std::uint32_t> ids = {1, 2, 3};
  std::vector<CandidatePair> got, want;
  list.find_pairs(p, ids, got);
  grid.find_pairs(p, want);
  expect_same_pairs(got, want, 0);
}

}  // namespace
}  // namespace pancake
