// Inflow and outflow at x = 0 (SPEC §6): floes that cross x < 0 leave the domain, and new
// floes, at rest at their equilibrium height and clear of the others, are added in the zone
// [0, zone] whenever its concentration falls below the target. The energy they bring in or
// take out goes to the ledger's work_boundary.
#pragma once

#include <cstdint>

#include "core/effects/waves.hpp"
#include "core/floe_shape.hpp"
#include "core/integrate.hpp"
#include "core/placement.hpp"
#include "core/scene.hpp"
#include "core/state.hpp"

namespace pancake {

class Inflow {
 public:
  Inflow(const InflowConfig& config, double width, const FloeShape& shape, const Wave& wave,
         double equilibrium_height, std::uint64_t seed);

  struct Exchange {
    std::size_t added = 0, removed = 0;
    double energy = 0.0;  // J brought in minus taken out (kinetic + potential)
  };
  // g: gravity's acceleration for the potential energy (0 without [gravity])
  Exchange apply(FloeArrays& floes, std::uint32_t& next_id, double time, const MassModel& mass, double g);

  // concentration of floe centres in the zone
  double zone_concentration(const FloeArrays& floes) const;

  std::uint64_t rng_state() const { return rng_.state(); }
  void set_rng_state(std::uint64_t s) { rng_.set_state(s); }

 private:
  InflowConfig config_;
  double width_;
  FloeShape shape_;
  Wave wave_;
  double h_eq_;
  SeededRandom rng_;
  std::vector<std::uint8_t> leaving_;
  std::vector<Vec3> near_;
};

}  // namespace pancake
