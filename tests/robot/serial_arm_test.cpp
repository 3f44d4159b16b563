#include "robot/serial_arm.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "robot/a255_test_arm.h"

namespace pbvs {
namespace {

using test::Degrees;
using test::JointVectorOf;
using test::kForearm;
using test::kShoulderHeight;
using test::kUpperArm;
using test::kWristToFlange;
using test::MakeA255ArmOptions;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Matrix3 RotationFromColumns(const Vector3& x, const Vector3& y, const Vector3& z) {
  Matrix3 R;
  R << x, y, z;
  return R;
}

Vector3 VeeOfSkewPart(const Matrix3& W) {
  return 0.5 * Vector3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
}

Matrix3 ExpSo3(const Vector3& w) {
  const double angle = w.norm();
  if (angle == 0.0) return Matrix3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Runs `call` and checks that it throws std::invalid_argument with all of `fragments` in
// its message.
template <typename Call>
void ExpectInvalidArgument(const Call& call, std::initializer_list<const char*> fragments) {
  try {
    call();
    ADD_FAILURE() << "expected std::invalid_argument, nothing was thrown";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    for (const char* fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message '" << message << "' lacks '" << fragment << "'";
    }
  }
}

void ExpectPoseNear(const Pose& actual, const Vector3& p_expected, const Matrix3& R_expected,
                    double tolerance) {
  EXPECT_LT((actual.translation() - p_expected).norm(), tolerance)
      << "p = " << actual.translation().transpose() << ", expected " << p_expected.transpose();
  EXPECT_LT((actual.linear() - R_expected).norm(), tolerance)
      << "R =\n" << actual.linear() << "\nexpected\n" << R_expected;
}

class SerialArmTest : public ::testing::Test {
 protected:
  SerialArm arm_{MakeA255ArmOptions()};
  const Vector3 x_ = Vector3::UnitX(), y_ = Vector3::UnitY(), z_ = Vector3::UnitZ();
};

TEST_F(SerialArmTest, ArmFromConfigIsValid) {
  EXPECT_NO_THROW(MakeA255ArmOptions().Validate());
  EXPECT_EQ(arm_.num_joints(), 5);
  EXPECT_EQ(arm_.options().joints[2].name, "elbow");
}

TEST_F(SerialArmTest, ArmValidateNamesJointFieldAndValues) {
  SerialArmOptions options = MakeA255ArmOptions();
  options.joints[2].max_velocity = -1.0;
  ExpectInvalidArgument([&] { options.Validate(); },
                        {"joint 'elbow'", "max_velocity", "expected", "received -1"});
  ExpectInvalidArgument([&] { SerialArm arm(options); }, {"joint 'elbow'", "max_velocity"});

  options = MakeA255ArmOptions();
  options.joints[1].a = kNaN;
  ExpectInvalidArgument([&] { options.Validate(); }, {"joint 'shoulder'", ": a:", "expected"});

  options = MakeA255ArmOptions();
  options.joints[3].min_position = 1.0;
  options.joints[3].max_position = 0.5;
  ExpectInvalidArgument([&] { options.Validate(); },
                        {"joint 'wrist_pitch'", "max_position", "expected", "received 0.5"});

  options = MakeA255ArmOptions();
  options.joints[4].name = "waist";
  ExpectInvalidArgument([&] { options.Validate(); }, {"joint 'waist'", "unique", "received"});

  options = MakeA255ArmOptions();
  options.joints[0].name.clear();
  ExpectInvalidArgument([&] { options.Validate(); }, {"joint 0", "name", "expected"});

  options = MakeA255ArmOptions();
  options.joints.clear();
  ExpectInvalidArgument([&] { options.Validate(); }, {"joints", "expected", "received 0"});

  options = MakeA255ArmOptions();
  options.X_B0.linear() *= 2.0;
  ExpectInvalidArgument([&] { options.Validate(); }, {"X_B0", "expected"});

  options = MakeA255ArmOptions();
  options.X_NE.translation().x() = kNaN;
  ExpectInvalidArgument([&] { options.Validate(); }, {"X_NE", "expected"});
}

// q = 0 is the A255's ready pose: upper arm up, forearm forward, flange pointing down.
TEST_F(SerialArmTest, ArmForwardKinematicsReadyPose) {
  const Vector3 p_expected(kForearm, 0.0, kShoulderHeight + kUpperArm - kWristToFlange);
  ExpectPoseNear(arm_.ForwardKinematics(JointVector::Zero(5)), p_expected,
                 RotationFromColumns(x_, -y_, -z_), 1e-15);
}

TEST_F(SerialArmTest, ArmForwardKinematicsWaistTurnsAboutBaseZ) {
  const Vector3 p_expected(0.0, kForearm, kShoulderHeight + kUpperArm - kWristToFlange);
  ExpectPoseNear(arm_.ForwardKinematics(JointVectorOf({M_PI / 2, 0, 0, 0, 0})), p_expected,
                 RotationFromColumns(y_, x_, -z_), 1e-15);
}

TEST_F(SerialArmTest, ArmForwardKinematicsWristRollTurnsAboutFlangeZ) {
  const Vector3 p_expected(kForearm, 0.0, kShoulderHeight + kUpperArm - kWristToFlange);
  ExpectPoseNear(arm_.ForwardKinematics(JointVectorOf({0, 0, 0, 0, M_PI / 2})), p_expected,
                 RotationFromColumns(-y_, -x_, -z_), 1e-15);
}

TEST_F(SerialArmTest, ArmForwardKinematicsStraightUp) {
  const Vector3 p_expected(0.0, 0.0, kShoulderHeight + kUpperArm + kForearm + kWristToFlange);
  ExpectPoseNear(arm_.ForwardKinematics(JointVectorOf({0, 0, M_PI / 2, M_PI / 2, 0})),
                 p_expected, RotationFromColumns(-x_, -y_, z_), 1e-15);
}

TEST_F(SerialArmTest, ArmForwardKinematicsStretchedForward) {
  const Vector3 p_expected(kUpperArm + kForearm, 0.0, kShoulderHeight - kWristToFlange);
  ExpectPoseNear(arm_.ForwardKinematics(JointVectorOf({0, -M_PI / 2, M_PI / 2, 0, 0})),
                 p_expected, RotationFromColumns(x_, -y_, -z_), 1e-15);
}

// Home: upper arm 55 deg above horizontal, forearm 25 deg below, flange straight down.
TEST_F(SerialArmTest, ArmForwardKinematicsHome) {
  const Vector3 p_expected(
      kUpperArm * std::cos(Degrees(55)) + kForearm * std::cos(Degrees(25)), 0.0,
      kShoulderHeight + kUpperArm * std::sin(Degrees(55)) - kForearm * std::sin(Degrees(25)) -
          kWristToFlange);
  const Pose X_BE = arm_.ForwardKinematics(test::A255HomePosition());
  ExpectPoseNear(X_BE, p_expected, RotationFromColumns(x_, -y_, -z_), 1e-15);
  EXPECT_NEAR(X_BE.translation().x(), 0.37589, 1e-5);
  EXPECT_NEAR(X_BE.translation().z(), 0.30472, 1e-5);
}

TEST_F(SerialArmTest, ArmForwardKinematicsComposesBaseAndFlangeOffsets) {
  SerialArmOptions options = MakeA255ArmOptions();
  options.X_B0 = MakePose(RotationFromRpy(Vector3(0.3, -0.2, 0.1)), Vector3(0.1, -0.2, 0.05));
  options.X_NE = MakePose(RotationFromRpy(Vector3(-0.5, 0.4, 1.0)), Vector3(0.01, 0.02, 0.1));
  const SerialArm offset_arm(options);
  const JointVector q = JointVectorOf({0.3, -0.4, 0.5, 0.2, -1.0});
  const Pose X_expected = options.X_B0 * arm_.ForwardKinematics(q) * options.X_NE;
  const Pose X_BE = offset_arm.ForwardKinematics(q);
  ExpectPoseNear(X_BE, X_expected.translation(), X_expected.linear(), 1e-14);
}

TEST_F(SerialArmTest, ArmCameraPoseInBaseAppendsHandEye) {
  const Pose X_EC = MakePose(RotationFromRpy(Vector3(M_PI / 2, 0.0, 0.1)), Vector3(0, 0.05, 0));
  const JointVector q = test::A255HomePosition();
  const Pose X_expected = arm_.ForwardKinematics(q) * X_EC;
  ExpectPoseNear(CameraPoseInBase(arm_, q, X_EC), X_expected.translation(), X_expected.linear(),
                 1e-15);
}

// Central differences: v_i = dp/dq_i and w_i = vee(dR/dq_i R^T).
ArmJacobian FiniteDifferenceJacobian(const SerialArm& arm, const JointVector& q) {
  constexpr double kStep = 1e-6;
  ArmJacobian J(6, arm.num_joints());
  const Matrix3 R = arm.ForwardKinematics(q).linear();
  for (int i = 0; i < arm.num_joints(); ++i) {
    JointVector q_plus = q, q_minus = q;
    q_plus[i] += kStep;
    q_minus[i] -= kStep;
    const Pose X_plus = arm.ForwardKinematics(q_plus), X_minus = arm.ForwardKinematics(q_minus);
    J.block<3, 1>(0, i) = (X_plus.translation() - X_minus.translation()) / (2 * kStep);
    const Matrix3 dR = (X_plus.linear() - X_minus.linear()) / (2 * kStep);
    J.block<3, 1>(3, i) = VeeOfSkewPart(dR * R.transpose());
  }
  return J;
}

TEST_F(SerialArmTest, ArmJacobianMatchesFiniteDifferences) {
  SerialArmOptions options = MakeA255ArmOptions();
  options.X_B0 = MakePose(RotationFromRpy(Vector3(0.3, -0.2, 0.1)), Vector3(0.1, -0.2, 0.05));
  options.X_NE = MakePose(RotationFromRpy(Vector3(-0.5, 0.4, 1.0)), Vector3(0.01, 0.02, 0.1));
  const SerialArm offset_arm(options);
  std::mt19937 random(7);
  for (const SerialArm* arm : {static_cast<const SerialArm*>(&arm_), &offset_arm}) {
    for (int trial = 0; trial < 50; ++trial) {
      const JointVector q = test::RandomJointVector(*arm, 0.0, &random);
      const ArmJacobian J = arm->Jacobian(q);
      ASSERT_EQ(J.cols(), 5);
      EXPECT_LT((J - FiniteDifferenceJacobian(*arm, q)).cwiseAbs().maxCoeff(), 1e-6)
          << "q = " << q.transpose();
    }
  }
}

TEST_F(SerialArmTest, ArmJacobianWaistColumnIsBaseZ) {
  const ArmJacobian J = arm_.Jacobian(JointVectorOf({0.2, -0.3, 0.4, 0.1, 0.5}));
  EXPECT_LT((J.block<3, 1>(3, 0) - z_).norm(), 1e-15);
  const Vector3 p_BE = arm_.ForwardKinematics(JointVectorOf({0.2, -0.3, 0.4, 0.1, 0.5}))
                           .translation();
  EXPECT_LT((J.block<3, 1>(0, 0) - z_.cross(p_BE)).norm(), 1e-15);
}

// Integrating the Jacobian's twist along a joint path (midpoint rule, exact SO(3) update)
// must land on the forward kinematics of the path's end.
TEST_F(SerialArmTest, ArmIntegratedJacobianMatchesForwardKinematics) {
  std::mt19937 random(11);
  constexpr int kSteps = 8000;
  for (int trial = 0; trial < 5; ++trial) {
    const JointVector q_start = test::RandomJointVector(arm_, 0.5, &random);
    const JointVector q_end = test::RandomJointVector(arm_, 0.5, &random);
    const JointVector q_rate = q_end - q_start;  // rad per unit path time
    const double dt = 1.0 / kSteps;
    const Pose X_start = arm_.ForwardKinematics(q_start);
    Vector3 p_BE = X_start.translation();
    Matrix3 R_BE = X_start.linear();
    for (int step = 0; step < kSteps; ++step) {
      const JointVector q_mid = q_start + (step + 0.5) * dt * q_rate;
      const Eigen::Matrix<double, 6, 1> V = arm_.Jacobian(q_mid) * q_rate;
      p_BE += V.head<3>() * dt;
      R_BE = ExpSo3(V.tail<3>() * dt) * R_BE;
    }
    const Pose X_end = arm_.ForwardKinematics(q_end);
    EXPECT_LT((p_BE - X_end.translation()).norm(), 1e-6);
    EXPECT_LT(RotationAngleBetween(R_BE, X_end.linear()), 1e-6);
  }
}

TEST_F(SerialArmTest, ArmRejectsBadJointVectors) {
  const JointVector too_short = JointVector::Zero(4);
  JointVector not_finite = JointVector::Zero(5);
  not_finite[3] = kNaN;
  JointVector infinite = JointVector::Zero(5);
  infinite[0] = std::numeric_limits<double>::infinity();
  ExpectInvalidArgument([&] { arm_.ForwardKinematics(too_short); },
                        {"expected 5", "received 4"});
  ExpectInvalidArgument([&] { arm_.Jacobian(too_short); }, {"expected 5", "received 4"});
  ExpectInvalidArgument([&] { arm_.WithinLimits(too_short); }, {"expected 5"});
  ExpectInvalidArgument([&] { arm_.ClampToLimits(too_short); }, {"expected 5"});
  ExpectInvalidArgument([&] { arm_.ForwardKinematics(not_finite); },
                        {"q[3]", "wrist_pitch", "expected", "nan"});
  ExpectInvalidArgument([&] { arm_.Jacobian(not_finite); }, {"q[3]", "expected"});
  ExpectInvalidArgument([&] { arm_.ForwardKinematics(infinite); }, {"q[0]", "expected", "inf"});
  ExpectInvalidArgument([&] { arm_.ClampToLimits(not_finite); }, {"q[3]", "expected"});
  ExpectInvalidArgument([&] { CameraPoseInBase(arm_, too_short, Pose::Identity()); },
                        {"expected 5"});
}

TEST_F(SerialArmTest, ArmWithinLimits) {
  EXPECT_TRUE(arm_.WithinLimits(test::A255HomePosition()));
  EXPECT_TRUE(arm_.WithinLimits(test::A255HomePosition(), 0.1));
  const double shoulder_max = Degrees(110);
  const JointVector at_limit = JointVectorOf({0, shoulder_max, 0, 0, 0});
  EXPECT_TRUE(arm_.WithinLimits(at_limit));
  EXPECT_FALSE(arm_.WithinLimits(at_limit, 0.01));
  EXPECT_FALSE(arm_.WithinLimits(JointVectorOf({0, 0, -Degrees(131), 0, 0})));
  EXPECT_FALSE(arm_.WithinLimits(JointVectorOf({Degrees(176), 0, 0, 0, 0})));
  ExpectInvalidArgument([&] { arm_.WithinLimits(at_limit, kNaN); }, {"margin", "expected"});
}

TEST_F(SerialArmTest, ArmClampToLimits) {
  const JointVector q = JointVectorOf({4.0, -3.0, 0.5, 2.0, -10.0});
  const JointVector clamped = arm_.ClampToLimits(q);
  const JointVector expected =
      JointVectorOf({Degrees(175), -Degrees(110), 0.5, Degrees(110), -Degrees(180)});
  EXPECT_LT((clamped - expected).norm(), 1e-15);
  EXPECT_TRUE(arm_.WithinLimits(clamped));

  const JointVector clamped_with_margin = arm_.ClampToLimits(q, 0.1);
  EXPECT_NEAR(clamped_with_margin[0], Degrees(175) - 0.1, 1e-15);
  EXPECT_NEAR(clamped_with_margin[1], -Degrees(110) + 0.1, 1e-15);
  EXPECT_EQ(clamped_with_margin[2], 0.5);
  EXPECT_TRUE(arm_.WithinLimits(clamped_with_margin, 0.1));

  // A margin wider than half the range leaves only the middle of the range.
  const JointVector clamped_to_middle = arm_.ClampToLimits(q, 10.0);
  EXPECT_LT(clamped_to_middle.norm(), 1e-15);
  ExpectInvalidArgument([&] { arm_.ClampToLimits(q, kNaN); }, {"margin", "expected"});
}

}  // namespace
}  // namespace pbvs
