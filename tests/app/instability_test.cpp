// Run-time detection of numerical failure (CONTRACT.md exit 3): the run stops at the step that
// failed, names it, its time and the floes, keeps everything written so far and leaves a final
// snapshot and a checkpoint for inspection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "test_support.hpp"

namespace fs = std::filesystem;
using pancake::testing::CommandResult;
using pancake::testing::contains;
using pancake::testing::read_file;
using pancake::testing::run_pancake;
using pancake::testing::shell_quote;
using pancake::testing::TempDir;
using pancake::testing::write_file;

namespace {

// two paper floes (no gravity, no water) driven into each other, or one into the barrier
std::string head_on_scene(double speed, bool barrier, const std::string& extra = "") {
  std::string s = R"([run]
duration = 0.5
threads = 1
)";
  s += extra;
  s += R"(
[domain]
length = 20.0
width = 8.75

[floes]
diameter = 1.0
thickness = 0.167
density = 900.0

[[floes.place]]
position = [9.4, 4.0, 0.0]
velocity = [)";
  s += std::to_string(speed);
  s += ", 0.0, 0.0]\n";
  if (!barrier) {
    s += "\n[[floes.place]]\nposition = [10.6, 4.0, 0.0]\nvelocity = [";
    s += std::to_string(-speed);
    s += ", 0.0, 0.0]\n";
  }
  s += R"(
[contact]
stiffness = 167e3
restitution = 0.25
friction = 0.35

[output]
series_interval = 0.01
snapshot_interval = 0.05
checkpoint_interval = 0.0
)";
  if (barrier) s += "\n[barrier]\nposition = 10.0\n";
  return s;
}

CommandResult run_in(const TempDir& dir, const std::string& scene_text, const std::string& args = "") {
  const fs::path scene = write_file(dir / "scene.toml", scene_text);
  return run_pancake("run " + shell_quote(scene) + " -o " + shell_quote(dir / "out") + " " + args);
}

void expect_failure_kept(const TempDir& dir, const CommandResult& r) {
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const fs::path out = dir / "out";
  const std::string run_json = read_file(out / "run.json");
  EXPECT_TRUE(contains(run_json, "\"status\": \"failed: ") || contains(run_json, "\"status\":\"failed: "))
      << run_json;
  // what was written before stays, and the failed state is there to inspect
  EXPECT_TRUE(fs::exists(out / "series.csv"));
  EXPECT_TRUE(fs::exists(out / "snapshots" / "index.csv"));
  EXPECT_TRUE(fs::exists(out / "checkpoint")) << "no checkpoint of the failed state";
  EXPECT_TRUE(contains(r.output, "at step ")) << r.output;
  EXPECT_TRUE(contains(r.output, "t = ")) << r.output;
}

}  // namespace

// The undamped peak overlap of a head-on collision is v_rel sqrt(m*/k): at 2 x 30 m/s,
// m* = m/2 = 59 kg and k = 167 kN/m it is 1.1 m, far past the thickness (0.167 m) at which the
// core disks meet. The run must stop there, naming both floes.
// At such speeds the first steps of contact also create energy (the overlap grows by 5 cm a
// step), which the energy check may catch first; a huge energy_tolerance leaves only the
// geometric check to fire, so that each check is tested on its own.
TEST(RunStops, WhenCoreDisksCutEachOther) {
  TempDir dir("pancake-instability");
  const CommandResult r = run_in(dir, head_on_scene(30.0, false, "energy_tolerance = 1e30\n"));
  expect_failure_kept(dir, r);
  EXPECT_TRUE(contains(r.output, "core disks cut each other")) << r.output;
  EXPECT_TRUE(contains(r.output, "floe 0 and floe 1")) << r.output;
}

// The wall's law is linear (spring and calibrated dashpot), so the overlap at which it stops a
// floe grows in proportion to the speed: 0.77 m at 60 m/s, where the floe comes back out
// (RunGoesOn.WhenAFloesCoreIsPushedPastTheBarrier, at 10 m/s). At 120 m/s it would be 1.5 m, past the floe's 1 m extent: all of the
// floe goes behind the wall, and there the run stops.
TEST(RunStops, WhenAFloeCrossesTheBarrier) {
  TempDir dir("pancake-instability");
  const CommandResult r = run_in(dir, head_on_scene(120.0, true, "energy_tolerance = 1e30\n"));
  expect_failure_kept(dir, r);
  EXPECT_TRUE(contains(r.output, "crossed the barrier")) << r.output;
  EXPECT_TRUE(contains(r.output, "floe 0 and the barrier")) << r.output;
}

// the number of "key": in run.json's barrier_overrun object
double overrun_number(const std::string& json, const std::string& key) {
  const std::size_t object = json.find("\"barrier_overrun\":");
  if (object == std::string::npos) return NAN;
  const std::size_t at = json.find("\"" + key + "\":", object);
  if (at == std::string::npos) return NAN;
  return std::strtod(json.c_str() + json.find(':', at) + 1, nullptr);
}

