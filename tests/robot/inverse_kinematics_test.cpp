#include "robot/inverse_kinematics.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "robot/a255_test_arm.h"
#include "robot/ik_residuals.h"

namespace pbvs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void ExpectInvalidArgumentMentioning(const std::function<void()>& call, const char* fragment) {
  try {
    call();
    ADD_FAILURE() << "expected std::invalid_argument, nothing was thrown";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_NE(message.find("expected"), std::string::npos) << message;
  }
}

JointVector Perturbed(const JointVector& q, double amplitude, std::mt19937* random) {
  std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
  JointVector perturbed = q;
  for (int i = 0; i < q.size(); ++i) perturbed[i] += uniform(*random);
  return perturbed;
}

class InverseKinematicsTest : public ::testing::Test {
 protected:
  SerialArm arm_{test::MakeA255ArmOptions()};
  const Pose X_EC_ =
      MakePose(RotationFromRpy(Vector3(M_PI / 2, 0.05, -0.1)), Vector3(0.0, 0.06, 0.03));
  std::mt19937 random_{5};
};

TEST_F(InverseKinematicsTest, KinematicRoundTripFromPerturbedSeeds) {
  for (int trial = 0; trial < 100; ++trial) {
    const JointVector q_true = test::RandomJointVector(arm_, 0.2, &random_);
    const Pose X_BE_desired = arm_.ForwardKinematics(q_true);
    const JointVector q_seed = Perturbed(q_true, 0.2, &random_);
    const IkResult result = SolveInverseKinematics(arm_, X_BE_desired, q_seed);
    ASSERT_TRUE(result.converged) << "q_true = " << q_true.transpose()
                                  << ", position error " << result.position_error
                                  << ", rotation error " << result.rotation_error;
    EXPECT_LE(result.iterations, 30);
    const Pose X_BE = arm_.ForwardKinematics(result.q);
    EXPECT_LT((X_BE.translation() - X_BE_desired.translation()).norm(), 1e-9);
    EXPECT_LT(RotationAngleBetween(X_BE.linear(), X_BE_desired.linear()), 1e-9);
    EXPECT_NEAR(result.position_error,
                (X_BE.translation() - X_BE_desired.translation()).norm(), 1e-15);
    EXPECT_TRUE(arm_.WithinLimits(result.q));
  }
}

TEST_F(InverseKinematicsTest, KinematicHomePoseFromReadyPose) {
  const JointVector q_home = test::A255HomePosition();
  const IkResult result = SolveInverseKinematics(arm_, arm_.ForwardKinematics(q_home),
                                                 JointVector::Zero(5));
  ASSERT_TRUE(result.converged);
  // The elbow-up branch nearest the seed is the home configuration itself.
  EXPECT_LT((result.q - q_home).norm(), 1e-8);
  EXPECT_EQ(SolveInverseKinematics(arm_, arm_.ForwardKinematics(q_home), q_home).iterations, 0);
}

// z_E must stay in the arm's vertical plane through the waist axis: a flange at
// (0.35, 0, 0.3) pointing along y_B is out of reach for five joints. The answer is then a
// stationary point of the weighted cost.
TEST_F(InverseKinematicsTest, KinematicUnreachablePoseGivesLeastSquaresCompromise) {
  Matrix3 R_BE_desired;
  R_BE_desired << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // columns x_B, -z_B, y_B
  const Pose X_BE_desired = MakePose(R_BE_desired, Vector3(0.35, 0.0, 0.3));
  IkOptions options;
  options.max_iterations = 500;
  const IkResult result =
      SolveInverseKinematics(arm_, X_BE_desired, test::A255HomePosition(), options);
  EXPECT_FALSE(result.converged);
  EXPECT_GT(result.rotation_error, 0.1);
  const IkResidual residual =
      FlangePoseResidual(arm_, X_BE_desired, options.rotation_weight, result.q);
  const Eigen::VectorXd gradient = residual.jacobian.transpose() * residual.value;
  // The compromise is inside the limits, so it is an unconstrained stationary point.
  ASSERT_TRUE(arm_.WithinLimits(result.q, 1e-6));
  EXPECT_LT(gradient.norm(), 1e-8);
}

