#include "control/reachability.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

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

TEST(CheckDesiredPoseReachableTest, RefusesAnOrientationAFiveJointArmLacks) {
  const SerialArm arm(test::MakeA255ArmOptions());
  // Tilt the goal 30 deg about the flange's x axis out of the arm's vertical plane: the
  // flange axis would leave the plane through the waist axis, which this arm cannot do.
  const Pose tilt = MakePose(RotationFromRpy(Vector3(0.0, 0.0, Degrees(30))), Vector3::Zero());
  const Pose goal = test::ShippedX_EO_desired();
  // X_E*O with E* tilted: rotate E* about its own x, keeping the target where it was.
  const Pose tilted = tilt.inverse(Eigen::Isometry) * goal;
  const ReachabilityResult result = CheckDesiredPoseReachable(
      arm, test::PaperTableX_BO(), tilted, {test::A255HomePosition()}, {});
  EXPECT_FALSE(result.reachable) << result.message;
  EXPECT_TRUE(Contains(result.message, "out of the arm's reach"));
}

}  // namespace
}  // namespace pbvs
