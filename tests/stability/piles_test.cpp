// Stacked near-parallel floes and deep piles (SPEC §8): face-to-face contacts under load.
// A pile of n floes on a fixed base carries, at the contact under floe j (j = 1 bottom),
// the weight of the n - j + 1 floes above: F_j = (n - j + 1) m g, so with the face
// manifold's total stiffness k (SPEC §2) its static overlap is delta_j = F_j / k. With the
// paper's floe (m = 109.9 kg), 12 layers load the bottom contact to 0.077 m (46% of h) and
// 16 layers to 0.103 m (62% of h).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stability_support.hpp"

namespace pancake::stability {
namespace {

const FloeShape paper = make_floe_shape(paper_d, paper_h, paper_rho);
constexpr double g = 9.81;

// Static band: the tests call a pile settled below 1e-2 m/s. A residual oscillation of
// speed amplitude v in the pile's slowest mode w_1 = 2 w0 sin(pi / (2 (2n + 1)))
// (w0 = sqrt(k/m) = 39 rad/s) moves a contact by up to v / w_1: 0.6 mm for 3 floes
// (w_1 = 17 rad/s; 3% of the bottom's 19 mm), 2 mm for 12 (w_1 = 4.9 rad/s; 2.6% of its
// 77 mm). Tangential springs left loaded between layers tilt the normals by at most the
// residual tilt (< 1e-2 rad: cos > 0.9999). So 3%; a missing manifold weight (a stiffness
// 4k or k/4) or a lost floe fails it by far.
constexpr double static_band = 0.03;

// Energy: piles flow little energy once settled, and the scale (energy that has flowed) is
// what the settling moved. SPEC §5's goal at the default step.
constexpr double energy_tolerance = 1e-3;

// n floes tilted 0.5-3 degrees in different directions, each 2 mm above the one below at
// its lowest point, offset sideways by `offset` (in turning directions), dropped from rest
// onto a fixed floe: face-to-face contacts between nearly parallel faces, the
// configuration that rocks and creeps forever with a single jumping contact point (SPEC §2)
Scene near_parallel_stack(int n, double offset, double duration) {
  Scene s = contact_scene(paper_e, paper_mu, duration);
  s.gravity = GravityConfig{g};
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 0}, {0, 0, 1}, true)};
  const double tilts[6] = {2, 1, 3, 1.5, 2.5, 0.5};  // degrees
  const double azimuth[6] = {0, 120, 240, 60, 180, 300};
  double top = paper.r2;  // highest point of the floe below
  for (int j = 0; j < n; ++j) {
    const double t = tilts[j % 6] * M_PI / 180, a = azimuth[j % 6] * M_PI / 180;
    const Vec3 axis(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t));
    const double half = paper.r1 * std::sin(t) + paper.r2;  // vertical half extent
    const double z = top + 0.002 + half;
    s.floes.place.push_back(floe_at({10 + offset * std::cos(a + 1), 5 + offset * std::sin(a + 1), z}, {0, 0, 0},
                                    {axis.x(), axis.y(), axis.z()}));
    top = z + half;
  }
  return s;
}

// rest_speed: the largest speed (m/s) left at the end; rest_spin: the same for the angular
// velocity (rad/s)
void expect_stack_settles(const char* what, int n, double offset, double duration, double rest_speed,
                          double rest_spin) {
  const Scene s = near_parallel_stack(n, offset, duration);
  World w(s);
  Watch watch(w);
  watch.run_until(duration);
  watch.print(what);
  watch.expect_sound(what);
  double fastest = 0.0, spin = 0.0;
  for (std::size_t i = 0; i < w.floes().size(); ++i) {
    fastest = std::max(fastest, w.floes().velocity[i].norm());
    spin = std::max(spin, w.floes().angular_velocity[i].norm());
  }
  std::printf("    fastest floe at the end %.2e m/s, fastest spin %.2e rad/s\n", fastest, spin);
  EXPECT_LT(fastest, rest_speed) << "the stack still moves";
  EXPECT_LT(spin, rest_spin) << "the stack still turns";
  // flat, each contact at its static overlap (n - j + 1) m g / k
  for (int j = 1; j <= n; ++j) {
    const double expected = (n - j + 1) * paper.mass * g / paper_k;
    const double got = paper_h - core_distance(w, j - 1, j);
    std::printf("    contact under floe %d: overlap %.5f m, static (n-j+1) m g / k = %.5f m (%+.2f%%), axis z %.6f\n", j,
                got, expected, 100 * (got / expected - 1), floe_axis(w.floes().orientation[j]).z());
    EXPECT_NEAR(got / expected, 1.0, static_band) << "contact under floe " << j;
    EXPECT_GT(floe_axis(w.floes().orientation[j]).z(), std::cos(1e-2)) << "floe " << j << " is not flat";
  }
  // Peak bound by energy: from rest, the springs can store at most the potential energy
  // released, E = sum_j m g (z_j(0) - z_j(t)) <= sum_j m g (z_j(0) - z_j,min); the floes
  // end at z_j(end) after settling, and no floe falls more than 2 x its settling drop
  // (a suddenly loaded spring overshoots its static deflection at most twice), so
  // E <= 2 sum_j m g (z_j(0) - z_j(end)); a single spring holding all of it:
  // (1/2) k delta^2 <= E.
  double released = 0.0;
  for (int j = 1; j <= n; ++j)
    released += 2 * paper.mass * g * (s.floes.place[j].position[2] - w.floes().position[j].z());
  const double bound = std::sqrt(2.0 * released / paper_k);
  std::printf("    largest overlap %.5f m, energy bound %.5f m\n", watch.max_overlap, bound);
  EXPECT_LT(watch.max_overlap, bound);
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
}

