// Water drag (SPEC §3, paper eqs 3-5) on floes at least partly under water and exposed (no
// floe pressed under them): quadratic drag normal and tangential to the faces, and a
// rotational drag whose moment comes from integrating quadratic drag over the face.
#pragma once

#include <vector>

#include "core/effects/effect.hpp"
#include "core/effects/waves.hpp"
#include "core/floe_shape.hpp"
#include "core/scene.hpp"

namespace pancake {

class Drag final : public Effect {
 public:
  Drag(const DragConfig& drag, double water_density, const FloeShape& shape, const Wave& wave);
  std::string name() const override { return "drag"; }
  LedgerTerm ledger_term() const override { return LedgerTerm::drag; }
  bool needs_velocities() const override { return true; }
  void apply(const EffectContext& ctx, FloeArrays& floes) override;
  double power(const FloeArrays& floes) const override;

 private:
  DragConfig drag_;
  double density_;
  FloeShape shape_;
  Wave wave_;
  std::vector<Vec3> force_, moment_;  // of the last apply, per floe
};

}  // namespace pancake
