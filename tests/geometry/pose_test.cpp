#include "geometry/pose.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

TEST(MakePoseTest, MapsPointsAsMonogramNotationSays) {
  const Matrix3 R_AB = RotationFromRpy(Vector3(0.1, 0.2, 0.3));
  const Vector3 p_AB(1.0, -2.0, 0.5);
  const Pose X_AB = MakePose(R_AB, p_AB);
  const Vector3 p_B(0.3, 0.4, -0.2);
  EXPECT_TRUE((X_AB * p_B).isApprox(R_AB * p_B + p_AB, 1e-15));
  EXPECT_TRUE((X_AB * Vector3::Zero()).isApprox(p_AB));
  EXPECT_EQ(X_AB.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(PoseVectorTest, PoseFromVectorUsesThePapersLayout) {
  PoseVector W;
  W << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
  const Pose X = PoseFromVector(W);
  EXPECT_TRUE(X.translation().isApprox(Vector3(0.1, -0.2, 0.3)));
  EXPECT_TRUE(X.linear().isApprox(RotationFromRpy(Vector3(0.4, -0.5, 0.6)), 1e-15));
}

TEST(PoseVectorTest, RoundTripsRandomPoseVectors) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> position(-2.0, 2.0);
  std::uniform_real_distribution<double> angle(-M_PI + 1e-6, M_PI - 1e-6);
  std::uniform_real_distribution<double> pitch(-1.5, 1.5);
  for (int i = 0; i < 500; ++i) {
    PoseVector W;
    W << position(rng), position(rng), position(rng), angle(rng), pitch(rng), angle(rng);
    const PoseVector recovered = PoseVectorFromPose(PoseFromVector(W));
    EXPECT_LT((recovered - W).norm(), 1e-10) << W.transpose() << " -> " << recovered.transpose();
  }
}

TEST(PoseVectorTest, RoundTripsRandomPoses) {
  std::mt19937 rng(2);
  for (int i = 0; i < 500; ++i) {
    const Pose X = test::RandomPose(&rng);
    const Pose recovered = PoseFromVector(PoseVectorFromPose(X));
    EXPECT_LT((recovered.matrix() - X.matrix()).norm(), 1e-12);
  }
}

TEST(RotationAngleBetweenTest, GivesTheGeodesicAngle) {
  const Matrix3 R_a = RotationFromRpy(Vector3(0.3, -0.2, 0.9));
  const Matrix3 turn = Eigen::AngleAxisd(0.4, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(RotationAngleBetween(R_a, R_a * turn), 0.4, 1e-12);
  EXPECT_NEAR(RotationAngleBetween(R_a * turn, R_a), 0.4, 1e-12);
  EXPECT_NEAR(RotationAngleBetween(R_a, R_a), 0.0, 1e-7);
}

TEST(CheckRotationTest, AcceptsRotations) {
  std::mt19937 rng(4);
  for (int i = 0; i < 100; ++i) {
    EXPECT_NO_THROW(CheckRotation(test::RandomRotation(&rng), "R"));
  }
}

TEST(CheckRotationTest, RejectsAReflection) {
  const Matrix3 reflection = Vector3(1, 1, -1).asDiagonal();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { CheckRotation(reflection, "R_EC"); }, {"R_EC", "expected", "det R = -1"});
}

TEST(CheckRotationTest, RejectsAScaledMatrix) {
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { CheckRotation(1.01 * Matrix3::Identity(), "rotation"); }, {"rotation", "expected"});
}

TEST(CheckRotationTest, RejectsAShear) {
  Matrix3 shear = Matrix3::Identity();
  shear(0, 1) = 1e-3;  // det 1, not orthonormal
  ExpectThrowWithMessage<std::invalid_argument>([&] { CheckRotation(shear, "R"); },
                                                {"expected", "R^T R"});
}

TEST(CheckRotationTest, RejectsNaN) {
  Matrix3 R = Matrix3::Identity();
  R(1, 1) = std::nan("");
  ExpectThrowWithMessage<std::invalid_argument>([&] { CheckRotation(R, "R"); }, {"expected"});
}

TEST(CheckRotationTest, HonoursTheTolerance) {
  Matrix3 R = Matrix3::Identity();
  R(0, 0) = 1.0 + 1e-4;
  EXPECT_THROW(CheckRotation(R, "R"), std::invalid_argument);
  EXPECT_NO_THROW(CheckRotation(R, "R", 1e-3));
}

}  // namespace
}  // namespace pbvs