TEST(Stack, ThreeNearParallelFloesSettleFlat) {
  // coaxial: three floes tilted 2, 1 and 3 degrees. Rest: the stack's slowest contact mode
  // (a chain of 3 on springs k, w_1 = 2 w0 sin(pi/14) = 17 rad/s, damping ratio
  // zeta w_1 / w0' = 0.19, decay time 0.31 s) has decayed by e^-13 after 4 s from the
  // ~0.5 m/s of the drop, so 1e-2 m/s is a loose bar for "no longer rocking or sliding".
  // The spin is left out here (DISABLED_ThreeNearParallelFloesComeToRestCompletely).
  expect_stack_settles("3 near-parallel floes", 3, 0.0, 4.0, 1e-2, inf);
}

// fails: at 7 s the stack still moves at 8.0e-4 m/s and turns at 8.7e-3 rad/s, about its axis
// and back (no creep: the positions hold to 1e-4 m). These are stick modes of the tangential
// and twisting springs (~50 and ~30 rad/s), which the paper's law (eq. 2, SPEC §2) leaves
// undamped: only slip takes their energy. Frictionless, the same kind of landing comes to
// rest to 1e-14 m/s. Rest to 1e-4 needs a tangential dashpot, which the model does not have.
TEST(Stack, DISABLED_ThreeNearParallelFloesComeToRestCompletely) {
  // the same stack held to the decay its contact modes imply (e^-22 x 0.5 m/s by 7 s:
  // 1e-4 m/s and 1e-3 rad/s are bars 1000x above it)
  expect_stack_settles("3 near-parallel floes, strict rest", 3, 0.0, 7.0, 1e-4, 1e-3);
}

// fails: 6 floes offset 0.1 m (every partial stack's centre of mass over the floe below it:
// statically stable): the collapse from the tilted drop leaves each contact leaning about
// 4 degrees (half the face angle, where the manifold starts handing over to the single point),
// the leans add up, and the top floe slides off (21.6 m/s at 4 s). The energy balances
// (-1.3e-6). The premise is a rigid body's: a face contact's rotational stiffness is only
// k r1^2 / 4 = 7.2 kN m/rad, so a load W off centre by e tilts it by e W / (k r1^2 / 4), 2.6
// degrees under the bottom floe for e = 5 cm, and the tilts add up the stack. With the face
// angle at 4 degrees the leans stop at 2 and the stack stands at 4 s; at 16 it falls too.
TEST(Stack, DISABLED_SixNearParallelOffsetFloesComeToRest) {
  // six floes, each offset 0.1 m sideways (the stack's centre of mass stays over the
  // base: the offsets turn by 60 degrees from floe to floe); a rafted pile's common case
  expect_stack_settles("6 near-parallel offset floes", 6, 0.1, 4.0, 1e-2, inf);
}

// worst error 1.8e-5 (it was 9.7e-2 with the face manifold of moving points)
TEST(FaceContact, FrictionlessSlideOffTheEdgeConservesEnergy) {
  // e = 1, mu = 0: nothing dissipates, gravity and the contact spring are the only forces,
  // so kinetic + potential + elastic is conserved; the floe slides at constant speed until
  // its centre passes the other's rim, then tips off. SPEC §5's goal of 1e-3 of the energy
  // that has flowed applies at every step.
  Scene s = contact_scene(1.0, 0.0, 1.5);
  s.gravity = GravityConfig{g};
  s.floes.place = {floe_at({10, 5, 0}, {0, 0, 0}, {0, 0, 1}, true),
                   floe_at({10, 5, paper_h - paper.mass * g / paper_k}, {0.3, 0, 0})};
  World w(s);
  Watch watch(w);
  watch.run_until(1.5);
  watch.print("frictionless slide off the edge");
  watch.expect_sound("frictionless slide");
  EXPECT_LT(watch.worst_relative_error(), energy_tolerance);
}

