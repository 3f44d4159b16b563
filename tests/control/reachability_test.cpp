#include "control/reachability.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "config/robot_config.h"
#include "control/control_test_fixtures.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::Degrees;

TEST(ArmReachTest, SumsTheLinkLengths) {
  const SerialArm arm(test::MakeA255ArmOptions());
  EXPECT_NEAR(ArmReach(arm), 0.254 * 3 + 0.05, 1e-12);
}

TEST(CheckDesiredPoseSanityTest, AcceptsTheShippedGoal) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const ReachabilityResult result =
      CheckDesiredPoseSanity(arm, test::ShippedX_EC(), test::ShippedX_EO_desired(), {});
  EXPECT_TRUE(result.reachable) << result.message;
}

TEST(CheckDesiredPoseSanityTest, RefusesATargetBehindTheCameraOrBeyondReach) {
  const SerialArm arm(test::MakeA255ArmOptions());
  Pose behind = test::ShippedX_EO_desired();
  behind.translation().z() = -0.1;
  const ReachabilityResult behind_result =
      CheckDesiredPoseSanity(arm, test::ShippedX_EC(), behind, {});
  EXPECT_FALSE(behind_result.reachable);
  EXPECT_TRUE(Contains(behind_result.message, "depth -0.13 m along the camera axis"));
  EXPECT_TRUE(Contains(behind_result.message, "expected at least 0.05 m in front"));

  Pose far = test::ShippedX_EO_desired();
  far.translation().z() = 1.5;
  const ReachabilityResult far_result = CheckDesiredPoseSanity(arm, test::ShippedX_EC(), far, {});
  EXPECT_FALSE(far_result.reachable);
  EXPECT_TRUE(Contains(far_result.message, "expected at most the arm's reach of 0.812 m"));

  Pose nan = test::ShippedX_EO_desired();
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(CheckDesiredPoseSanity(arm, test::ShippedX_EC(), nan, {}).reachable);
}

TEST(CheckDesiredPoseReachableTest, TheShippedGoalIsReachableAboveThePaperTarget) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const ReachabilityResult result =
      CheckDesiredPoseReachable(arm, test::PaperTableX_BO(), test::ShippedX_EO_desired(),
                                {test::A255HomePosition()}, {});
  ASSERT_TRUE(result.reachable) << result.message;
  EXPECT_TRUE(Contains(result.message, "is reachable at q ="));
  const Pose X_BE = arm.ForwardKinematics(result.q_goal);
  EXPECT_LT((X_BE.translation() - result.X_BE_desired.translation()).norm(), 1e-6);
  // The goal flange points straight down, the camera 0.15 m above the dots' centroid and
  // within 1 cm of it sideways (the image of the dots is centred, not their centroid).
  EXPECT_NEAR(X_BE.linear().col(2).z(), -1.0, 1e-9);
  const Pose X_BC = X_BE * test::ShippedX_EC();
  const Vector3 centroid_B = test::PaperTableX_BO() * Vector3(0.036236, 0.010102, 0.003826);
  EXPECT_NEAR(X_BC.translation().z() - centroid_B.z(), 0.15, 1e-3);
  EXPECT_LT((X_BC.translation() - centroid_B).head<2>().norm(), 0.01);
}

TEST(CheckDesiredPoseReachableTest, RefusesAGoalOutOfReachWithTheResidual) {
  const SerialArm arm(test::MakeA255ArmOptions());
  // Passes the start-up sanity (0.7 m < reach) but needs the flange 0.715 m above the table
  // at 0.36 m out: farther from the shoulder than the arm extends.
  Pose high = test::ShippedX_EO_desired();
  high.translation().z() = 0.7;
  ASSERT_TRUE(CheckDesiredPoseSanity(arm, test::ShippedX_EC(), high, {}).reachable);
  const ReachabilityResult result = CheckDesiredPoseReachable(
      arm, test::PaperTableX_BO(), high, {test::A255HomePosition()}, {});
  EXPECT_FALSE(result.reachable);
  EXPECT_TRUE(Contains(result.message, "is out of the arm's reach: the closest the arm gets is"));
  EXPECT_TRUE(Contains(result.message, "expected at most 2 mm and 1 deg"));
  EXPECT_GT(result.position_error, 0.01);
}

// X_E*O with E* turned by angle about its own x axis (out of the CRS arm's vertical plane at
// home: x_E is radial there), the target where it was.
Pose TiltedGoal(double angle) {
  const Pose tilt = MakePose(RotationFromRpy(Vector3(0.0, 0.0, angle)), Vector3::Zero());
  return tilt.inverse(Eigen::Isometry) * test::ShippedX_EO_desired();
}

