#include "core/effects/gravity.hpp"

namespace pancake {

void Gravity::apply(const EffectContext& ctx, FloeArrays& floes) {
  const double weight = ctx.mass->mass * g_;
  for (std::size_t i = 0; i < floes.size(); ++i) floes.force[i].z() -= weight;
}

double Gravity::potential_energy(const FloeArrays& floes, const MassModel& mass) const {
  double sum_z = 0.0;
  for (std::size_t i = 0; i < floes.size(); ++i)
    if (!floes.fixed[i]) sum_z += floes.position[i].z();
  return mass.mass * g_ * sum_z;
}

}  // namespace pancake
