// One small interface for every body effect (LAMMPS-style): built from the scene only when
// its table is present, so a scene that does not name an effect does not pay for it.
#pragma once

#include <string>
#include <vector>

#include "core/effects/waves.hpp"
#include "core/integrate.hpp"
#include "core/state.hpp"

namespace pancake {

struct EffectContext {
  double time = 0.0;  // s, at which forces are evaluated
  double dt = 0.0;    // s
  const MassModel* mass = nullptr;
  // velocities at the force evaluation (predicted from the half step), world frame
  const std::vector<Vec3>* velocity = nullptr;
  const std::vector<Vec3>* angular_velocity = nullptr;
  // per floe: 1 when another floe is pressed under it (interior of a pile: no drag)
  const std::vector<std::uint8_t>* covered = nullptr;
  // per floe: the wave at its centre's x at `time`, sampled once for buoyancy and drag (null:
  // each effect samples its own)
  const std::vector<Wave::Sample>* surface = nullptr;
};

// how the energy ledger takes an effect's energy
enum class LedgerTerm { potential, buoyancy, drag };

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  virtual LedgerTerm ledger_term() const = 0;
  // whether apply reads the velocities at the force evaluation (ctx.velocity and
  // ctx.angular_velocity, every floe's, predicted by half a kick); else they are null
  virtual bool needs_velocities() const { return false; }
  // add this effect's forces and torques to floes.force / floes.torque
  virtual void apply(const EffectContext& ctx, FloeArrays& floes) = 0;
  // potential energy (J), for LedgerTerm::potential
  virtual double potential_energy(const FloeArrays&, const MassModel&) const { return 0.0; }
  // power (W) of the forces and torques of the last apply at the floes' current velocities,
  // for the terms accounted by work
  virtual double power(const FloeArrays&) const { return 0.0; }
};

}  // namespace pancake
