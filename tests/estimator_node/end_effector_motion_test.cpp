#include "estimator_node/end_effector_motion.h"

#include <cmath>
#include <optional>
#include <stdexcept>

#include <gtest/gtest.h>

#include "robot/a255_test_arm.h"

namespace pbvs {
namespace {

// Joints accelerating from home, sampled at 100 Hz for 0.2 s.
JointVector JointsAt(double t) {
  const JointVector v = test::JointVectorOf({0.3, -0.2, 0.4, 0.1, -0.5});
  const JointVector a = test::JointVectorOf({-2.0, 1.0, 3.0, 0.0, 1.5});
  return test::A255HomePosition() + v * t + 0.5 * a * t * t;
}

JointHistory History(int num_samples) {
  JointHistory history(5, {});
  for (int k = 0; k < num_samples; ++k) history.Add(10000 * k, JointsAt(0.01 * k));
  return history;
}

TEST(EndEffectorMotionTest, IsTheForwardKinematicsOfTheJointsOneHorizonAhead) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const JointHistory history = History(21);
  const int64_t now = 195000;
  const double dt = 1.0 / 30.0;
  const std::optional<Pose> X_EpredEnow =
      PredictEndEffectorMotion(arm, history, JointsAt(0.195), now, dt, 0.05);
  ASSERT_TRUE(X_EpredEnow.has_value());
  // The joints move on a quadratic, which the fit holds exactly.
  const Pose expected = arm.ForwardKinematics(JointsAt(0.195 + dt)).inverse() *
                        arm.ForwardKinematics(JointsAt(0.195));
  EXPECT_LT((X_EpredEnow->matrix() - expected.matrix()).norm(), 1e-6);
  EXPECT_GT((X_EpredEnow->matrix() - Pose::Identity().matrix()).norm(), 1e-3);  // it moves
}

TEST(EndEffectorMotionTest, TooFewSamplesOrNoHorizonGiveNothing) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const JointVector q = JointsAt(0.01);
  EXPECT_FALSE(PredictEndEffectorMotion(arm, History(0), q, 10000, 0.033, 0.05).has_value());
  EXPECT_FALSE(PredictEndEffectorMotion(arm, History(2), q, 10000, 0.033, 0.05).has_value());
  EXPECT_FALSE(PredictEndEffectorMotion(arm, History(21), q, 10000, 0.0, 0.05).has_value());
  EXPECT_FALSE(
      PredictEndEffectorMotion(arm, History(21), q, 10000, std::nan(""), 0.05).has_value());
  EXPECT_FALSE(PredictEndEffectorMotion(arm, History(21), q, 10000, 0.033, 0.0).has_value());
  EXPECT_THROW(PredictEndEffectorMotion(arm, History(21), JointVector::Zero(3), 0, 0.033, 0.05),
               std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