TEST_F(InverseKinematicsTest, KinematicRespectsJointLimits) {
  // This pose comes from an elbow beyond its limit; the solver must not go there.
  const JointVector q_beyond = test::JointVectorOf({0.2, -1.2, 2.45, -0.6, 0.3});
  ASSERT_FALSE(arm_.WithinLimits(q_beyond));
  const Pose X_BE_desired = arm_.ForwardKinematics(q_beyond);
  const JointVector q_seed = Perturbed(q_beyond, 0.1, &random_);
  const IkResult limited = SolveInverseKinematics(arm_, X_BE_desired, q_seed);
  EXPECT_TRUE(arm_.WithinLimits(limited.q));

  IkOptions unlimited_options;
  unlimited_options.respect_limits = false;
  const IkResult unlimited =
      SolveInverseKinematics(arm_, X_BE_desired, q_seed, unlimited_options);
  EXPECT_TRUE(unlimited.converged);
  EXPECT_LT((unlimited.q - q_beyond).norm(), 1e-8);
}

TEST_F(InverseKinematicsTest, KinematicRejectsBadInput) {
  const Pose X_BE = arm_.ForwardKinematics(test::A255HomePosition());
  ExpectInvalidArgumentMentioning(
      [&] { SolveInverseKinematics(arm_, X_BE, JointVector::Zero(4)); }, "received 4");
  JointVector not_finite = JointVector::Zero(5);
  not_finite[1] = kNaN;
  ExpectInvalidArgumentMentioning([&] { SolveInverseKinematics(arm_, X_BE, not_finite); },
                                  "q[1]");
  IkOptions unlimited;
  unlimited.respect_limits = false;
  ExpectInvalidArgumentMentioning(
      [&] { SolveInverseKinematics(arm_, X_BE, not_finite, unlimited); }, "q[1]");
  ExpectInvalidArgumentMentioning(
      [&] {
        SolveLookAtInverseKinematics(arm_, X_EC_, Vector3(0.3, 0, 0.3), Vector3(0.3, 0, 0),
                                     JointVector::Zero(6));
      },
      "received 6");

  IkOptions bad_options;
  bad_options.rotation_weight = 0.0;
  ExpectInvalidArgumentMentioning(
      [&] { SolveInverseKinematics(arm_, X_BE, JointVector::Zero(5), bad_options); },
      "rotation_weight");
  bad_options = IkOptions();
  bad_options.max_iterations = 0;
  ExpectInvalidArgumentMentioning(
      [&] { SolveInverseKinematics(arm_, X_BE, JointVector::Zero(5), bad_options); },
      "max_iterations");
  bad_options = IkOptions();
  bad_options.position_tolerance = kNaN;
  ExpectInvalidArgumentMentioning(
      [&] { SolveInverseKinematics(arm_, X_BE, JointVector::Zero(5), bad_options); },
      "position_tolerance");

  Pose X_not_rigid = X_BE;
  X_not_rigid.linear() *= 1.1;
  ExpectInvalidArgumentMentioning(
      [&] { SolveInverseKinematics(arm_, X_not_rigid, JointVector::Zero(5)); }, "X_BE_desired");
  ExpectInvalidArgumentMentioning(
      [&] {
        SolveLookAtInverseKinematics(arm_, X_EC_, Vector3(0.3, 0, 0.3), Vector3(0.3, 0, 0.3),
                                     JointVector::Zero(5));
      },
      "look_at_B");
  ExpectInvalidArgumentMentioning(
      [&] {
        SolveLookAtInverseKinematics(arm_, X_EC_, Vector3(0.3, kNaN, 0.3), Vector3(0.3, 0, 0),
                                     JointVector::Zero(5));
      },
      "p_BC_desired");
}

// Distance of point a from the line through p along unit direction u.
double DistanceFromLine(const Vector3& a, const Vector3& p, const Vector3& u) {
  return (a - p).cross(u).norm();
}

void ExpectLooksAt(const IkResult& result, const SerialArm& arm, const Pose& X_EC,
                   const Vector3& p_BC_desired, const Vector3& look_at_B) {
  ASSERT_TRUE(result.converged) << "p_BC* = " << p_BC_desired.transpose() << ", look at "
                                << look_at_B.transpose() << ": position error "
                                << result.position_error << ", rotation error "
                                << result.rotation_error;
  const Pose X_BC = CameraPoseInBase(arm, result.q, X_EC);
  const Vector3 z_C = X_BC.linear().col(2);
  EXPECT_LT((X_BC.translation() - p_BC_desired).norm(), 1e-9);
  EXPECT_LT(DistanceFromLine(look_at_B, X_BC.translation(), z_C), 1e-9);
  EXPECT_GT(z_C.dot(look_at_B - X_BC.translation()), 0.0) << "looking away from the point";
  EXPECT_TRUE(arm.WithinLimits(result.q));
}

