// The face manifold and its hand-over to the single point, through the contact stage: the
// forces and torques of a contact are minus the gradient of its elastic energy, checked by
// central differences in every configuration the blend has.
#include "core/face_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "core/contacts.hpp"
#include "core/floe_shape.hpp"

namespace pancake {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double k_n = 167e3;
const double face_cos = std::cos(8.0 * pi / 180.0);

struct Evaluation {
  double energy = 0.0;
  std::vector<Vec3> force, torque;
  ContactStepStats stats;
};

struct Pose {
  Vec3 x;
  Quat q;
};

// elastic contact only: no dashpot, no tangential spring, floes at rest
Evaluation evaluate(const std::vector<Pose>& poses, std::optional<double> wall) {
  const FloeShape shape = make_floe_shape(1.0, 0.167, 900.0);
  ContactLaw law;
  law.stiffness_n = k_n;
  MassModel mass{shape.mass, shape.mass, shape.inertia};
  FloeArrays f;
  for (std::size_t i = 0; i < poses.size(); ++i)
    f.push_back(static_cast<std::uint32_t>(i), poses[i].x, poses[i].q, Vec3::Zero(), Vec3::Zero(), false);
  ContactStage stage(law, shape, mass, 100.0, wall, face_cos);
  stage.find_contacts(f);
  const std::vector<Vec3> zero(poses.size(), Vec3::Zero());
  stage.apply_forces(f, zero, zero, 1e-4);
  return {stage.stats().elastic_energy, f.force, f.torque, stage.stats()};
}

Quat tilt(double degrees, const Vec3& about) {
  return Quat(Eigen::AngleAxisd(degrees * pi / 180.0, about.normalized()));
}

// -dE/dq by central differences for each floe's 3 translations and 3 world-frame turns,
// against the stage's forces and torques
void expect_gradient(const std::vector<Pose>& poses, std::optional<double> wall, const char* what) {
  const Evaluation e = evaluate(poses, wall);
  ASSERT_GT(e.energy, 0.0) << what;
  const double h = 1e-7;
  // the energy is C1 (max(0, delta)^2, smoothstep shares): central differences err by O(h k)
  const double tol = 2e-6 * k_n;
  for (std::size_t j = 0; j < poses.size(); ++j) {
    for (int d = 0; d < 3; ++d) {
      std::vector<Pose> plus = poses, minus = poses;
      plus[j].x[d] += h;
      minus[j].x[d] -= h;
      const double numeric = -(evaluate(plus, wall).energy - evaluate(minus, wall).energy) / (2 * h);
      EXPECT_NEAR(e.force[j][d], numeric, tol) << what << ": floe " << j << " force " << d;
      plus = poses;
      minus = poses;
      const Vec3 axis = Vec3::Unit(d);
      plus[j].q = Quat(Eigen::AngleAxisd(h, axis)) * poses[j].q;
      minus[j].q = Quat(Eigen::AngleAxisd(-h, axis)) * poses[j].q;
      const double turn = -(evaluate(plus, wall).energy - evaluate(minus, wall).energy) / (2 * h);
      EXPECT_NEAR(e.torque[j][d], turn, tol) << what << ": floe " << j << " torque " << d;
    }
  }
}

TEST(FaceQuadrature, HasTheDisksAreaCentroidAndSecondMoments) {
  const FaceQuadrature& q = face_quadrature();
  double w = 0, x = 0, y = 0, xx = 0, yy = 0, xy = 0;
  for (int i = 0; i < FaceQuadrature::count; ++i) {
    EXPECT_GT(q.weight[i], 0.0);
    EXPECT_LE(std::hypot(q.x[i], q.y[i]), 1.0 + 1e-15);
    w += q.weight[i];
    x += q.weight[i] * q.x[i];
    y += q.weight[i] * q.y[i];
    xx += q.weight[i] * q.x[i] * q.x[i];
    yy += q.weight[i] * q.y[i] * q.y[i];
    xy += q.weight[i] * q.x[i] * q.y[i];
  }
  EXPECT_NEAR(w, 1.0, 1e-15);
  EXPECT_NEAR(x, 0.0, 1e-15);
  EXPECT_NEAR(y, 0.0, 1e-15);
  // the unit disk: int x^2 dA / area = 1/4
  EXPECT_NEAR(xx, 0.25, 1e-15);
  EXPECT_NEAR(yy, 0.25, 1e-15);
  EXPECT_NEAR(xy, 0.0, 1e-15);
}

TEST(FaceContact, FlatStackHasTheStiffnessOfOneContact) {
  const double gap = 0.16, overlap = 0.167 - gap;
  for (const Quat& qb : {Quat::Identity(), tilt(180.0, Vec3::UnitX()), tilt(37.0, Vec3::UnitZ())}) {
    const Evaluation e = evaluate({{{10, 50, 0}, Quat::Identity()}, {{10, 50, gap}, qb}}, std::nullopt);
    EXPECT_NEAR(e.force[1].z(), k_n * overlap, 1e-9 * k_n * overlap);
    EXPECT_NEAR(e.force[1].head<2>().norm(), 0.0, 1e-9 * k_n * overlap);
    EXPECT_NEAR((e.force[0] + e.force[1]).norm(), 0.0, 1e-9);
    EXPECT_NEAR(e.torque[1].norm(), 0.0, 1e-9);
    EXPECT_NEAR(e.energy, 0.5 * k_n * overlap * overlap, 1e-9 * e.energy);
    EXPECT_EQ(e.stats.contacts, 1u);
  }
}

TEST(FaceContact, TiltedStackIsTurnedBackFlat) {
  // b lies on a tilted 2 degrees about y: the springs under its low side push harder
  const Evaluation e =
      evaluate({{{10, 50, 0}, Quat::Identity()}, {{10, 50, 0.16}, tilt(2.0, Vec3::UnitY())}}, std::nullopt);
  EXPECT_LT(e.torque[1].y(), 0.0);
  // the pair's forces and moments balance (angular momentum is kept)
  const Vec3 moment = e.torque[0] + e.torque[1] + Vec3(10, 50, 0.16).cross(e.force[1]) + Vec3(10, 50, 0).cross(e.force[0]);
  EXPECT_NEAR(moment.norm(), 0.0, 1e-8 * k_n);
}

TEST(FaceContact, ForcesAreTheGradientOfTheEnergy) {
  const Quat flat = Quat::Identity();
  const Vec3 about(1.0, 0.5, 0.0);
  // b above a: face manifold alone (2 degrees, offset 0.2 m)
  expect_gradient({{{10, 50, 0}, flat}, {{10.2, 50.1, 0.158}, tilt(2.0, about)}}, std::nullopt, "face");
  // handing over by the angle (6 degrees, between 4 and 8)
  expect_gradient({{{10, 50, 0}, flat}, {{10.1, 50.0, 0.185}, tilt(6.0, about)}}, std::nullopt, "turned");
  // handing over by the lateral offset (0.71 m of the 0.833 m where the faces part)
  expect_gradient({{{10, 50, 0}, flat}, {{10.6, 50.37, 0.155}, tilt(1.0, about)}}, std::nullopt, "offset");
  // both, with a tilted under floe
  expect_gradient({{{10, 50, 0}, tilt(3.0, Vec3::UnitY())}, {{10.6, 50.3, 0.16}, tilt(-4.0, about)}},
                  std::nullopt, "turned and offset");
  // b under a (the sides swap), flipped over
  expect_gradient({{{10, 50, 0.158}, tilt(181.0, about)}, {{10.2, 50.1, 0}, flat}}, std::nullopt, "under");
  // faces near vertical, where the upper floe's points hand over to the lower's
  const Quat standing = tilt(80.0, Vec3::UnitY());
  const Vec3 across = standing * Vec3::UnitZ();
  expect_gradient({{{10, 50, 0}, standing}, {Vec3(10, 50.05, 0) + 0.158 * across, tilt(2.0, about) * standing}},
                  std::nullopt, "standing");
  // the single point alone (20 degrees), as a control
  expect_gradient({{{10, 50, 0}, flat}, {{10.1, 50.0, 0.30}, tilt(20.0, about)}}, std::nullopt, "rim");
  // against the wall: flat-ish, and handing over
  const Quat facing = Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX());
  expect_gradient({{{19.93, 50, 0}, tilt(2.0, Vec3::UnitZ()) * facing}}, 20.0, "wall face");
  expect_gradient({{{19.90, 50, 0}, tilt(6.0, Vec3(0, 1, 1)) * facing}}, 20.0, "wall turned");
}

TEST(FaceContact, CoresPassingThroughAreFlagged) {
  // coplanar and overlapping: the faces' points lie in each other's core disks
  const Evaluation e = evaluate({{{10, 50, 0}, Quat::Identity()}, {{10.2, 50, 0}, Quat::Identity()}}, std::nullopt);
  EXPECT_GE(e.stats.interpenetrations, 1u);
  // stacked, not through
  const Evaluation s = evaluate({{{10, 50, 0}, Quat::Identity()}, {{10.2, 50, 0.16}, Quat::Identity()}}, std::nullopt);
  EXPECT_EQ(s.stats.interpenetrations, 0u);
}

}  // namespace
}  // namespace pancake
