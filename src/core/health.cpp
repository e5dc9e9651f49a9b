#include "core/health.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/world.hpp"

namespace pancake {

std::string NumericalProblem::describe() const {
  char when[96];
  std::snprintf(when, sizeof when, " at step %llu, t = %.6f s", static_cast<unsigned long long>(step), time);
  std::string s = what;
  s += when;
  if (!floes.empty() || barrier) {
    s += floes.size() + (barrier ? 1 : 0) > 1 ? " (between " : " (";
    for (std::size_t i = 0; i < floes.size(); ++i) {
      if (i > 0) s += " and ";
      s += "floe ";
      s += std::to_string(floes[i]);
    }
    if (barrier) s += floes.empty() ? "the barrier" : " and the barrier";
    s += ')';
  }
  return s;
}

double energy_check_floor(const World& world) {
  const double g = world.scene().gravity ? world.scene().gravity->g : 9.81;
  return world.mass().mass * g * world.scene().floes.thickness;
}

std::optional<NumericalProblem> check_health(const World& world, bool check_energy) {
  NumericalProblem p;
  p.step = world.steps();
  p.time = world.time();

  // a NaN or an infinity anywhere in the state. A sum of the state's numbers is finite when
  // they all are (a NaN or an infinity carries into it; finite numbers near 1e307, which
  // could overflow it, are no state either): one pass of sums over the floes, and the floe
  // that has a non-finite number is looked for only when the sum is not finite
  const FloeArrays& f = world.floes();
  // (the arrays' numbers summed in packed pairs, with eight running sums that do not wait on
  // one another: an addition takes a few cycles to finish, and with fewer the pass waits on
  // them; any order tells the same, finite or not)
  auto flat_sum = [](const double* a, std::size_t m) {
    using Lanes = Eigen::Array2d;
    Lanes s[8] = {Lanes::Zero(), Lanes::Zero(), Lanes::Zero(), Lanes::Zero(),
                  Lanes::Zero(), Lanes::Zero(), Lanes::Zero(), Lanes::Zero()};
    std::size_t j = 0;
    for (; j + 16 <= m; j += 16)
      for (int l = 0; l < 8; ++l) s[l] += Lanes::Map(a + j + 2 * l);
    double tail = 0.0;
    for (; j < m; ++j) tail += a[j];
    return (((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]))).sum() + tail;
  };
  // (what the step's passes saw finite as they wrote it, World::*_known_finite, is not read
  // again: in the steps of a sphere layer that run on, only the orientations are)
  const std::size_t n = f.size();
  const double positions = world.positions_known_finite() ? 0.0 : flat_sum(f.position.data()->data(), 3 * n);
  const double velocities = world.velocities_known_finite() ? 0.0
                                                            : flat_sum(f.velocity.data()->data(), 3 * n) +
                                                                  flat_sum(f.angular_velocity.data()->data(), 3 * n);
  const double sum = (positions + velocities) + flat_sum(f.orientation.data()->coeffs().data(), 4 * n);
  for (std::size_t i = 0; !std::isfinite(sum) && i < f.size(); ++i) {
    if (f.position[i].allFinite() && f.velocity[i].allFinite() && f.angular_velocity[i].allFinite() &&
        f.orientation[i].coeffs().allFinite())
      continue;
    p.what = "the state is not finite (NaN or infinity)";
    p.floes = {f.id[i]};
    return p;
  }

  // a floe passing through another (their core disks cut each other: the contact spring,
  // which reaches the thickness, was overrun) or through the barrier (all of it behind the wall)
  if (const ContactStepStats* c = world.contact_stats(); c && c->interpenetrations > 0) {
    p.what = "core disks cut each other";
    p.floes = {c->cut_a};
    if (c->cut_b == barrier_id) {
      p.what = "a floe crossed the barrier (all of it is behind the wall)";
      p.barrier = true;
    } else {
      p.floes.push_back(c->cut_b);
    }
    return p;
  }

  // energy from nowhere: the balance gained more than the tolerance of what has flowed
  if (!check_energy) return std::nullopt;
  const EnergyLedger& e = world.ledger();
  const double scale = std::max(e.flowed, energy_check_floor(world));
  if (!std::isfinite(e.imbalance()) || e.imbalance() > world.scene().run.energy_tolerance * scale) {
    char numbers[160];
    std::snprintf(numbers, sizeof numbers, "%.4g J gained, %.3g of the %.4g J", e.imbalance(), e.imbalance() / scale,
                  scale);
    p.what = "energy appeared from nowhere (";
    p.what += numbers;
    p.what += e.flowed >= scale ? " that has flowed" : " of one floe's weight times its thickness (more than has flowed)";
    p.what += "; run.energy_tolerance = ";
    std::snprintf(numbers, sizeof numbers, "%g", world.scene().run.energy_tolerance);
    p.what += numbers;
    p.what += ')';
    return p;
  }
  return std::nullopt;
}

}  // namespace pancake
