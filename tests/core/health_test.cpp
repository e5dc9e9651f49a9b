// The health check's finiteness test: one non-finite number anywhere in the state, in any
// floe's slot (inside the packed sums' blocks of sixteen numbers or in their tails), is found
// and named; a finite state passes.
#include "core/health.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "core/world.hpp"
#include "scene_builders.hpp"

namespace pancake {
namespace {

// 37 floes in a row, free of everything (no contacts, no gravity): each step is only their
// free motion; floe `spinning` turns at 1e300 rad/s, which makes its orientation NaN in the
// first drift
Scene row_of_floes(int spinning) {
  Scene s = testing::bare_scene();
  for (int i = 0; i < 37; ++i) {
    const Vec3d w = i == spinning ? Vec3d{0.0, 0.0, 1e300} : Vec3d{0.0, 0.0, 0.1};
    s.floes.place.push_back(testing::floe_at({2.0 * i + 1.0, 5.0, 0.0}, {0.1, 0.0, 0.0}, {0, 0, 1}, false, w));
  }
  return s;
}

TEST(Health, AFiniteStatePasses) {
  World w(row_of_floes(-1));
  w.step();
  EXPECT_FALSE(check_health(w, false).has_value());
}

TEST(Health, NamesTheFloeWhoseStateIsNotFiniteWhereverItSits) {
  // slot 5: inside the first blocks of every array; 36, the last: in the tails (3 x 37 and
  // 4 x 37 numbers are not multiples of sixteen)
  for (const int slot : {0, 5, 20, 36}) {
    World w(row_of_floes(slot));
    w.step();
    const auto problem = check_health(w, false);
    ASSERT_TRUE(problem.has_value()) << "slot " << slot;
    EXPECT_EQ(problem->what, "the state is not finite (NaN or infinity)");
    ASSERT_EQ(problem->floes.size(), 1u);
    EXPECT_EQ(problem->floes[0], w.floes().id[static_cast<std::size_t>(slot)]) << "slot " << slot;
  }
}

// After the first step the check does not read again what the step's passes saw finite as
// they wrote it (World::positions_known_finite, velocities_known_finite): floe 9 flies at
// half the largest double, dt v is finite, and its x overflows after some hundred drifts.
// Stepped settled (paper floes and spheres) and running on (spheres), the check agrees with
// a look at every floe at every step, and names floe 9 from the step its x overflows
TEST(Health, AStateThatStopsBeingFiniteLaterIsFoundAtThatStep) {
  for (const bool spheres : {false, true}) {
    for (const bool settle : {true, false}) {
      if (!spheres && !settle) continue;
      Scene s = row_of_floes(-1);
      if (spheres) s.floes.diameter = s.floes.thickness;
      s.floes.place[9].velocity = {0.5 * std::numeric_limits<double>::max(), 0.0, 0.0};
      World w(s);
      int first_bad = 0;
      for (int step = 1; step <= 1000 && first_bad == 0; ++step) {
        w.step(settle);
        bool finite = true;
        for (std::size_t i = 0; i < w.floes().size(); ++i)
          finite = finite && w.floes().position[i].allFinite() && w.floes().velocity[i].allFinite();
        const auto problem = check_health(w, false);
        ASSERT_EQ(problem.has_value(), !finite) << "step " << step << " spheres " << spheres;
        if (problem) {
          first_bad = step;
          EXPECT_EQ(problem->what, "the state is not finite (NaN or infinity)");
          ASSERT_EQ(problem->floes.size(), 1u);
          EXPECT_EQ(problem->floes[0], w.floes().id[9]);
        }
      }
      EXPECT_GT(first_bad, 50) << "the overflow should come long after the first step";
      if (spheres && !settle) {
        EXPECT_TRUE(w.velocities_ahead());
      }
    }
  }
}

}  // namespace
}  // namespace pancake
