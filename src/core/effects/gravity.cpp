#include "core/effects/gravity.hpp"

#include "core/parallel.hpp"

namespace pancake {

void Gravity::apply(const EffectContext& ctx, FloeArrays& floes) {
  const double weight = ctx.mass->mass * g_;
  Vec3* force = floes.force.data();  // (in a local, as in World::predict_velocities)
  PANCAKE_FOR_EACH_INDEX(parallel_loop(floes.size()), i, floes.size(), { force[i].z() -= weight; });
}

double Gravity::potential_energy(const FloeArrays& floes, const MassModel& mass) const {
  // a fixed floe's term is -0, which leaves any sum as it is
  const double sum_z = chunked_sum(floes.size(), [&](std::size_t i) {
    return floes.fixed[i] ? -0.0 : floes.position[i].z();
  });
  return mass.mass * g_ * sum_z;
}

}  // namespace pancake
