#include "control/excitation_trajectory.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "control/control_test_fixtures.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

TEST(ExcitationTrajectoryTest, ApproachesSmoothlyThenFollowsTheEllipse) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const Pose X_EC = test::ShippedX_EC();
  const ExcitationOptions options = test::ShippedExcitation();
  const JointVector q_start = test::A255HomePosition();
  ExcitationTrajectory trajectory(arm, X_EC, options, q_start, 0.5);
  EXPECT_GE(trajectory.approach_duration(), options.approach_time);
  EXPECT_TRUE(trajectory.PositionAt(0.0).isApprox(q_start, 1e-12));
  EXPECT_TRUE(trajectory.PositionAt(-1.0).isApprox(q_start, 1e-12));

  // The joint speed stays within 0.5 max_velocity all the way, and the approach ends where
  // the ellipse begins.
  const double dt = 0.01;
  JointVector previous = trajectory.PositionAt(0.0);
  for (double t = dt; t < trajectory.approach_duration() + 2.0 * options.motion.period;
       t += dt) {
    const JointVector q = trajectory.PositionAt(t);
    for (int i = 0; i < 5; ++i) {
      EXPECT_LE(std::abs(q[i] - previous[i]) / dt,
                0.5 * arm.options().joints[i].max_velocity + 1e-6)
          << "joint " << i << " at t = " << t;
    }
    previous = q;
    if (trajectory.on_ellipse(t)) {
      const Pose X_BC = CameraPoseInBase(arm, q, X_EC);
      const Pose expected = options.motion.ViewAt(t - trajectory.approach_duration()).X_BC();
      EXPECT_LT(test::TranslationError(X_BC, expected), 1e-6) << "t = " << t;
      EXPECT_LT(test::RotationError(X_BC, expected), 1e-6) << "t = " << t;
    }
  }
}

TEST(ExcitationTrajectoryTest, SlowsTheApproachToTheVelocityLimit) {
  const SerialArm arm(test::MakeA255ArmOptions());
  ExcitationOptions options = test::ShippedExcitation();
  options.approach_time = 0.0;
  JointVector q_start = test::A255HomePosition();
  q_start[0] = 1.5;  // 1.5 rad of waist to undo at <= 0.1 * 2 rad/s
  ExcitationTrajectory trajectory(arm, test::ShippedX_EC(), options, q_start, 0.1);
  const JointVector q_end = trajectory.PositionAt(trajectory.approach_duration());
  const double distance = std::abs(q_end[0] - q_start[0]);
  EXPECT_NEAR(trajectory.approach_duration(), 0.5 * M_PI * distance / 0.2, 1e-9);
}

TEST(ExcitationTrajectoryTest, FeasibilityCheckAcceptsTheShippedEllipse) {
  const SerialArm arm(test::MakeA255ArmOptions());
  EXPECT_NO_THROW(CheckExcitationFeasible(arm, test::ShippedX_EC(), test::ShippedExcitation(),
                                          test::A255HomePosition(), 0.5, 0.05));
}

TEST(ExcitationTrajectoryTest, FeasibilityCheckRejectsOutOfReachAndTooFastEllipses) {
  const SerialArm arm(test::MakeA255ArmOptions());
  ExcitationOptions far = test::ShippedExcitation();
  far.motion.center_B = Vector3(0.9, 0.0, 0.27);  // beyond the 0.56 m horizontal reach
  ExpectThrowWithMessage<std::runtime_error>(
      [&] {
        CheckExcitationFeasible(arm, test::ShippedX_EC(), far, test::A255HomePosition(), 0.5,
                                0.05);
      },
      {"cannot put the camera", "expected an exact inverse-kinematics solution"});
  ExcitationOptions fast = test::ShippedExcitation();
  fast.motion.period = 0.2;
  ExpectThrowWithMessage<std::runtime_error>(
      [&] {
        CheckExcitationFeasible(arm, test::ShippedX_EC(), fast, test::A255HomePosition(), 0.5,
                                0.05);
      },
      {"excitation ellipse at t =", "rad/s, expected at most", "slow the ellipse"});
}

}  // namespace
}  // namespace pbvs
