#include "robot/ik_residuals.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "robot/a255_test_arm.h"

namespace pbvs {
namespace {

using ResidualAt = std::function<IkResidual(const JointVector&)>;

IkResidualJacobian FiniteDifferenceJacobian(const ResidualAt& residual_at, const JointVector& q) {
  constexpr double kStep = 1e-6;
  IkResidualJacobian J(6, q.size());
  for (int i = 0; i < q.size(); ++i) {
    JointVector q_plus = q, q_minus = q;
    q_plus[i] += kStep;
    q_minus[i] -= kStep;
    J.col(i) = (residual_at(q_plus).value - residual_at(q_minus).value) / (2 * kStep);
  }
  return J;
}

class IkResidualsTest : public ::testing::Test {
 protected:
  SerialArm arm_{test::MakeA255ArmOptions()};
  // A camera beside the flange, looking roughly along z_E.
  const Pose X_EC_ =
      MakePose(RotationFromRpy(Vector3(M_PI / 2, 0.05, -0.1)), Vector3(0.0, 0.06, 0.03));
  std::mt19937 random_{3};
};

TEST_F(IkResidualsTest, KinematicFlangePoseResidualJacobianMatchesFiniteDifferences) {
  for (int trial = 0; trial < 50; ++trial) {
    // Far-apart configurations give rotation errors up to near pi, where J_l^-1 matters.
    const Pose X_BE_desired =
        arm_.ForwardKinematics(test::RandomJointVector(arm_, 0.0, &random_));
    const JointVector q = test::RandomJointVector(arm_, 0.0, &random_);
    const auto residual_at = [&](const JointVector& q_at) {
      return FlangePoseResidual(arm_, X_BE_desired, 0.1, q_at);
    };
    const IkResidual residual = residual_at(q);
    EXPECT_LT((residual.jacobian - FiniteDifferenceJacobian(residual_at, q)).cwiseAbs().maxCoeff(),
              1e-6)
        << "rotation error " << residual.rotation_error;
  }
}

TEST_F(IkResidualsTest, KinematicFlangePoseResidualValues) {
  const JointVector q = test::A255HomePosition();
  const Pose X_BE = arm_.ForwardKinematics(q);
  const IkResidual at_target = FlangePoseResidual(arm_, X_BE, 0.1, q);
  EXPECT_LT(at_target.value.norm(), 1e-15);

  const Vector3 offset(0.01, -0.02, 0.03);
  const double angle = 0.2;
  Pose X_BE_desired = X_BE;
  X_BE_desired.translation() += offset;
  X_BE_desired.linear() = Eigen::AngleAxisd(angle, Vector3::UnitZ()) * X_BE.linear();
  const IkResidual residual = FlangePoseResidual(arm_, X_BE_desired, 0.5, q);
  EXPECT_LT((residual.value.head<3>() + offset).norm(), 1e-15);
  EXPECT_LT((residual.value.tail<3>() - 0.5 * angle * -Vector3::UnitZ()).norm(), 1e-14);
  EXPECT_NEAR(residual.position_error, offset.norm(), 1e-15);
  EXPECT_NEAR(residual.rotation_error, angle, 1e-14);
}

TEST_F(IkResidualsTest, KinematicLookAtResidualJacobianMatchesFiniteDifferences) {
  std::uniform_real_distribution<double> uniform(-0.3, 0.3);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3 p_BC_desired(0.35 + uniform(random_), uniform(random_), 0.35 + uniform(random_));
    const Vector3 look_at_B(0.4 + uniform(random_), uniform(random_), 0.0);
    const JointVector q = test::RandomJointVector(arm_, 0.0, &random_);
    const auto residual_at = [&](const JointVector& q_at) {
      return LookAtResidual(arm_, X_EC_, p_BC_desired, look_at_B, 0.2, q_at);
    };
    const IkResidual residual = residual_at(q);
    EXPECT_LT((residual.jacobian - FiniteDifferenceJacobian(residual_at, q)).cwiseAbs().maxCoeff(),
              1e-6);
  }
}

TEST_F(IkResidualsTest, KinematicLookAtResidualValues) {
  const JointVector q = test::A255HomePosition();
  const Pose X_BC = CameraPoseInBase(arm_, q, X_EC_);
  const Vector3 z_C = X_BC.linear().col(2);
  // A point on the optical axis: zero residual. A point 90 deg off it: error pi/2.
  const Vector3 on_axis = X_BC.translation() + 0.4 * z_C;
  const IkResidual aligned = LookAtResidual(arm_, X_EC_, X_BC.translation(), on_axis, 0.1, q);
  EXPECT_LT(aligned.value.norm(), 1e-15);
  EXPECT_LT(aligned.rotation_error, 1e-15);
  const Vector3 sideways = X_BC.translation() + 0.4 * X_BC.linear().col(0);
  const IkResidual off = LookAtResidual(arm_, X_EC_, X_BC.translation(), sideways, 0.1, q);
  EXPECT_NEAR(off.rotation_error, M_PI / 2, 1e-14);
  // Looking directly away is the worst case, not a false zero as with z_C x u.
  const Vector3 behind = X_BC.translation() - 0.4 * z_C;
  const IkResidual away = LookAtResidual(arm_, X_EC_, X_BC.translation(), behind, 0.1, q);
  EXPECT_NEAR(away.rotation_error, M_PI, 1e-7);
  EXPECT_NEAR(away.value.tail<3>().norm(), 0.2, 1e-14);
}

TEST_F(IkResidualsTest, KinematicLookAtResidualThrowsAtTheLookAtPoint) {
  const JointVector q = test::A255HomePosition();
  const Vector3 p_BC = CameraPoseInBase(arm_, q, X_EC_).translation();
  EXPECT_THROW(LookAtResidual(arm_, X_EC_, p_BC, p_BC, 0.1, q), std::domain_error);
}

}  // namespace
}  // namespace pbvs
