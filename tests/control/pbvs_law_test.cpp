#include "control/pbvs_law.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "control/control_test_fixtures.h"
#include "geometry/roll_pitch_yaw.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::Degrees;
using test::ExpectThrowWithMessage;
using test::NumericalJacobian;
using test::TrueX_EO;

// A goal the arm can reach by construction: the target seen from joint angles q_goal.
JointVector GoalJoints() {
  JointVector q(5);
  q << Degrees(-10), Degrees(-25), Degrees(25), Degrees(0), Degrees(-100);
  return q;
}

TEST(PbvsErrorTest, IsZeroAtTheGoalAndTheFlangeOffsetOtherwise) {
  const Pose X_EO_desired = MakePose(RotationFromRpy(Vector3(M_PI / 2, 0.0, M_PI)),
                                     Vector3(-0.01, 0.009, 0.149));
  const PbvsError at_goal = ComputePbvsError(X_EO_desired, X_EO_desired);
  EXPECT_LT(at_goal.vector().norm(), 1e-12);

  // Move the flange by X_E*E: then X_EO = X_EE* * X_E*O = X_E*E^-1 * X_EO_desired.
  const Pose X_EdE = MakePose(RotationFromRpy(Vector3(0.1, -0.2, 0.3)), Vector3(0.01, -0.02, 0.03));
  const Pose X_EO = X_EdE.inverse(Eigen::Isometry) * X_EO_desired;
  const PbvsError error = ComputePbvsError(X_EO, X_EO_desired);
  EXPECT_TRUE(error.translation.isApprox(Vector3(0.01, -0.02, 0.03), 1e-12));
  const Eigen::AngleAxisd expected(Matrix3(X_EdE.linear()));
  EXPECT_TRUE(error.theta_u.isApprox(expected.angle() * expected.axis(), 1e-12));
  EXPECT_NEAR(error.rotation_norm(), expected.angle(), 1e-12);
  EXPECT_NEAR(error.translation_norm(), std::sqrt(0.0014), 1e-12);
}

TEST(FlangeJacobianTest, MatchesFiniteDifferencesOfTheFlangeTwistInE) {
  const SerialArm arm(test::MakeA255ArmOptions());
  std::mt19937 random(7);
  for (int trial = 0; trial < 5; ++trial) {
    const JointVector q = test::RandomJointVector(arm, 0.3, &random);
    const Pose X_BE = arm.ForwardKinematics(q);
    // Twist of E in E from a small joint change: v = R_EB dp_BE, w from R_BE^T R_BE(q + dq).
    const auto twist = [&](const Eigen::VectorXd& q_other) -> Eigen::VectorXd {
      const Pose X_BE_other = arm.ForwardKinematics(q_other);
      const Eigen::AngleAxisd dR(Matrix3(X_BE.linear().transpose() * X_BE_other.linear()));
      Eigen::VectorXd V(6);
      V << X_BE.linear().transpose() * (X_BE_other.translation() - X_BE.translation()),
          dR.angle() * dR.axis();
      return V;
    };
    const Eigen::MatrixXd numeric = NumericalJacobian(twist, q, 1e-6);
    const ArmJacobian eJe = FlangeJacobian(arm, q);
    EXPECT_LT((numeric - eJe).cwiseAbs().maxCoeff(), 1e-7) << "q = " << q.transpose();
  }
}

