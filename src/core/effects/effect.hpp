// One small interface for every body effect (LAMMPS-style): built from the scene only when
// its table is present, so a scene that does not name an effect does not pay for it.
#pragma once

#include <string>

#include "core/integrate.hpp"
#include "core/state.hpp"

namespace pancake {

struct EffectContext {
  double time = 0.0;  // s, at which forces are evaluated
  double dt = 0.0;    // s
  const MassModel* mass = nullptr;
};

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;
  // add this effect's forces and torques to floes.force / floes.torque
  virtual void apply(const EffectContext& ctx, FloeArrays& floes) = 0;
  // potential energy for a conservative effect (J); others account by work
  virtual double potential_energy(const FloeArrays&, const MassModel&) const { return 0.0; }
  // power delivered to the floes by the last apply (W), for an effect accounted by work
  virtual double power() const { return 0.0; }
};

}  // namespace pancake
