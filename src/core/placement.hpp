// Initial placement of the random layer (floes.concentration): uniformly random,
// non-overlapping, one layer, seeded.
#pragma once

#include <vector>

#include "core/floe_shape.hpp"
#include "core/scene.hpp"
#include "core/vec.hpp"

namespace pancake {

// centres of a random layer filling the domain to floes.concentration, avoiding the floes
// already placed; deterministic in run.seed. With [water] the floes float at their
// equilibrium height under the wave's surface at t = 0, else their centres are at z = 0.
// Random sequential addition on a grid: 50% (near the 54.7% jamming limit) in the paper's
// 600 m x 8.75 m domain takes a few hundredths of a second. Returned in order of x (then y),
// so that the ids the world gives them in this order follow the domain.
std::vector<Vec3> random_layer(const Scene& scene, const FloeShape& shape,
                               const std::vector<Vec3>& existing);

// height of a flat floe's centre above the still water line at which it floats (m, < 0)
double equilibrium_height(const FloeShape& shape, double water_density);

// a small, fast, fully specified generator (splitmix64), so that the same seed gives the same
// layer on every platform and standard library
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // uniform in [0, 1)
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  std::uint64_t state() const { return state_; }
  void set_state(std::uint64_t s) { state_ = s; }

 private:
  std::uint64_t state_;
};

}  // namespace pancake
