#include "target/target_frame.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;
using test::PaperLayout;
using test::PaperPointsO;

Eigen::Matrix3Xd Transform(const Pose& X_AO, const Eigen::Matrix3Xd& points_O) {
  return (X_AO.linear() * points_O).colwise() + X_AO.translation();
}

TEST(EstablishTargetFrameTest, RecoversPoseAndPaperModelExactly) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose X_AO = test::RandomPose(&rng);
    const TargetFrame frame = EstablishTargetFrame(layout, Transform(X_AO, PaperPointsO()));
    EXPECT_LT((frame.X_AO.matrix() - X_AO.matrix()).norm(), 1e-12);
    EXPECT_LT((frame.points_O - PaperPointsO()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NO_THROW(CheckRotation(frame.X_AO.linear(), "R_AO", 1e-12));
  }
}

TEST(EstablishTargetFrameTest, FixesTheSixFrameZerosAndPutsPlaneFeatureOnPlusY) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> coordinate(-0.1, 0.1);
  Eigen::Matrix3Xd points(3, 5);
  for (int i = 0; i < points.size(); ++i) points.data()[i] = coordinate(rng);
  const TargetFrame frame = EstablishTargetFrame(layout, points);
  const Eigen::Matrix3Xd& q = frame.points_O;
  EXPECT_EQ(q.col(4), Vector3::Zero());  // origin 5
  EXPECT_GT(q(0, 0), 0.0);               // axis 1 on +x
  EXPECT_NEAR(q(1, 0), 0.0, 1e-15);
  EXPECT_NEAR(q(2, 0), 0.0, 1e-15);
  EXPECT_GT(q(1, 3), 0.0);  // plane 4 on +y
  EXPECT_NEAR(q(2, 3), 0.0, 1e-15);
  // Distances are preserved.
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      EXPECT_NEAR((q.col(i) - q.col(j)).norm(), (points.col(i) - points.col(j)).norm(), 1e-14);
    }
  }
}

TEST(EstablishTargetFrameTest, AgreesWithTheLawOfCosinesOfEquation7) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(23);
  const Eigen::Matrix3Xd points_A = Transform(test::RandomPose(&rng), PaperPointsO());
  const Vector3 p1 = points_A.col(0), p4 = points_A.col(3), p5 = points_A.col(4);
  const double d15 = (p1 - p5).norm(), d45 = (p4 - p5).norm(), d14 = (p1 - p4).norm();
  const double beta = std::acos((d15 * d15 + d45 * d45 - d14 * d14) / (2 * d15 * d45));
  const TargetFrame frame = EstablishTargetFrame(layout, points_A);
  EXPECT_NEAR(frame.points_O(0, 0), d15, 1e-14);
  EXPECT_NEAR(frame.points_O(0, 3), d45 * std::cos(beta), 1e-12);
  EXPECT_NEAR(frame.points_O(1, 3), d45 * std::sin(beta), 1e-12);  // the +sin(beta) choice
  // And these are the paper's X4, Y4.
  EXPECT_NEAR(frame.points_O(0, 3), 0.02508, 1e-12);
  EXPECT_NEAR(frame.points_O(1, 3), 0.03757, 1e-12);
}

