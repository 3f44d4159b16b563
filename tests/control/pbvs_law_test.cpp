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

// The law the controller runs: the camera as the servo frame, the target's centroid as the
// translation feature, translation first.
PbvsLawOptions CameraCentroidOptions(double align = 0.0) {
  PbvsLawOptions options;
  options.gain = PbvsGain::Constant(1.0);
  options.priority = PbvsPriority::kTranslationFirst;
  options.X_ES = test::ShippedX_EC();
  options.translation = PbvsTranslationFeature::kTargetPoint;
  options.align_before_approach = align;
  return options;
}

const Vector3 kCentroid_O(0.0362, 0.0101, 0.0038);  // m, the paper target's, roughly

TEST(PbvsLawTest, TargetPointFeatureInTheCameraHasTheDerivativeItsJacobianSays) {
  // e = [p_CP - p_C*P; theta*u(R_C*C)] with C the camera: L * cVe * eJe against numerical
  // differences of e(q).
  const SerialArm arm(test::MakeA255ArmOptions());
  const Pose X_BO = test::PaperTableX_BO();
  const Pose X_EO_desired = TrueX_EO(arm, GoalJoints(), X_BO);
  const Pose X_CE = test::ShippedX_EC().inverse();
  PbvsLaw law(CameraCentroidOptions());
  const auto error_at = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
    const Pose X_EO = TrueX_EO(arm, q, X_BO);
    Eigen::VectorXd e(6);
    e.head<3>() = X_CE * X_EO * kCentroid_O - X_CE * X_EO_desired * kCentroid_O;
    const Pose X_CdC = X_CE * DesiredToCurrentFlange(X_EO, X_EO_desired) * test::ShippedX_EC();
    const Eigen::AngleAxisd theta_u(X_CdC.linear());
    e.tail<3>() = theta_u.angle() * theta_u.axis();
    return e;
  };
  std::mt19937 random(5);
  for (int trial = 0; trial < 5; ++trial) {
    JointVector q = GoalJoints();
    for (int i = 0; i < 5; ++i) q[i] += std::uniform_real_distribution<double>(-0.3, 0.3)(random);
    const PbvsStep step =
        law.Compute(TrueX_EO(arm, q, X_BO), X_EO_desired, FlangeJacobian(arm, q), kCentroid_O);
    EXPECT_LT((step.error - error_at(q)).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::MatrixXd numeric = NumericalJacobian(error_at, q, 1e-6);
    EXPECT_LT((numeric - step.task_jacobian).cwiseAbs().maxCoeff(), 1e-6)
        << "numeric\n" << numeric << "\nL cVe eJe\n" << step.task_jacobian;
  }
}

TEST(PbvsLawTest, TranslationFirstTakesTheTranslationOutExactlyAndSaysWhatItCannotTurn) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const Pose X_BO = test::PaperTableX_BO();
  JointVector q = GoalJoints();
  q[0] += 0.1;
  q[2] -= 0.1;
  const Pose X_EO = TrueX_EO(arm, q, X_BO);
  // A goal tilted 2 deg about the flange's x axis: a rotation the five joints lack together
  // with the translation.
  Pose X_EO_desired = TrueX_EO(arm, GoalJoints(), X_BO);
  X_EO_desired = MakePose(Eigen::AngleAxisd(Degrees(2.0), Vector3::UnitX()).toRotationMatrix(),
                          Vector3::Zero()) * X_EO_desired;
  PbvsLaw law(CameraCentroidOptions());
  const PbvsStep step = law.Compute(X_EO, X_EO_desired, FlangeJacobian(arm, q), kCentroid_O);
  // The translation rows of the step are exactly -lambda e_t.
  const Eigen::Vector3d moved = step.task_jacobian.topRows<3>() * step.q_dot;
  EXPECT_LT((moved + step.gain * step.error.head<3>()).norm(), 1e-9);
  // Run to rest (a kinematic arm): the translation goes to zero, the rotation to the part the
  // arm cannot turn, which the step then says it cannot take out.
  const auto settle = [&](const Pose& goal) {
    JointVector q_run = q;
    PbvsStep last;
    for (int k = 0; k < 400; ++k) {
      last = law.Compute(TrueX_EO(arm, q_run, X_BO), goal, FlangeJacobian(arm, q_run),
                         kCentroid_O);
      q_run += 0.05 * last.q_dot;
    }
    return last;
  };
  const PbvsStep tilted = settle(X_EO_desired);
  EXPECT_LT(tilted.error.head<3>().norm(), 1e-9);
  EXPECT_LT(tilted.q_dot.norm(), 1e-9);
  EXPECT_GT(tilted.error.tail<3>().norm(), Degrees(0.2));  // of the 2 deg tilt
  EXPECT_LT(((tilted.error - tilted.reducible_error) - tilted.error).norm(), 1e-9);
  // On a goal the arm reaches, nothing is left over.
  const PbvsStep exact = settle(TrueX_EO(arm, GoalJoints(), X_BO));
  EXPECT_LT(exact.error.norm(), 1e-9);
  EXPECT_LT((exact.error - exact.reducible_error).norm(), 1e-9);
}