// At 10 m/s the undamped peak overlap against the wall is v sqrt(m/k) = 0.2565 m: the core
// reaches past the wall (overlap > r2 = 0.0835 m) by at most 0.173 m, and the dashpot makes it
// less. The wall's normal is +x at any depth, so the floe is pushed back out: the run is not
// stopped, it warns once and counts the overrun in run.json.
TEST(RunGoesOn, WhenAFloesCoreIsPushedPastTheBarrier) {
  TempDir dir("pancake-instability");
  const CommandResult r = run_in(dir, head_on_scene(10.0, true));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: at step ")) << r.output;
  EXPECT_TRUE(contains(r.output, "past the barrier")) << r.output;
  const std::string json = read_file(dir / "out" / "run.json");
  EXPECT_TRUE(contains(json, "\"status\": \"completed\"")) << json;
  const double undamped_reach = 10.0 * std::sqrt(109.8998 / 167e3) - 0.0835;
  const double deepest = overrun_number(json, "deepest");
  EXPECT_GT(deepest, 0.0) << json;
  EXPECT_LT(deepest, undamped_reach) << json;
  // the core is past the wall for a part of the contact, a contact period of pi sqrt(m/k) =
  // 0.08 s at most, so 0 < floe-steps < 0.08 s / dt
  const double floe_steps = overrun_number(json, "floe_steps");
  const double dt = std::strtod(json.c_str() + json.find(':', json.find("\"dt\":")) + 1, nullptr);
  EXPECT_GT(floe_steps, 0.0) << json;
  EXPECT_LT(floe_steps, M_PI * std::sqrt(109.8998 / 167e3) / dt) << json;
  EXPECT_GT(overrun_number(json, "first_time"), 0.0) << json;
}

// with the default settings the same impact is stopped too
TEST(RunStops, AnImpactTooFastForTheStepIsStoppedWithDefaults) {
  TempDir dir("pancake-instability");
  const CommandResult r = run_in(dir, head_on_scene(120.0, true));
  expect_failure_kept(dir, r);
}

// the same collision at 1 m/s stays far from the cores (peak overlap 19 mm) and completes
TEST(RunStops, NotForAnOrdinaryCollision) {
  TempDir dir("pancake-instability");
  const CommandResult r = run_in(dir, head_on_scene(1.0, false));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

// an angular velocity of 1e300 rad/s turns the orientation into NaN in the first drift
TEST(RunStops, WhenTheStateIsNotFinite) {
  TempDir dir("pancake-instability");
  std::string scene = head_on_scene(1.0, false);
  const std::string at = "velocity = [1.000000, 0.0, 0.0]\n";
  ASSERT_TRUE(contains(scene, at));
  scene.replace(scene.find(at), at.size(), at + "angular_velocity = [0.0, 0.0, 1e300]\n");
  const CommandResult r = run_in(dir, scene);
  expect_failure_kept(dir, r);
  EXPECT_TRUE(contains(r.output, "not finite")) << r.output;
  EXPECT_TRUE(contains(r.output, "floe 0")) << r.output;
}

// A collision's energy balance closes only to the discretisation error: in this elastic,
// frictionless one the series rows during contact show gains of up to about 2e-4 of the
// energy that has flowed. A tolerance of 1e-12 must stop the run at that row; the default
// tolerance (5e-2) lets the same run complete.
TEST(RunStops, WhenEnergyAppearsBeyondTheTolerance) {
  TempDir strict("pancake-instability");
  const CommandResult r = run_in(strict, head_on_scene(1.0, false, "energy_tolerance = 1e-12\n"),
                                 "--set contact.restitution=1.0 --set contact.friction=0.0");
  expect_failure_kept(strict, r);
  EXPECT_TRUE(contains(r.output, "energy appeared from nowhere")) << r.output;

  TempDir loose("pancake-instability");
  const CommandResult ok = run_in(loose, head_on_scene(1.0, false),
                                  "--set contact.restitution=1.0 --set contact.friction=0.0");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

// A layer of spheres runs on between series rows (World::step(false)); a floe spun at 1e300
// rad/s makes its orientation NaN in the first step, which is not one whose velocities are
// read. The run still stops there and writes the failed state (its velocities taken back to
// the step's), with its checkpoint
TEST(RunStops, WhenASpheresStateIsNotFiniteBetweenRows) {
  TempDir dir;
  std::string scene = head_on_scene(1.0, false);
  const std::string sphere = "diameter = 1.0";
  scene.replace(scene.find(sphere), sphere.size(), "diameter = 0.167");
  scene += "\n[[floes.place]]\nposition = [5.0, 2.0, 0.0]\nangular_velocity = [0.0, 0.0, 1e300]\n";
  const CommandResult r = run_in(dir, scene);
  expect_failure_kept(dir, r);
  EXPECT_TRUE(contains(r.output, "not finite")) << r.output;
  EXPECT_TRUE(contains(r.output, "at step 1,")) << r.output;
}
