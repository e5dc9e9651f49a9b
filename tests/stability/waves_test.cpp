// The steepest waves of the paper (SPEC §8): H = 5 m, L = 100 m (steepness kH/2 = 0.157,
// orbital speed H w / 2 = 1.96 m/s, period 8 s), a 50% random layer of paper floes with
// every water effect on (table buoyancy, drag, added mass, gravity), driven into the
// barrier for one wave period.
#include <gtest/gtest.h>

#include <cmath>

#include "stability_support.hpp"

namespace pancake::stability {
namespace {

const FloeShape paper = make_floe_shape(paper_d, paper_h, paper_rho);
constexpr double g = 9.81;

Scene wave_scene(double height, double duration) {
  Scene s = contact_scene(paper_e, paper_mu, duration);
  s.run.seed = 3;
  s.domain.length = 16.0;
  s.domain.width = 4.0;
  s.floes.concentration = 0.5;
  s.gravity = GravityConfig{g};
  s.water = WaterConfig{};
  s.waves = WavesConfig{height, 100.0};
  s.drag = DragConfig{};
  s.added_mass = AddedMassConfig{};
  s.barrier = BarrierConfig{16.0};
  return s;
}

TEST(Waves, FiveMetreWavesDriveALayerIntoTheBarrier) {
  const double H = 5.0, L = 100.0, period = 2 * M_PI / std::sqrt(g * 2 * M_PI / L);
  Scene s = wave_scene(H, period);
  World w(s);
  ASSERT_GT(w.floes().size(), 20u);
  Watch watch(w);
  double peak_wall_force = 0.0;
  while (w.time() < period - 0.5 * w.dt() && watch.finite) {
    watch.step();
    peak_wall_force = std::max(peak_wall_force, w.barrier_force());
  }
  watch.print("H = 5 m waves into the barrier");
  std::printf("    %zu floes, peak barrier force %.1f N\n", w.floes().size(), peak_wall_force);
  watch.expect_sound("H = 5 m waves");
  EXPECT_GT(peak_wall_force, 0.0) << "the wave never drove a floe into the barrier";
  // Overlap bound. A floe's contact springs are loaded by (a) the impacts, at an approach
  // speed at most twice the largest floe speed of the run (two floes head-on), 1-DOF with
  // m* = m (1 + C_m) / 2 (undamped: the bound), or at the largest speed into the barrier
  // with m* = m (1 + C_m); and (b) the steady push of the floes behind it, at most the sum
  // over every floe of the domain of the horizontal forces the water can exert: buoyancy's
  // slope component rho_w g V_sub kH/2 <= m g kH/2 (V_sub rho_w = m afloat) and the
  // tangential drag 1/2 rho_w A C_dt V_rel^2 at V_rel <= 2 x the orbital speed; and of the
  // weight of floes rafted above it (at most all of them). Then delta <= (a) + (b) / k.
  const double m_t = paper.mass * 1.15;
  const double k_wave = 2 * M_PI / L, omega = std::sqrt(g * k_wave), u_orb = 0.5 * H * omega;
  const double n = static_cast<double>(w.floes().size());
  const double push = n * (paper.mass * g * 0.5 * k_wave * H +
                           0.5 * 1010.0 * paper.face_area * 0.06 * std::pow(2 * u_orb, 2));
  const double floe_bound = undamped_peak_overlap(2 * watch.max_speed, 0.5 * m_t, paper_k) + push / paper_k;
  const double wall_bound = undamped_peak_overlap(watch.max_speed, m_t, paper_k) + push / paper_k;
  std::printf("    largest overlap %.5f m (bound %.5f), barrier %.5f m (bound %.5f); max speed %.3f m/s\n",
              watch.max_overlap, floe_bound, watch.max_barrier_overlap, wall_bound, watch.max_speed);
  EXPECT_LT(watch.max_overlap, floe_bound);
  EXPECT_LT(watch.max_barrier_overlap, wall_bound);
  // the floes move with the water: no floe is faster than twice the orbital speed
  EXPECT_LT(watch.max_speed, 2 * u_orb);
  // Energy: SPEC §5's goal at the default step. The water's work is integrated with the
  // same scheme; the buoyancy table's interpolation adds an error that the table resolution
  // sets, not the step.
  EXPECT_LT(std::abs(watch.relative_error()), 1e-3);
}

}  // namespace
}  // namespace pancake::stability
