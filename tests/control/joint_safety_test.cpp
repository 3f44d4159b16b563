#include "control/joint_safety.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "robot/a255_test_arm.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::Degrees;
using test::ExpectThrowWithMessage;
using test::JointVectorOf;

// config/robot.yaml: max_velocity 2, 2, 2, 2.5, 3 rad/s.
TEST(ScaleToVelocityLimitsTest, LeavesSlowVelocitiesAlone) {
  const SerialArm arm(test::MakeA255ArmOptions());
  JointVector q_dot = JointVectorOf({0.5, -0.9, 0.2, 1.2, -1.4});
  const JointVector before = q_dot;
  EXPECT_DOUBLE_EQ(ScaleToVelocityLimits(arm, 0.5, &q_dot), 1.0);
  EXPECT_EQ(q_dot, before);
}

TEST(ScaleToVelocityLimitsTest, ScalesEveryJointByTheWorstRatioKeepingTheDirection) {
  const SerialArm arm(test::MakeA255ArmOptions());
  // Limits at factor 0.5: 1, 1, 1, 1.25, 1.5 rad/s. Worst ratio: joint 4, 3 / 1.5 = 2.
  JointVector q_dot = JointVectorOf({0.5, -1.5, 0.2, 1.0, -3.0});
  const JointVector before = q_dot;
  const double scale = ScaleToVelocityLimits(arm, 0.5, &q_dot);
  EXPECT_DOUBLE_EQ(scale, 0.5);
  EXPECT_TRUE(q_dot.isApprox(0.5 * before));
  for (int i = 0; i < 5; ++i) {
    EXPECT_LE(std::abs(q_dot[i]), 0.5 * arm.options().joints[i].max_velocity + 1e-12);
  }
  EXPECT_NEAR(std::abs(q_dot[4]), 1.5, 1e-12);  // the worst joint ends exactly at its limit
}

TEST(ScaleToVelocityLimitsTest, RejectsNaNWrongSizeAndBadFactor) {
  const SerialArm arm(test::MakeA255ArmOptions());
  JointVector nan = JointVector::Zero(5);
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  ExpectThrowWithMessage<std::invalid_argument>([&] { ScaleToVelocityLimits(arm, 0.5, &nan); },
                                                {"q_dot", "NaN"});
  JointVector short_vector = JointVector::Zero(4);
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { ScaleToVelocityLimits(arm, 0.5, &short_vector); }, {"expected 5", "received 4"});
  JointVector ok = JointVector::Zero(5);
  ExpectThrowWithMessage<std::invalid_argument>([&] { ScaleToVelocityLimits(arm, 1.5, &ok); },
                                                {"(0, 1]", "1.5"});
}

TEST(StepBaseTest, IsTheLastCommandWithinTheToleranceOfTheMeasurement) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const JointVector measured = JointVectorOf({0.1, 0.2, 0.3, 0.4, 0.5});
  const JointVector command = JointVectorOf({0.10004, 0.19996, 0.35, 0.4, 0.0});
  const JointVector base = StepBase(arm, measured, command, 0.001);
  EXPECT_NEAR(base[0], 0.10004, 1e-15);  // within a count: the command
  EXPECT_NEAR(base[1], 0.19996, 1e-15);
  EXPECT_NEAR(base[2], 0.301, 1e-15);    // lagging arm: no farther than the tolerance
  EXPECT_NEAR(base[3], 0.4, 1e-15);
  EXPECT_NEAR(base[4], 0.499, 1e-15);
  EXPECT_EQ(StepBase(arm, measured, command, 0.0), measured);
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { StepBase(arm, measured, command, -1.0); }, {"tolerance", ">= 0"});
}

TEST(StepWithinLimitsTest, StepsAndClampsInsideTheMargin) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const JointVector q = JointVectorOf({0.0, Degrees(105), 0.0, 0.0, 0.0});
  const JointVector q_dot = JointVectorOf({1.0, 1.0, -1.0, 0.0, 0.0});
  const JointVector next = StepWithinLimits(arm, q, q_dot, 0.1, 0.05);
  EXPECT_NEAR(next[0], 0.1, 1e-15);
  EXPECT_NEAR(next[1], Degrees(110) - 0.05, 1e-15);  // clamped at the shoulder limit - margin
  EXPECT_NEAR(next[2], -0.1, 1e-15);
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { StepWithinLimits(arm, q, q_dot, -0.1, 0.05); }, {"dt", ">= 0"});
}

}  // namespace
}  // namespace pbvs
