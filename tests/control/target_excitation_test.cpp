#include "control/target_excitation.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "control/control_test_fixtures.h"
#include "test_support/paper_target.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::Contains;
using test::Degrees;

constexpr double kTick = 0.02;  // s, the controller's command period

// The paper's target where the estimate puts it: its true pose (planning only needs an
// estimate; the tests give it the truth).
ExcitationTarget PaperTargetAt(const Pose& X_BO) {
  ExcitationTarget target;
  target.X_BO = X_BO;
  target.points_O = test::PaperPointsO();
  target.labels = {1, 2, 3, 4, 5};
  target.dot_radii = {0.003, 0.0035, 0.0055, 0.004, 0.0045};
  return target;
}

Eigen::Matrix2Xd ProjectTarget(const SerialArm& arm, const JointVector& q,
                               const ExcitationTarget& target) {
  const PinholeCamera camera{CameraIntrinsics()};
  const Pose X_CO = (arm.ForwardKinematics(q) * test::ShippedX_EC()).inverse() * target.X_BO;
  Eigen::Matrix2Xd uv(2, target.points_O.cols());
  for (int j = 0; j < target.points_O.cols(); ++j) {
    uv.col(j) = camera.Project(X_CO * Vector3(target.points_O.col(j)));
  }
  return uv;
}

class TargetExcitationTest : public ::testing::Test {
 protected:
  TargetExcitation Make(const TargetExcitationOptions& options = {}) const {
    return TargetExcitation(arm_, test::ShippedX_EC(), CameraIntrinsics(), options, 0.5, 0.05);
  }
  const SerialArm arm_{test::MakeA255ArmOptions()};
};

TEST(ConeGeometryTest, ScaleZeroIsOnTheAxisAndTheScaleTurnsTheLineOfSightByHalfTheParallax) {
  ConeGeometry cone;
  cone.centre_B = Vector3(0.3, -0.1, 0.02);
  cone.axis_B = Vector3(0.0, 0.0, 1.0);
  cone.across_u_B = Vector3(1.0, 0.0, 0.0);
  cone.across_v_B = cone.axis_B.cross(cone.across_u_B);
  cone.depth = 0.25;
  const Eigen::Vector2d alpha(Degrees(12.0), Degrees(8.0));
  EXPECT_LT((cone.CameraPosition(1.3, Eigen::Vector2d::Zero(), alpha) -
             (cone.centre_B + 0.25 * cone.axis_B)).norm(), 1e-15);
  for (const double phase : {0.0, M_PI / 2, M_PI, 1.5 * M_PI}) {
    const Vector3 p = cone.CameraPosition(phase, Eigen::Vector2d(1.0, 1.0), alpha);
    const Vector3 line = p - cone.centre_B;
    EXPECT_NEAR(line.norm(), 0.25, 1e-12);  // at the depth
    const double angle = std::acos(line.normalized().dot(cone.axis_B));
    const double expected = std::abs(std::cos(phase)) > 0.5 ? alpha.x() : alpha.y();
    EXPECT_NEAR(angle, expected, 1e-12) << "phase " << phase;
  }
  // Half a period apart, the views see the centre from 2 alpha apart.
  const Vector3 a = cone.CameraPosition(0.0, Eigen::Vector2d(1.0, 1.0), alpha) - cone.centre_B;
  const Vector3 b = cone.CameraPosition(M_PI, Eigen::Vector2d(1.0, 1.0), alpha) - cone.centre_B;
  EXPECT_NEAR(std::acos(a.normalized().dot(b.normalized())), 2.0 * alpha.x(), 1e-12);
}

TEST_F(TargetExcitationTest, PlansAroundTheTargetAndKeepsItInViewWithinTheLimits) {
  TargetExcitation excitation = Make();
  const ExcitationTarget target = PaperTargetAt(test::PaperTableX_BO());
  const JointVector home = test::A255HomePosition();
  const ExcitationPlanReport report = excitation.Start(home, target);
  ASSERT_TRUE(report.feasible) << report.message;
  EXPECT_TRUE(Contains(report.message, "cone around the target centre")) << report.message;
  EXPECT_GT(report.scale.minCoeff(), 0.0);
  // Two periods at the command rate: every feature inside by the margin, every joint within
  // its limits and speed, the amplitude at the plan by the end of the ramp.
  const CameraIntrinsics k;
  JointVector q_previous = home;
  for (int tick = 1; tick <= static_cast<int>(2 * 4.0 / kTick); ++tick) {
    const JointVector q = excitation.Step(kTick);
    ASSERT_TRUE(arm_.WithinLimits(q, 0.05)) << "tick " << tick;
    for (int i = 0; i < arm_.num_joints(); ++i) {
      ASSERT_LE(std::abs(q[i] - q_previous[i]) / kTick,
                0.5 * arm_.options().joints[i].max_velocity * 1.05)
          << "joint " << i << " tick " << tick;
    }
    const Eigen::Matrix2Xd uv = ProjectTarget(arm_, q, target);
    for (int j = 0; j < uv.cols(); ++j) {
      ASSERT_GT(uv(0, j), 0.0);
      ASSERT_LT(uv(0, j), k.width);
      ASSERT_GT(uv(1, j), 0.0);
      ASSERT_LT(uv(1, j), k.height);
    }
    q_previous = q;
  }
  EXPECT_LT((excitation.scale() - report.scale).cwiseAbs().maxCoeff(), 1e-12);
  // The views half a period apart are seen from directions up to the planned parallax apart.
  EXPECT_NEAR(excitation.parallax_now().x(), report.scale.x() * Degrees(24.0), 1e-12);
}