TEST(EstablishTargetFrameTest, ThreePointTarget) {
  const TargetLayout layout({1, 2, 3}, 1, 2, 3);
  Eigen::Matrix3Xd points_O(3, 3);
  points_O << 0, 0.08, 0.02,  //
      0, 0, 0.05,             //
      0, 0, 0;
  std::mt19937 rng(24);
  const Pose X_AO = test::RandomPose(&rng);
  const TargetFrame frame = EstablishTargetFrame(layout, Transform(X_AO, points_O));
  EXPECT_LT((frame.X_AO.matrix() - X_AO.matrix()).norm(), 1e-12);
  EXPECT_LT((frame.points_O - points_O).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(EstablishTargetFrameTest, SixPointTargetWithFrameFeaturesAnywhereInTheOrder) {
  // Origin 6 (last), axis 1 (first), plane 4; points 2, 3, 5 free.
  const TargetLayout layout({1, 2, 3, 4, 5, 6}, 6, 1, 4);
  Eigen::Matrix3Xd points_O(3, 6);
  points_O << 0.07, 0.05, 0.01, 0.02, -0.03, 0,  //
      0, 0.02, -0.04, 0.06, 0.03, 0,             //
      0, 0.01, 0.02, 0, -0.015, 0;
  std::mt19937 rng(25);
  const Pose X_AO = test::RandomPose(&rng);
  const TargetFrame frame = EstablishTargetFrame(layout, Transform(X_AO, points_O));
  EXPECT_LT((frame.X_AO.matrix() - X_AO.matrix()).norm(), 1e-12);
  EXPECT_LT((frame.points_O - points_O).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(TargetFramePointJacobianTest, MatchesFiniteDifferencesOfEstablishTargetFrame) {
  const TargetLayout layout = PaperLayout();
  std::mt19937 rng(26);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3Xd points_A = Transform(test::RandomPose(&rng), PaperPointsO());
    for (int j = 0; j < 5; ++j) {
      const Vector3 p_O = PaperPointsO().col(j) + Vector3(0.01, -0.02, 0.015);  // off-plane
      const Eigen::MatrixXd analytic = TargetFramePointJacobian(layout, points_A, p_O);
      ASSERT_EQ(analytic.rows(), 3);
      ASSERT_EQ(analytic.cols(), 15);
      const Eigen::VectorXd stacked = Eigen::Map<const Eigen::VectorXd>(points_A.data(), 15);
      const Eigen::MatrixXd numerical = test::NumericalJacobian(
          [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
            const Eigen::Matrix3Xd moved = Eigen::Map<const Eigen::Matrix3Xd>(x.data(), 3, 5);
            return EstablishTargetFrame(layout, moved).X_AO * p_O;
          },
          stacked, 1e-7);
      EXPECT_LT((analytic - numerical).cwiseAbs().maxCoeff(), 1e-6)
          << "analytic\n" << analytic << "\nnumerical\n" << numerical;
      // Points 2 and 3 do not define the frame.
      EXPECT_EQ(analytic.middleCols(3, 6).norm(), 0.0);
    }
  }
}

TEST(EstablishTargetFrameTest, CoincidentOriginAndAxisThrow) {
  Eigen::Matrix3Xd points = PaperPointsO();
  points.col(0) = points.col(4);  // feature 1 on feature 5
  ExpectThrowWithMessage<std::domain_error>(
      [&] { EstablishTargetFrame(PaperLayout(), points); },
      {"expected the origin feature 5 and the axis feature 1 apart"});
}

TEST(EstablishTargetFrameTest, CollinearPlaneFeatureThrows) {
  Eigen::Matrix3Xd points = PaperPointsO();
  points.col(3) = Vector3(-0.02, 0.0, 0.0);  // feature 4 on the x axis
  ExpectThrowWithMessage<std::domain_error>(
      [&] { EstablishTargetFrame(PaperLayout(), points); },
      {"plane feature 4", "collinear"});
  points.col(3) = points.col(4);  // feature 4 on the origin
  EXPECT_THROW(EstablishTargetFrame(PaperLayout(), points), std::domain_error);
}

TEST(EstablishTargetFrameTest, WrongCountOrNonFinitePointsThrow) {
  ExpectThrowWithMessage<std::invalid_argument>(
      [] { EstablishTargetFrame(PaperLayout(), Eigen::Matrix3Xd::Ones(3, 4)); },
      {"expected 5", "received 4"});
  Eigen::Matrix3Xd points = PaperPointsO();
  points(2, 2) = std::numeric_limits<double>::quiet_NaN();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { EstablishTargetFrame(PaperLayout(), points); }, {"non-finite"});
}

}  // namespace
}  // namespace pbvs