TEST(CheckDesiredPoseReachableTest, ReleasesTheRotationAFiveJointArmLacks) {
  const SerialArm arm(test::MakeA255ArmOptions());
  // The flange axis would leave the plane through the waist axis, which this arm cannot do:
  // the flange origin (the servo point by default) is held and what the arm cannot turn is
  // released. Part of the tilt it can make with the flange held (the waist and wrist pitch
  // turn the wrist centre about the flange), so less than the 5 deg is released.
  const Pose tilted = TiltedGoal(Degrees(5));
  const ReachabilityResult result = CheckDesiredPoseReachable(
      arm, test::PaperTableX_BO(), tilted, {test::A255HomePosition()}, {});
  ASSERT_TRUE(result.reachable) << result.message;
  EXPECT_TRUE(Contains(result.message, "deg released about")) << result.message;
  EXPECT_GT(result.released_rotation(), Degrees(1));
  EXPECT_LT(result.released_rotation(), Degrees(5));
  EXPECT_NEAR(result.released_rotation(), result.rotation_error, 1e-12);
  // It is the best the joints can do: no joint step holding the flange turns the rotation left.
  const double before = result.rotation_error;
  for (int i = 0; i < arm.num_joints(); ++i) {
    for (const double step : {-1e-4, 1e-4}) {
      JointVector q = result.q_goal;
      q[i] += step;
      const Pose X_BE = arm.ForwardKinematics(q);
      // A step that moves the flange more than it turns it is not one the goal allows.
      if ((X_BE.translation() - result.X_BE_goal.translation()).norm() > 1e-9) continue;
      EXPECT_GE(Eigen::AngleAxisd(result.X_BE_desired.linear().transpose() * X_BE.linear()).angle(),
                before - 1e-9);
    }
  }
  EXPECT_LT(result.position_error, 1e-8);
  EXPECT_LT((result.X_BE_goal.translation() - result.X_BE_desired.translation()).norm(), 1e-8);
  EXPECT_TRUE(result.X_BE_goal.isApprox(arm.ForwardKinematics(result.q_goal), 1e-12));
}

TEST(CheckDesiredPoseReachableTest, HoldsTheServoPointItIsGiven) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const Pose tilted = TiltedGoal(Degrees(3));
  // The law holds the target's centroid in the camera (pbvs_law.h kTargetPoint): the goal
  // keeps that point where X_EO* puts it, not the flange origin.
  const Vector3 p_EP = tilted * Vector3(0.036236, 0.010102, 0.003826);
  const ReachabilityResult result = CheckDesiredPoseReachable(
      arm, test::PaperTableX_BO(), tilted, {test::A255HomePosition()}, {}, p_EP);
  ASSERT_TRUE(result.reachable) << result.message;
  EXPECT_LT(((result.X_BE_goal * p_EP) - (result.X_BE_desired * p_EP)).norm(), 1e-8);
  EXPECT_GT((result.X_BE_goal.translation() - result.X_BE_desired.translation()).norm(), 1e-3);
  EXPECT_GT(result.released_rotation(), Degrees(0.5));
  EXPECT_LT(result.released_rotation(), Degrees(3));
}

TEST(CheckDesiredPoseReachableTest, RefusesAReleaseBeyondTheOption) {
  const SerialArm arm(test::MakeA255ArmOptions());
  ReachabilityOptions none;
  none.max_released_rotation = 0.0;
  const ReachabilityResult refused = CheckDesiredPoseReachable(
      arm, test::PaperTableX_BO(), TiltedGoal(Degrees(5)), {test::A255HomePosition()}, none);
  EXPECT_FALSE(refused.reachable) << refused.message;
  EXPECT_TRUE(Contains(refused.message, "out of the arm's reach"));
  EXPECT_TRUE(Contains(refused.message, "max_released_rotation")) << refused.message;
  ReachabilityOptions ten;
  ten.max_released_rotation = Degrees(10);
  const ReachabilityResult far = CheckDesiredPoseReachable(
      arm, test::PaperTableX_BO(), TiltedGoal(Degrees(40)), {test::A255HomePosition()}, ten);
  EXPECT_FALSE(far.reachable) << far.message;
  EXPECT_TRUE(Contains(far.message, "a release of at most 10 deg")) << far.message;
}

TEST(CheckDesiredPoseReachableTest, ASixJointArmReleasesNothing) {
  const RobotConfig robot = LoadRobotConfig(PBVS_SOURCE_DIR "/config/robot_ur5e.yaml");
  const SerialArm arm(robot.arm);
  // The target where the shipped goal puts it from home, the goal then tilted 5 deg.
  const Pose X_BO = arm.ForwardKinematics(robot.home_position) * test::ShippedX_EO_desired();
  const ReachabilityResult result =
      CheckDesiredPoseReachable(arm, X_BO, TiltedGoal(Degrees(5)),
                                ReachabilitySeeds(arm, robot.home_position), {});
  ASSERT_TRUE(result.reachable) << result.message;
  EXPECT_LT(result.released_rotation(), 1e-6);
  EXPECT_FALSE(Contains(result.message, "released"));
}

TEST(ReachabilityOptionsTest, RefusesAReleaseOutsideZeroToPi) {
  ReachabilityOptions options;
  options.max_released_rotation = -0.1;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  options.max_released_rotation = 4.0;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
