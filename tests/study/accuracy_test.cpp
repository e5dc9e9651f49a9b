// The accuracy study (src/study/): its reference problems converge as the physics says they
// must, the reference solutions are converged, and `pancake study accuracy` writes its table,
// CSV and plots.
#include "study/accuracy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include "core/effects/buoyancy.hpp"
#include "core/effects/buoyancy_table4.hpp"
#include "core/errors.hpp"
#include "core/floe_shape.hpp"
#include "core/world.hpp"
#include "scene/scene_file.hpp"
#include "study/problems.hpp"
#include "test_support.hpp"

namespace pancake::study {
namespace {

using pancake::testing::contains;
using pancake::testing::read_file;
using pancake::testing::run_pancake;
using pancake::testing::shell_quote;
using pancake::testing::TempDir;

Knobs exact_at(double fraction) {
  Knobs k;
  k.buoyancy = BuoyancyMethod::exact;
  k.dt_fraction = fraction;
  return k;
}

// velocity Verlet and both rotation schemes are second order: halving the step quarters the
// trajectory error of a floe riding the paper's wave; the reference at Tc/800 is converged
// (halving its step moves it far less than the smallest error measured against it)
TEST(SingleFloe, TrajectoryErrorIsSecondOrderInTheStepAndTheReferenceIsConverged) {
  constexpr double duration = 2.0;
  const Trajectory reference = run_single_floe(exact_at(1.0 / 800), duration);
  const Trajectory finer = run_single_floe(exact_at(1.0 / 1600), duration);
  double e[3];
  const double fractions[3] = {1.0 / 25, 1.0 / 50, 1.0 / 100};
  for (int i = 0; i < 3; ++i)
    e[i] = trajectory_error(run_single_floe(exact_at(fractions[i]), duration), reference, 1.0);
  const double order1 = std::log2(e[0] / e[1]), order2 = std::log2(e[1] / e[2]);
  std::printf("single floe: error %.3g, %.3g, %.3g at Tc/25, /50, /100: order %.2f, %.2f\n", e[0], e[1], e[2], order1,
              order2);
  EXPECT_NEAR(order1, 2.0, 0.35);
  EXPECT_NEAR(order2, 2.0, 0.35);
  const double change = trajectory_error(reference, finer, 1.0);
  std::printf("reference changes by %.3g at half its step\n", change);
  EXPECT_LT(change, 0.05 * e[2]);
}

// the symmetric splitting is second order too, and agrees with walton-braun to its own error
TEST(SingleFloe, SymmetricSplitIsSecondOrder) {
  constexpr double duration = 2.0;
  const Trajectory reference = run_single_floe(exact_at(1.0 / 800), duration);
  Knobs a = exact_at(1.0 / 25), b = exact_at(1.0 / 50);
  a.rotation = b.rotation = RotationScheme::symmetric_split;
  const double ea = trajectory_error(run_single_floe(a, duration), reference, 1.0);
  const double eb = trajectory_error(run_single_floe(b, duration), reference, 1.0);
  EXPECT_NEAR(std::log2(ea / eb), 2.0, 0.35) << ea << " " << eb;
}

// SPEC §2: a collision produces the scene's restitution within 1% at the default step, and
// the error shrinks as the step does
TEST(Collision, HeadOnRestitutionWithinOnePercentAndBetterWithSmallerSteps) {
  Knobs coarse, fine;
  coarse.dt_fraction = 1.0 / 25;
  fine.dt_fraction = 1.0 / 200;
  const double e_default = run_collision(Knobs{}, CollisionKind::rim).restitution;
  const double e_coarse = run_collision(coarse, CollisionKind::rim).restitution;
  const double e_fine = run_collision(fine, CollisionKind::rim).restitution;
  EXPECT_NEAR(e_default, 0.25, 0.0025);
  EXPECT_LT(std::abs(e_fine - 0.25), std::abs(e_coarse - 0.25));
  EXPECT_NEAR(e_fine, 0.25, 0.0005);
}

// a floe landing 1 degree off flat: with the face manifold (default 8 degrees) the whole face
// takes the blow and the centres rebound at the scene's restitution; as a single point at the
// rim (face_angle = 0) part of the blow goes into rocking, and the centres' restitution is off
TEST(Collision, FaceManifoldKeepsANearlyFlatLandingAtTheScenesRestitution) {
  const double manifold = run_collision(Knobs{}, CollisionKind::tilted_face, 1.0).restitution;
  Knobs single;
  single.face_angle = 0.0;
  const double point = run_collision(single, CollisionKind::tilted_face, 1.0).restitution;
  std::printf("1 deg face landing: restitution %.4f (manifold), %.4f (single point)\n", manifold, point);
  // a linear pressure over the slightly tilted face rocks the floe a little (+4% measured);
  // the rim point rocks it three times as much
  EXPECT_NEAR(manifold, 0.25, 0.0125);
  EXPECT_GT(std::abs(point - 0.25), 2.0 * std::abs(manifold - 0.25));
}

// the pile's barrier force converges with the step, and the reference at Tc/800 is converged
TEST(Pile, BarrierForceConvergesWithTheStep) {
  constexpr double duration = 1.0;
  Knobs ref, finer, coarse, mid;
  ref.dt_fraction = 1.0 / 800;
  finer.dt_fraction = 1.0 / 1600;
  coarse.dt_fraction = 1.0 / 25;
  mid.dt_fraction = 1.0 / 100;
  const BarrierForce reference = run_pile(ref, duration);
  double peak = 0.0;
  for (double f : reference.bin_force) peak = std::max(peak, f);
  EXPECT_GT(peak, 100.0) << "the pile never pressed on the barrier";
  const double e_coarse = force_error(run_pile(coarse, duration), reference);
  const double e_mid = force_error(run_pile(mid, duration), reference);
  const double change = force_error(run_pile(finer, duration), reference);
  std::printf("pile: error %.3g at Tc/25, %.3g at Tc/100; reference change %.3g\n", e_coarse, e_mid, change);
  EXPECT_LT(e_mid, e_coarse);
  EXPECT_LT(change, 0.2 * e_mid);
}

// the tables' errors: the two-variable table converges at second order in its resolution, and
// the paper's four-variable table with as many nodes as the default 64 x 64 is far worse (8
// nodes per variable: a node every 0.14 m of depth across a floe 0.167 m thick)
TEST(Evaluators, TwoVariableTableBeatsThePapersFourVariableTableAtEqualNodes) {
  const Trajectory states = run_single_floe(Knobs{}, 2.0);
  const double e16 = evaluator_error_table2(states, {16, 16}, 0.0).error;
  const double e32 = evaluator_error_table2(states, {32, 32}, 0.0).error;
  const double e64 = evaluator_error_table2(states, {64, 64}, 0.0).error;
  const EvaluatorError p8 = evaluator_error_table4(states, {8, 8, 8, 8}, 0.0);
  std::printf("2-variable: %.3g %.3g %.3g (16, 32, 64); 4-variable: %.3g (8^4)\n", e16, e32, e64, p8.error);
  EXPECT_GT(std::log2(e16 / e64) / 2.0, 1.5);
  EXPECT_EQ(p8.nodes, 4096u);
  EXPECT_GT(p8.error, 10.0 * e64);
}

// on its nodes the four-variable table is the exact evaluator: a floe on the crest (surface
// level, inclination 0: the middle node of an odd count), at a node's depth, tilt and azimuth
TEST(Evaluators, FourVariableTableIsExactOnItsNodes) {
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  const double max_inclination = 0.15;
  const Table4Buoyancy table(shape, {9, 7, 5, 5}, max_inclination);
  const ExactBuoyancy exact(shape);
  Wave wave;
  wave.height = 3.5;
  const double depth_range = shape.outer_radius() / std::cos(max_inclination) * 1.0001;
  const double pi = std::numbers::pi;
  int checked = 0;
  for (int i = 1; i < 8; ++i)
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 5; ++k) {
        const double depth = -depth_range + 2.0 * depth_range * i / 8.0;
        const double tilt = 0.5 * pi * j / 6.0, azimuth = pi * k / 4.0;
        const Vec3 axis(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
        const Vec3 centre(0.0, 0.0, wave.elevation(0.0, 0.0) - depth);
        const Quat q = Quat::FromTwoVectors(Vec3::UnitZ(), axis);
        const ForceMoment a = table.evaluate(centre, q, wave, 0.0, 1010.0, 9.81);
        const ForceMoment b = buoyancy_tangent_plane(exact, centre, q, wave, 0.0, 1010.0, 9.81);
        const double scale = 1010.0 * 9.81 * shape.volume;
        EXPECT_LT((a.force - b.force).norm(), 1e-9 * scale) << i << " " << j << " " << k;
        EXPECT_LT((a.moment - b.moment).norm(), 1e-9 * scale * shape.outer_radius()) << i << " " << j << " " << k;
        ++checked;
      }
  EXPECT_EQ(checked, 7 * 7 * 5);
}

TEST(Pareto, KeepsOnlyPointsNotBeatenInTimeAndError) {
  const std::vector<double> t{1.0, 2.0, 3.0, 4.0, 0.5};
  const std::vector<double> e{0.5, 0.6, 0.1, 0.2, 0.9};
  const auto front = pareto_front(t, e);
  ASSERT_EQ(front.size(), 3u);
  EXPECT_EQ(front[0], 4u);
  EXPECT_EQ(front[1], 0u);
  EXPECT_EQ(front[2], 2u);
}

// contact.face_angle: a scene key in [0, 45] degrees, default 8
TEST(FaceAngle, IsASceneKeyWithARange) {
  const std::string base = "[run]\nduration = 1.0\n[floes]\n[[floes.place]]\nposition = [1.0, 1.0, 0.0]\n[contact]\n";
  EXPECT_EQ(parse_scene_text(base, "(t)").contact->face_angle, 8.0);
  EXPECT_EQ(parse_scene_text(base + "face_angle = 0\n", "(t)").contact->face_angle, 0.0);
  try {
    parse_scene_text(base + "face_angle = 60\n", "(t)");
    FAIL() << "face_angle = 60 was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "contact.face_angle")) << e.what();
  }
}

// the command: --quick writes the CSV, the Markdown table and PNG and SVG plots
TEST(StudyCommand, QuickWritesTableCsvAndPlots) {
  TempDir dir("pancake-study");
  const auto out = dir / "study";
  const auto r = run_pancake("study accuracy --quick -o " + shell_quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = read_file(out / "accuracy.csv");
  EXPECT_TRUE(csv.starts_with("knob,problem,setting,error,measure,wall_s,steps,default\n")) << csv.substr(0, 200);
  for (const char* problem : {"single floe", "head-on (rim)", "pile at barrier", "paper scene, energy", "evaluator"})
    EXPECT_TRUE(contains(csv, problem)) << problem;
  EXPECT_TRUE(contains(read_file(out / "accuracy.md"), "| time step |"));
  for (const char* knob : {"time-step", "buoyancy", "rotation", "face"})
    for (const char* ext : {".png", ".svg"}) {
      const auto file = out / (std::string("accuracy-") + knob + ext);
      ASSERT_TRUE(std::filesystem::exists(file)) << file;
      EXPECT_GT(std::filesystem::file_size(file), 1000u) << file;
    }
}

TEST(StudyCommand, BadOutputOrNameIsBadInput) {
  TempDir dir("pancake-study-bad");
  pancake::testing::write_file(dir / "file", "x");
  const auto r = run_pancake("study accuracy --quick -o " + shell_quote(dir / "file"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "not a folder")) << r.output;
  EXPECT_EQ(run_pancake("study precision -o " + shell_quote(dir / "x")).exit_code, 2);
}

}  // namespace
}  // namespace pancake::study
