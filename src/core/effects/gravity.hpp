// Gravity: -m g along z on the true mass (added mass does not weigh).
#pragma once

#include "core/effects/effect.hpp"

namespace pancake {

class Gravity final : public Effect {
 public:
  explicit Gravity(double g) : g_(g) {}
  std::string name() const override { return "gravity"; }
  LedgerTerm ledger_term() const override { return LedgerTerm::potential; }
  void apply(const EffectContext& ctx, FloeArrays& floes) override;
  double potential_energy(const FloeArrays& floes, const MassModel& mass) const override;
  double g() const { return g_; }

 private:
  double g_;  // m/s^2
};

}  // namespace pancake
