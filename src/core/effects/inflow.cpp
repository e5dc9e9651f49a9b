#include "core/effects/inflow.hpp"

#include <cmath>
#include <numbers>

namespace pancake {

Inflow::Inflow(const InflowConfig& config, double width, const FloeShape& shape, const Wave& wave,
               double equilibrium_height, std::uint64_t seed)
    : config_(config), width_(width), shape_(shape), wave_(wave), h_eq_(equilibrium_height),
      // a stream of its own, so that inflow does not shift the initial layer's numbers
      rng_(seed ^ 0xA5A5A5A5DEADBEEFull) {}

double Inflow::zone_concentration(const FloeArrays& floes) const {
  std::size_t n = 0;
  for (const Vec3& p : floes.position)
    if (p.x() >= 0.0 && p.x() < config_.zone) ++n;
  const double r = shape_.outer_radius();
  return static_cast<double>(n) * std::numbers::pi * r * r / (config_.zone * width_);
}

namespace {
double floe_energy(const FloeArrays& f, std::size_t i, const MassModel& m, double g) {
  const Vec3 wb = f.orientation[i].conjugate() * f.angular_velocity[i];
  return 0.5 * m.translational_mass * f.velocity[i].squaredNorm() + 0.5 * wb.dot(m.inertia.cwiseProduct(wb)) +
         m.mass * g * f.position[i].z();
}
}  // namespace

Inflow::Exchange Inflow::apply(FloeArrays& floes, std::uint32_t& next_id, double time, const MassModel& mass,
                               double g) {
  Exchange ex;
  // outflow: floes whose centre crossed x < 0 leave
  leaving_.assign(floes.size(), 0);
  for (std::size_t i = 0; i < floes.size(); ++i)
    if (floes.position[i].x() < 0.0 && !floes.fixed[i]) {
      leaving_[i] = 1;
      ex.energy -= floe_energy(floes, i, mass, g);
      ++ex.removed;
    }
  if (ex.removed > 0) floes.erase_flagged(leaving_);

  // inflow: fill the zone back to the target concentration
  const double r = shape_.outer_radius();
  const double cell = std::numbers::pi * r * r / (config_.zone * width_);
  const double deficit = config_.concentration - zone_concentration(floes);
  if (deficit < cell) return ex;
  const std::size_t wanted = static_cast<std::size_t>(deficit / cell);
  near_.clear();
  for (const Vec3& p : floes.position)
    if (p.x() < config_.zone + 2.0 * r) near_.push_back(p);
  const std::size_t attempts = 50 * wanted + 50;
  for (std::size_t k = 0; k < attempts && ex.added < wanted; ++k) {
    const double x = r + rng_.uniform() * (config_.zone - 2.0 * r);
    const double y = rng_.uniform() * width_;
    const Vec3 p(x, y, wave_.elevation(x, time) + h_eq_);
    bool clear = true;
    for (const Vec3& q : near_) {
      double dy = q.y() - y;
      dy -= width_ * std::round(dy / width_);
      const Vec3 d(q.x() - x, dy, q.z() - p.z());
      if (d.squaredNorm() < 4.0 * r * r) {
        clear = false;
        break;
      }
    }
    if (!clear) continue;
    near_.push_back(p);
    floes.push_back(next_id++, p, Quat::Identity(), Vec3::Zero(), Vec3::Zero(), false);
    ex.energy += floe_energy(floes, floes.size() - 1, mass, g);
    ++ex.added;
  }
  return ex;
}

}  // namespace pancake