// A coaxial column of paper floes on one base is statically unstable past about 8 layers
// in this contact model, and that is physics, not numerics: the face manifold's rotational
// stiffness is k I/A = k r1^2 / 4 = 7.2 kN m/rad, while a column of n floes tipping about
// its bottom contact loses n m g (n h / 2) per radian: 12.9 kN m at n = 12 (5.8 at n = 8,
// which the other contacts' compliance tips over too). So a deep pile must be held
// laterally, as a rafted pile is by its neighbours: here by the barrier on one side and
// fixed floes standing on edge (faces toward the pile) on the other three, 1 mm from the
// pile's rims, two high (the pile is 1.4-2.0 m tall). The pile's floes are all in one
// broad-phase cell (a diameter wide), which is also SPEC §8's "many floes in one cell".
// the slots of a pile built by pile() come first, the wall floes after
// settle: whether the pile must be at rest at the end, with every contact at its static
// overlap (see SixteenFloesInOneCell for when it cannot be)
void expect_pile_in_well(const char* what, int n, double v, double duration, bool settle = true) {
  const double wall = 20.0;
  Scene s = contact_scene(paper_e, paper_mu, duration);
  s.gravity = GravityConfig{g};
  s.barrier = BarrierConfig{wall};
  const Well well = well_at_barrier(paper, wall, 5.0, n > 8 ? 3 : 2);
  s.floes.place = pile(paper, g, n, well.x, well.y, {}, paper_k);
  for (std::size_t j = 1; j < s.floes.place.size(); ++j) s.floes.place[j].velocity = {v, 0, 0};
  s.floes.place.insert(s.floes.place.end(), well.walls.begin(), well.walls.end());
  World w(s);
  Watch watch(w);
  PileWatch pw;
  double peak_wall_force = 0.0;
  while (w.time() < duration - 0.5 * w.dt() && watch.finite) {
    watch.step();
    pw.observe(w);
    peak_wall_force = std::max(peak_wall_force, w.barrier_force());
  }
  watch.print(what);
  watch.expect_sound(what);
  if (v > 0) {
    EXPECT_GT(peak_wall_force, 0.0) << "the pile never pressed on the barrier";
  }
  // Peak bound: the pile starts in equilibrium with kinetic energy K0 = n m v^2 / 2 and
  // nothing else feeds it (gravity's work beyond equilibrium is second order: the weight's
  // work on an extra compression x of a spring is balanced by the spring's k delta_s x to
  // first order), so a spring can gain at most K0: (1/2) k (delta - delta_s)^2
  // <= (1/2) k (delta^2 - delta_s^2) <= K0, i.e. delta <= delta_s + sqrt(2 K0 / k). The same
  // holds for the wall contact from delta_s = 0.
  const double k0 = 0.5 * n * paper.mass * v * v;
  const double extra = std::sqrt(2.0 * k0 / paper_k);
  for (int j = 1; j <= n; ++j) {
    const double delta_s = (n - j + 1) * paper.mass * g / paper_k;
    EXPECT_LT(pw.peak[j], delta_s + extra) << "contact under floe " << j;
  }
  std::printf("    bottom contact peak %.5f m (bound static %.5f + %.5f); barrier %.5f m (bound %.5f); peak barrier force %.0f N\n",
              pw.peak[1], n * paper.mass * g / paper_k, extra, watch.max_barrier_overlap, extra, peak_wall_force);
  EXPECT_LT(watch.max_barrier_overlap, std::max(extra, 1e-12));
  EXPECT_LT(w.ledger().kinetic, std::max(k0, 1e-9)) << "the pile gained kinetic energy";
  EXPECT_LT(std::abs(watch.relative_error()), energy_tolerance);
  if (!settle) return;
  // settled: the static overlaps F/k with F the weight above
  EXPECT_TRUE(at_rest(w, 1e-2)) << "the pile is still moving";
  for (int j = 1; j <= n; ++j) {
    const double expected = (n - j + 1) * paper.mass * g / paper_k;
    const double got = paper_h - core_distance(w, j - 1, j);
    if (j == 1 || j == n)
      std::printf("    contact under floe %d: overlap %.5f m, static %.5f m (%+.2f%%)\n", j, got, expected,
                  100 * (got / expected - 1));
    EXPECT_NEAR(got / expected, 1.0, static_band) << "contact under floe " << j;
  }
}

TEST(Pile, TwelveLayersPushedAgainstTheBarrier) {
  // twelve layers (bottom contact 0.077 m, 46% of h), all pushed at 0.3 m/s into the wall
  expect_pile_in_well("12-layer pile pushed against the barrier", 12, 0.3, 2.0);
}

TEST(Pile, SixteenFloesInOneCell) {
  // Sixteen layers in one cell (bottom contact 0.103 m, 62% of h), pushed at 0.1 m/s. The
  // push rings the column's slowest axial mode, which the contact dashpots barely damp:
  // a chain of n masses on springs k over a fixed base has w_1 = 2 w0 sin(pi / (2 (2n + 1)))
  // = 0.095 w0 (w0 = sqrt(k/m) = 39 rad/s: w_1 = 3.7 rad/s), and a dashpot in parallel with
  // each spring (c = 2 zeta sqrt(k m/2), zeta = 0.597 for e = 0.25) damps mode i with
  // ratio c w_i / (2k) = zeta w_i / w0' (w0' = sqrt(k/(m/2)) = 55 rad/s): zeta_1 = 0.040,
  // decay time 1/(zeta_1 w_1) = 6.7 s. So the pile cannot be at rest within the run, and
  // only the bounds, soundness and energy are asserted.
  expect_pile_in_well("16 floes in one cell", 16, 0.1, 2.0, false);
}

}  // namespace
}  // namespace pancake::stability
