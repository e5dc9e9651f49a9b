// Run-time detection of numerical failure (CONTRACT.md exit 3): a state that is no longer
// finite, core disks that cut each other or the barrier (a floe passing through), and energy
// appearing from nowhere. Checked after every step; cheap next to the step itself.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pancake {

class World;

struct NumericalProblem {
  std::string what;                  // e.g. "core disks cut each other"
  std::vector<std::uint32_t> floes;  // ids involved (empty: the whole system)
  bool barrier = false;              // the barrier is involved
  std::uint64_t step = 0;
  double time = 0.0;                 // s
  std::string describe() const;      // one sentence naming the step, time and floes
};

// the first problem of the world's current state, if any. The energy balance is judged only
// when check_energy is set: within a step that opens a contact it swings by an O(dt) amount
// that the next steps take back, so the run judges it where it records it (each row of
// series.csv), while the state and the cores are checked every step.
std::optional<NumericalProblem> check_health(const World& world, bool check_energy);

// energy below which the relative balance error is not judged: one floe lifted by its own
// thickness (J); before that much has flowed, round-off dominates the ratio
double energy_check_floor(const World& world);

}  // namespace pancake