// Targets made from reachable camera poses: a camera pose of a random q, and a point on its
// optical axis 0.2-0.6 m ahead. Five constraints on five joints; the camera's roll about
// the axis is whatever the arm ends with.
TEST_F(InverseKinematicsTest, KinematicLookAtPutsOpticalAxisThroughPoint) {
  std::uniform_real_distribution<double> depth(0.2, 0.6);
  for (int trial = 0; trial < 100; ++trial) {
    const JointVector q_true = test::RandomJointVector(arm_, 0.2, &random_);
    const Pose X_BC_true = CameraPoseInBase(arm_, q_true, X_EC_);
    const Vector3 look_at_B = X_BC_true * Vector3(0.0, 0.0, depth(random_));
    const IkResult result =
        SolveLookAtInverseKinematics(arm_, X_EC_, X_BC_true.translation(), look_at_B,
                                     Perturbed(q_true, 0.2, &random_));
    ExpectLooksAt(result, arm_, X_EC_, X_BC_true.translation(), look_at_B);
  }
}

// The use the controller has for it: from home, look at a table point from 0.3 m above
// it, straight down or tilted in the radial plane, with a camera on the wrist roll axis and
// one 0.05 m off it.
TEST_F(InverseKinematicsTest, KinematicLookAtTablePointFromHome) {
  const Pose X_EC_on_axis =
      MakePose(RotationFromRpy(Vector3(M_PI / 2, 0.0, 0.0)), Vector3(0.0, 0.0, 0.02));
  const Pose X_EC_beside_axis =
      MakePose(RotationFromRpy(Vector3(M_PI / 2, 0.0, 0.0)), Vector3(0.05, 0.0, 0.02));
  for (const Pose& X_EC : {X_EC_on_axis, X_EC_beside_axis}) {
    for (const Vector3& look_at_B : {Vector3(0.4, 0.0, 0.0), Vector3(0.35, 0.05, 0.0),
                                     Vector3(0.45, -0.08, 0.0)}) {
      const Vector3 straight_above = look_at_B + Vector3(0.0, 0.0, 0.3);
      ExpectLooksAt(SolveLookAtInverseKinematics(arm_, X_EC, straight_above, look_at_B,
                                                 test::A255HomePosition()),
                    arm_, X_EC, straight_above, look_at_B);
      // 0.05 m nearer the waist axis along the radial direction: a 9.5 deg tilt.
      const Vector3 radial = Vector3(look_at_B.x(), look_at_B.y(), 0.0).normalized();
      const Vector3 tilted = straight_above - 0.05 * radial;
      ExpectLooksAt(SolveLookAtInverseKinematics(arm_, X_EC, tilted, look_at_B,
                                                 test::A255HomePosition()),
                    arm_, X_EC, tilted, look_at_B);
    }
  }
}

// The wrist roll axis always lies in the vertical plane through the waist axis. A camera on
// that axis, looking along it, can therefore only look along lines in such a plane: here
// the line x = 0.33 + t/15, y = 0.05 misses the waist axis and cannot be reached.
TEST_F(InverseKinematicsTest, KinematicLookAtWithCameraOnRollAxisNeedsRadialLine) {
  const Pose X_EC_on_axis =
      MakePose(RotationFromRpy(Vector3(M_PI / 2, 0.0, 0.0)), Vector3(0.0, 0.0, 0.02));
  const Vector3 p_BC_radial(0.33, 0.0, 0.3), look_at_radial(0.35, 0.0, 0.0);
  const IkResult radial = SolveLookAtInverseKinematics(arm_, X_EC_on_axis, p_BC_radial,
                                                       look_at_radial, test::A255HomePosition());
  ExpectLooksAt(radial, arm_, X_EC_on_axis, p_BC_radial, look_at_radial);

  const IkResult off_plane =
      SolveLookAtInverseKinematics(arm_, X_EC_on_axis, Vector3(0.33, 0.05, 0.3),
                                   Vector3(0.35, 0.05, 0.0), test::A255HomePosition());
  EXPECT_FALSE(off_plane.converged);
}

TEST_F(InverseKinematicsTest, KinematicLookAtOutOfReachDoesNotConverge) {
  const IkResult result =
      SolveLookAtInverseKinematics(arm_, X_EC_, Vector3(1.5, 0.0, 0.3), Vector3(2.0, 0.0, 0.0),
                                   test::A255HomePosition());
  EXPECT_FALSE(result.converged);
  EXPECT_GT(result.position_error, 0.5);
  EXPECT_TRUE(arm_.WithinLimits(result.q));
}

}  // namespace
}  // namespace pbvs