TEST(PbvsLawTest, AlignBeforeApproachKeepsTheTargetPointAtItsDistanceWhileTurning) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const Pose X_BO = test::PaperTableX_BO();
  JointVector q = GoalJoints();
  q[4] += Degrees(60);  // 60 deg about the wrist roll
  q[2] += 0.2;          // and farther away
  const Pose X_EO = TrueX_EO(arm, q, X_BO);
  const Pose X_EO_desired = TrueX_EO(arm, GoalJoints(), X_BO);
  const Pose X_CE = test::ShippedX_EC().inverse();
  const Vector3 p_CP = X_CE * X_EO * kCentroid_O;
  const Vector3 p_CdP = X_CE * X_EO_desired * kCentroid_O;
  ASSERT_GT(std::abs(p_CP.norm() - p_CdP.norm()), 0.01);
  PbvsLaw aligning(CameraCentroidOptions(Degrees(10.0)));
  const PbvsStep step = aligning.Compute(X_EO, X_EO_desired, FlangeJacobian(arm, q), kCentroid_O);
  // The desired point is the goal's direction at the current distance.
  const Vector3 desired = p_CdP * (p_CP.norm() / p_CdP.norm());
  EXPECT_LT((step.error.head<3>() - (p_CP - desired)).norm(), 1e-12);
  // Within 10 deg of the goal orientation the law is the plain one: the target 2 cm farther
  // along the optical axis and turned 5 deg about it.
  PbvsLaw plain(CameraCentroidOptions());
  const Pose X_CdO = X_CE * X_EO_desired;
  const Pose X_CO_near =
      MakePose(Eigen::AngleAxisd(Degrees(5.0), Vector3::UnitZ()).toRotationMatrix(),
               Vector3(0.0, 0.0, 0.02)) * X_CdO;
  const Pose X_EO_near = test::ShippedX_EC() * X_CO_near;
  const ArmJacobian eJe = FlangeJacobian(arm, GoalJoints());
  const PbvsStep a = aligning.Compute(X_EO_near, X_EO_desired, eJe, kCentroid_O);
  const PbvsStep b = plain.Compute(X_EO_near, X_EO_desired, eJe, kCentroid_O);
  EXPECT_LT((a.q_dot - b.q_dot).norm(), 1e-12);
}

TEST(PbvsLawTest, RejectsInvalidInputsAndGains) {
  const SerialArm arm(test::MakeA255ArmOptions());
  const JointVector q = GoalJoints();
  PbvsLaw law(PbvsGain::Constant(1.0));
  Pose bad = Pose::Identity();
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { law.Compute(bad, Pose::Identity(), FlangeJacobian(arm, q)); },
      {"X_EO", "expected a finite pose"});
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
  PbvsLawOptions options = CameraCentroidOptions(-1.0);
  ExpectThrowWithMessage<std::invalid_argument>([&] { PbvsLaw bad_law(options); },
                                                {"align_before_approach", ">= 0 rad"});
  PbvsLaw centroid(CameraCentroidOptions());
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] {
        centroid.Compute(Pose::Identity(), Pose::Identity(), FlangeJacobian(arm, q),
                         Vector3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
      },
      {"p_OP", "finite"});
}

}  // namespace
}  // namespace pbvs