TEST(PbvsLawTest, TaskJacobianIsTheDerivativeOfTheErrorWithRespectToTheJoints) {
  // d e / d q = L * cVe * eJe with cVe = I: ViSP's interaction matrix for cdMc / cdRc and
  // our Jacobian rotated into E must agree with differentiating e(q) numerically.
  const SerialArm arm(test::MakeA255ArmOptions());
  const Pose X_BO = test::PaperTableX_BO();
  const Pose X_EO_desired = TrueX_EO(arm, GoalJoints(), X_BO);
  PbvsLaw law(PbvsGain::Constant(1.0));
  std::mt19937 random(3);
  for (int trial = 0; trial < 5; ++trial) {
    JointVector q = GoalJoints();
    for (int i = 0; i < 5; ++i) q[i] += std::uniform_real_distribution<double>(-0.4, 0.4)(random);
    const auto error_at = [&](const Eigen::VectorXd& q_other) -> Eigen::VectorXd {
      return ComputePbvsError(TrueX_EO(arm, q_other, X_BO), X_EO_desired).vector();
    };
    const Eigen::MatrixXd numeric = NumericalJacobian(error_at, q, 1e-6);
    const PbvsStep step = law.Compute(TrueX_EO(arm, q, X_BO), X_EO_desired,
                                      FlangeJacobian(arm, q));
    EXPECT_LT((numeric - step.task_jacobian).cwiseAbs().maxCoeff(), 1e-6)
        << "numeric\n" << numeric << "\nL eJe\n" << step.task_jacobian;
    // vpServo's error is ours.
    EXPECT_LT((step.error - error_at(q)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(PbvsLawTest, VelocityIsMinusGainTimesPseudoInverseTimesError) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const Pose X_BO = test::PaperTableX_BO();
  const Pose X_EO_desired = TrueX_EO(arm, GoalJoints(), X_BO);
  JointVector q = GoalJoints();
  q[1] += 0.2;
  q[4] -= 0.3;
  PbvsLaw law(PbvsGain::Constant(0.7));
  const PbvsStep step = law.Compute(TrueX_EO(arm, q, X_BO), X_EO_desired, FlangeJacobian(arm, q));
  const Eigen::MatrixXd J_pinv =
      step.task_jacobian.completeOrthogonalDecomposition().pseudoInverse();
  const JointVector expected = -0.7 * J_pinv * step.error;
  EXPECT_LT((step.q_dot - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_DOUBLE_EQ(step.gain, 0.7);
  // The rotation part of L for the translation feature is R_E*E (ViSP, cdMc).
  const Pose X_EdE = DesiredToCurrentFlange(TrueX_EO(arm, q, X_BO), X_EO_desired);
  EXPECT_LT((step.interaction.topLeftCorner<3, 3>() - X_EdE.linear()).cwiseAbs().maxCoeff(),
            1e-12);
  const Matrix3 zero_block = step.interaction.topRightCorner<3, 3>();
  EXPECT_LT(zero_block.cwiseAbs().maxCoeff(), 1e-15);
}

TEST(PbvsLawTest, AdaptiveGainFollowsViSPsFormulaOnTheJointStep) {
  PbvsGain gain;
  gain.at_zero = 2.0;
  gain.at_infinity = 0.5;
  gain.slope_at_zero = 10.0;
  EXPECT_DOUBLE_EQ(gain.Evaluate(0.0), 2.0);
  EXPECT_NEAR(gain.Evaluate(1e3), 0.5, 1e-12);
  const SerialArm arm(test::MakeA255ArmOptions());
  const Pose X_BO = test::PaperTableX_BO();
  const Pose X_EO_desired = TrueX_EO(arm, GoalJoints(), X_BO);
  JointVector q = GoalJoints();
  q[2] += 0.05;
  PbvsLaw law(gain);
  const PbvsStep step = law.Compute(TrueX_EO(arm, q, X_BO), X_EO_desired, FlangeJacobian(arm, q));
  const Eigen::MatrixXd J_pinv =
      step.task_jacobian.completeOrthogonalDecomposition().pseudoInverse();
  const JointVector unit_step = J_pinv * step.error;
  EXPECT_NEAR(step.gain, gain.Evaluate(unit_step.cwiseAbs().maxCoeff()), 1e-12);
  EXPECT_LT((step.q_dot + step.gain * unit_step).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(PbvsLawTest, ClosedLoopKinematicArmConvergesToTheGoal) {
  // A kinematic arm q += q_dot dt at 30 Hz, fed the true X_EO: the loop must reach the goal
  // within 0.5 mm and 0.5 deg from tens of centimetres and degrees away.
  const SerialArm arm(test::MakeA255ArmOptions());
  const Pose X_BO = test::PaperTableX_BO();
  const Pose X_EO_desired = TrueX_EO(arm, GoalJoints(), X_BO);
  JointVector q(5);
  q << Degrees(-4), Degrees(-40), Degrees(10), Degrees(30), Degrees(-70);
  const PbvsError start = ComputePbvsError(TrueX_EO(arm, q, X_BO), X_EO_desired);
  ASSERT_GT(start.translation_norm(), 0.05);
  ASSERT_GT(start.rotation_norm(), Degrees(15));
  PbvsGain gain;
  gain.at_zero = 1.2;
  gain.at_infinity = 0.4;
  gain.slope_at_zero = 10.0;
  PbvsLaw law(gain);
  const double dt = 1.0 / 30.0;
  double last_translation = start.translation_norm();
  for (int k = 0; k < 30 * 30; ++k) {
    const PbvsStep step = law.Compute(TrueX_EO(arm, q, X_BO), X_EO_desired,
                                      FlangeJacobian(arm, q));
    ASSERT_TRUE(step.q_dot.allFinite());
    q += step.q_dot * dt;
    last_translation = step.error.head<3>().norm();
  }
  const PbvsError end = ComputePbvsError(TrueX_EO(arm, q, X_BO), X_EO_desired);
  EXPECT_LT(end.translation_norm(), 0.0005) << "start " << start.translation_norm() << " m";
  EXPECT_LT(end.rotation_norm(), Degrees(0.5));
  EXPECT_LT(last_translation, 0.0005);
}

TEST(PbvsLawTest, RejectsInvalidInputsAndGains) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const JointVector q = GoalJoints();
  PbvsLaw law(PbvsGain::Constant(1.0));
  Pose bad = Pose::Identity();
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { law.Compute(bad, Pose::Identity(), FlangeJacobian(arm, q)); },
      {"X_EO", "expected finite numbers"});
  ArmJacobian J = FlangeJacobian(arm, q);
  J(2, 3) = std::numeric_limits<double>::infinity();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { law.Compute(Pose::Identity(), Pose::Identity(), J); }, {"eJe", "NaN or infinity"});
  PbvsGain gain;
  gain.at_zero = 0.1;
  gain.at_infinity = 0.4;
  ExpectThrowWithMessage<std::invalid_argument>([&] { PbvsLaw bad_law(gain); },
                                                {"at_zero", ">= at_infinity"});
  ExpectThrowWithMessage<std::invalid_argument>([&] { PbvsLaw bad_law(PbvsGain::Constant(0.0)); },
                                                {"at_infinity", "> 0"});
}

}  // namespace
}  // namespace pbvs
