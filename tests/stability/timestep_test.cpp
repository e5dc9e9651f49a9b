// The time step near and past the stability limit (SPEC §4, §8). The core's limit is the
// central-difference bound 2/w (sqrt(1 + zeta^2) - zeta) of the stiffest contact mode (a face
// contact at the rim coupling translation and tilt of both floes, world.cpp). A step just
// under it must run stably; a step at or past it must be refused with exit status 2 and a
// message naming the limit, before anything is written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/errors.hpp"
#include "scene/scene_file.hpp"
#include "stability_support.hpp"
#include "test_support.hpp"

namespace pancake::stability {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::contains;
using testing::run_pancake;
using testing::shell_quote;
using testing::TempDir;
using testing::test_scene;

const FloeShape paper = make_floe_shape(paper_d, paper_h, paper_rho);
const double zeta = damping_ratio_for_restitution(paper_e);
constexpr double g = 9.81;

TimeStepInfo limits(const Scene& s) {
  const FloeShape shape = make_floe_shape(s.floes.diameter, s.floes.thickness, s.floes.density);
  return time_step_for(s, shape, mass_model_for(s, shape));
}

// Energy tolerance at a step r times the default one: velocity Verlet's energy error per
// contact is O((w dt)^2), so SPEC §5's goal of 1e-3 at the default step scales to 1e-3 r^2.
double energy_tolerance_at(double dt, double default_dt) { return 1e-3 * std::pow(dt / default_dt, 2); }

// Peak of an undamped 1-DOF contact under velocity Verlet: the scheme conserves exactly the
// modified energy (1/2) m v_{n+1/2}^2 + (1/2) k x_n x_{n+1}, so its oscillation has the
// frequency W with sin(W dt / 2) = w dt / 2 and the amplitude v / w / sqrt(1 - (w dt / 2)^2)
// for a half-step speed v: the continuum bound v / w inflated by that factor.
double verlet_undamped_peak(double v, double m, double k, double dt) {
  const double w = std::sqrt(k / m);
  return undamped_peak_overlap(v, m, k) / std::sqrt(1.0 - std::pow(0.5 * w * dt, 2));
}

TEST(TimeStep, JustUnderTheLimitHeadOnAndStackedAt5MetresPerSecond) {
  // a head-on rim collision at 5 m/s, a floe slamming face down at 5 m/s onto the first,
  // at 0.95 of the limit: the stiffest mode is excited (the slam lands off-centre)
  Scene s = contact_scene(paper_e, paper_mu, 0.3);
  s.floes.place = {floe_at({10, 5, 0}, {2.5, 0, 0}), floe_at({11.005, 5, 0}, {-2.5, 0, 0}),
                   floe_at({10.2, 5, paper_h + 0.01}, {0, 0, -5.0})};
  const TimeStepInfo auto_dt = limits(s);
  s.run.dt = 0.95 * auto_dt.critical;
  World w(s);
  ASSERT_EQ(w.dt(), *s.run.dt);
  std::printf("[ limit ] critical %.4g s, default %.4g s, running at %.4g s (%.1fx default)\n", auto_dt.critical,
              auto_dt.chosen, w.dt(), w.dt() / auto_dt.chosen);
  Watch watch(w);
  watch.run_until(0.3);
  watch.print("0.95 x limit, 5 m/s");
  watch.expect_sound("0.95 x limit");
  // Bound: the slam is the fastest approach (5 m/s), m* = m/2 for a centred face contact;
  // off-centre the tilt lowers m*; the scheme's modified-energy amplitude factor at this
  // step for that mode (verlet_undamped_peak). Undamped: an upper bound.
  const double bound = verlet_undamped_peak(5.0, 0.5 * paper.mass, paper_k, w.dt());
  std::printf("    largest overlap %.5f m, bound %.5f m (h %.3f m)\n", watch.max_overlap, bound, paper_h);
  EXPECT_GT(watch.max_overlap, 0.0);
  EXPECT_LT(watch.max_overlap, bound);
  // no energy created: the error within the dt^2-scaled goal
  const double tol = energy_tolerance_at(w.dt(), auto_dt.chosen);
  std::printf("    energy tolerance at this step %.2e\n", tol);
  EXPECT_LT(std::abs(watch.relative_error()), tol);
}

TEST(TimeStep, JustUnderTheLimitPileOfTwelveAgainstTheBarrier) {
  // Pile.TwelveLayersPushedAgainstTheBarrier at 0.95 of the limit: twelve layers in a well
  // of fixed floes and the barrier, in vertical equilibrium, pushed at 0.3 m/s into the wall;
  // every face contact is loaded (up to 46% of h) and the stiffest mode, a floe tilting
  // between two loaded faces, is the one the limit is computed for
  const int n = 12;
  const double wall = 20.0, v = 0.3;
  Scene s = contact_scene(paper_e, paper_mu, 2.0);
  s.gravity = GravityConfig{g};
  s.barrier = BarrierConfig{wall};
  const Well well = well_at_barrier(paper, wall, 5.0, 3);
  s.floes.place = pile(paper, g, n, well.x, well.y, {}, paper_k);
  for (std::size_t j = 1; j < s.floes.place.size(); ++j) s.floes.place[j].velocity = {v, 0, 0};
  s.floes.place.insert(s.floes.place.end(), well.walls.begin(), well.walls.end());
  const TimeStepInfo auto_dt = limits(s);
  s.run.dt = 0.95 * auto_dt.critical;
  World w(s);
  Watch watch(w);
  PileWatch pw;
  while (w.time() < 2.0 - 0.5 * w.dt() && watch.finite) {
    watch.step();
    pw.observe(w);
  }
  watch.print("0.95 x limit, 12-layer pile against the barrier");
  watch.expect_sound("0.95 x limit pile");
  // peak bound of piles_test.cpp (equilibrium start: delta_s + sqrt(2 K0 / k)), inflated by
  // the modified-energy amplitude factor of the scheme at this step for the contact mode
  // (verlet_undamped_peak: 1 / sqrt(1 - (w dt / 2)^2), w = sqrt(k / (m/2)))
  const double k0 = 0.5 * n * paper.mass * v * v;
  const double w0 = std::sqrt(paper_k / (0.5 * paper.mass));
  const double extra = std::sqrt(2.0 * k0 / paper_k) / std::sqrt(1.0 - std::pow(0.5 * w0 * w.dt(), 2));
  for (int j = 1; j <= n; ++j) {
    const double delta_s = (n - j + 1) * paper.mass * g / paper_k;
    EXPECT_LT(pw.peak[j], delta_s + extra) << "contact under floe " << j;
  }
  // settled at the static overlaps (3% band, piles_test.cpp)
  EXPECT_TRUE(at_rest(w, 1e-2));
  for (int j = 1; j <= n; ++j) {
    const double expected = (n - j + 1) * paper.mass * g / paper_k;
    const double got = paper_h - core_distance(w, j - 1, j);
    EXPECT_NEAR(got / expected, 1.0, 0.03) << "contact under floe " << j;
  }
  const double tol = energy_tolerance_at(w.dt(), auto_dt.chosen);
  std::printf("    bottom peak %.5f m (bound %.5f), energy tolerance at this step %.2e\n", pw.peak[1],
              n * paper.mass * g / paper_k + extra, tol);
  EXPECT_LT(std::abs(watch.relative_error()), tol);
}

// the scene the binary runs, and the limit the library computes for it
const std::string kScene = test_scene("stability/head_on_5ms.toml");

std::string number(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

TEST(TimeStep, PastTheLimitIsRefusedByTheBinaryWithExit2) {
  const Scene s = load_scene(kScene);
  const TimeStepInfo info = limits(s);
  ASSERT_GT(info.critical, 0.0);
  std::ostringstream limit;
  limit << info.critical;  // as the message prints it
  for (const double factor : {1.0, 1.01, 2.0, 100.0}) {
    TempDir dir("pancake-stab-limit");
    const fs::path out = dir / "out";
    std::string args = "run ";
    args += shell_quote(kScene);
    args += " -o ";
    args += shell_quote(out);
    args += " -q --set run.dt=";
    args += number(factor * info.critical);
    const CommandResult r = run_pancake(args);
    EXPECT_EQ(r.exit_code, 2) << "dt = " << factor << " x limit:\n" << r.output;
    EXPECT_TRUE(contains(r.output, "stability limit")) << r.output;
    EXPECT_TRUE(contains(r.output, limit.str())) << "the limit " << limit.str() << " is not named:\n" << r.output;
    EXPECT_FALSE(contains(r.output, "nan")) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "a refused run wrote its output folder";
  }
}

TEST(TimeStep, JustUnderTheLimitRunsThroughTheBinary) {
  const Scene s = load_scene(kScene);
  const TimeStepInfo info = limits(s);
  TempDir dir("pancake-stab-limit");
  const fs::path out = dir / "out";
  std::string args = "run ";
  args += shell_quote(kScene);
  args += " -o ";
  args += shell_quote(out);
  args += " -q --set run.dt=";
  args += number(0.99 * info.critical);
  const CommandResult r = run_pancake(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // every row of series.csv finite, and the last energy_error within the dt^2-scaled goal
  const std::string series = testing::read_file(out / "series.csv");
  std::istringstream lines(series);
  std::string line;
  std::getline(lines, line);
  const auto header = testing::split(line);
  std::size_t col = header.size();
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == "energy_error") col = c;
  ASSERT_LT(col, header.size()) << line;
  double last = NAN;
  std::size_t rows = 0;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    for (const std::string& cell : testing::split(line)) {
      EXPECT_FALSE(contains(cell, "nan") || contains(cell, "inf")) << line;
    }
    last = std::stod(testing::split(line)[col]);
    ++rows;
  }
  EXPECT_GT(rows, 10u);
  const double tol = energy_tolerance_at(0.99 * info.critical, info.chosen);
  std::printf("[ binary at 0.99 x limit ] %zu rows, final energy_error %.2e (tolerance %.2e)\n", rows, last, tol);
  EXPECT_LT(std::abs(last), tol);
}

// the limit depends on the floe's shape: thin floes tilt faster (smaller Ixx per mass), thick
// ones are heavier; the World refuses a step past each shape's own limit
class LimitPerShape : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(LimitPerShape, WorldRefusesAStepPastItsShapesLimit) {
  const auto [d, h] = GetParam();
  Scene s = contact_scene(paper_e, paper_mu, 0.1);
  s.floes.diameter = d;
  s.floes.thickness = h;
  s.floes.place = {floe_at({10, 5, 0}, {1, 0, 0}), floe_at({10 + d + 0.001, 5, 0})};
  const TimeStepInfo info = limits(s);
  ASSERT_GT(info.critical, info.chosen);
  s.run.dt = 1.001 * info.critical;
  EXPECT_THROW({ World w(s); }, InputError);
  s.run.dt = 0.999 * info.critical;
  EXPECT_NO_THROW({ World w(s); });
}

INSTANTIATE_TEST_SUITE_P(Shapes, LimitPerShape,
                         ::testing::Values(std::make_pair(1.0, 0.167), std::make_pair(1.0, 0.05),
                                           std::make_pair(1.0, 0.5)));

TEST(TimeStep, PastTheBuoyancyLimitWithoutContactsIsRefused) {
  // SPEC §4: "a step that is unstable for the scene's stiffness, damping or drag is
  // refused". Without contacts the stiff mode is heave on the hydrostatic spring
  // k_w = rho_w g A_wl (A_wl = 0.785 m^2 at the waterline of a flat paper floe) with mass
  // m (1 + C_m): w = sqrt(k_w / m_t) = 7.9 rad/s, so central differences are unstable past
  // 2 / w = 0.25 s. A step of 0.4 s must be refused.
  TempDir dir("pancake-stab-heave");
  const fs::path scene = testing::write_file(dir / "heave.toml", R"(
[run]
duration = 20.0
dt = 0.4
[domain]
length = 20.0
width = 8.75
[floes]
diameter = 1.0
thickness = 0.167
density = 900.0
[[floes.place]]
position = [10.0, 4.0, 0.05]
[gravity]
g = 9.81
[water]
density = 1010.0
[added_mass]
coefficient = 0.15
)");
  std::string args = "run ";
  args += shell_quote(scene);
  args += " -o ";
  args += shell_quote(dir / "out");
  args += " -q";
  const CommandResult r = run_pancake(args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "stability limit")) << r.output;
}

}  // namespace
}  // namespace pancake::stability