TEST_F(TargetExcitationTest, StartsByCentringATargetSeenNearTheImageEdge) {
  // The target 5 cm to the side of the home view's centre: the motion first brings it over
  // (a small parallax, so that the cone does not move it off again).
  TargetExcitationOptions options;
  options.parallax = Eigen::Vector2d(Degrees(1.0), Degrees(1.0));
  TargetExcitation excitation = Make(options);
  Pose X_BO = test::PaperTableX_BO();
  X_BO.translation() += Vector3(0.0, -0.05, 0.0);
  const ExcitationTarget target = PaperTargetAt(X_BO);
  const JointVector home = test::A255HomePosition();
  const Eigen::Vector2d centroid_at_home = ProjectTarget(arm_, home, target).rowwise().mean();
  ASSERT_GT((centroid_at_home - Eigen::Vector2d(320, 240)).norm(), 100.0);
  ASSERT_TRUE(excitation.Start(home, target).feasible);
  JointVector q;
  for (int tick = 0; tick < 100; ++tick) q = excitation.Step(kTick);
  const Eigen::Vector2d centroid = ProjectTarget(arm_, q, target).rowwise().mean();
  EXPECT_LT((centroid - Eigen::Vector2d(320, 240)).norm(), 20.0) << centroid.transpose();
}

TEST_F(TargetExcitationTest, ShrinksAParallaxTheImageCannotHoldAndSaysWhy) {
  TargetExcitationOptions options;
  options.parallax = Eigen::Vector2d(Degrees(70.0), Degrees(70.0));
  TargetExcitation excitation = Make(options);
  const ExcitationPlanReport report =
      excitation.Start(test::A255HomePosition(), PaperTargetAt(test::PaperTableX_BO()));
  ASSERT_TRUE(report.feasible) << report.message;
  EXPECT_LT(report.scale.minCoeff(), 1.0);
  EXPECT_TRUE(Contains(report.message, "shrunk from 70.0 x 70.0 deg")) << report.message;
}

TEST_F(TargetExcitationTest, RefusesWhenNoAmplitudeFitsAndNamesTheFeature) {
  TargetExcitationOptions options;
  options.image_margin_px = 200.0;  // no feature can be 200 px inside a 480 px tall image
  TargetExcitation excitation = Make(options);
  const ExcitationPlanReport report =
      excitation.Start(test::A255HomePosition(), PaperTargetAt(test::PaperTableX_BO()));
  EXPECT_FALSE(report.feasible);
  EXPECT_FALSE(excitation.started());
  EXPECT_TRUE(Contains(report.message, "no feasible excitation")) << report.message;
  EXPECT_TRUE(Contains(report.message, "would leave the image")) << report.message;
  test::ExpectThrowWithMessage<std::logic_error>([&] { excitation.Step(kTick); },
                                                 {"Step before a feasible Start"});
}

TEST_F(TargetExcitationTest, AReplannedCentreIsFollowedAtTheCentreSpeed) {
  TargetExcitation excitation = Make();
  ExcitationTarget target = PaperTargetAt(test::PaperTableX_BO());
  ASSERT_TRUE(excitation.Start(test::A255HomePosition(), target).feasible);
  const Vector3 before = excitation.cone().centre_B;
  target.X_BO.translation() += Vector3(0.01, 0.0, 0.0);
  ASSERT_TRUE(excitation.Replan(target).feasible);
  excitation.Step(0.1);
  EXPECT_NEAR((excitation.cone().centre_B - before).norm(), 0.02 * 0.1, 1e-12);
  for (int tick = 0; tick < 50; ++tick) excitation.Step(kTick);
  EXPECT_LT((excitation.cone().centre_B - (before + Vector3(0.01, 0.0, 0.0))).norm(), 1e-12);
}

TEST_F(TargetExcitationTest, RejectsBadOptionsAndTargets) {
  TargetExcitationOptions options;
  options.parallax.x() = 0.0;
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { Make(options); },
                                                      {"parallax", "expected angles in (0, 180)"});
  options = TargetExcitationOptions();
  options.min_scale = 1.5;
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { Make(options); }, {"min_scale"});
  TargetExcitation excitation = Make();
  ExcitationTarget target = PaperTargetAt(test::PaperTableX_BO());
  target.labels.pop_back();
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { excitation.Start(test::A255HomePosition(), target); }, {"one label"});
}

}  // namespace
}  // namespace pbvs
