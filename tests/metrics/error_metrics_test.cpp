#include "metrics/error_metrics.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "test_support/paper_target.h"

namespace pbvs {
namespace {

constexpr double kDeg = M_PI / 180.0;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(SummarizeTest, Figures) {
  const SampleStatistics s = Summarize({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(5.0 / 3.0));  // sample std (n - 1)
  EXPECT_EQ(s.p95, 4.0);
  EXPECT_EQ(s.max, 4.0);
}

TEST(SummarizeTest, NearestRankPercentile) {
  std::vector<double> samples;
  for (int i = 20; i >= 1; --i) samples.push_back(i);
  // Rank ceil(0.95 * 20) = 19 of the sorted samples.
  EXPECT_EQ(Summarize(samples).p95, 19.0);
  samples.push_back(21.0);
  // ceil(0.95 * 21) = 20.
  EXPECT_EQ(Summarize(samples).p95, 20.0);
  std::vector<double> hundred;
  for (int i = 1; i <= 100; ++i) hundred.push_back(i);
  EXPECT_EQ(Summarize(hundred).p95, 95.0);
  EXPECT_EQ(Summarize(hundred).max, 100.0);
}

TEST(SummarizeTest, NonFiniteSamplesAreSkipped) {
  const SampleStatistics s = Summarize({1.0, kNaN, 3.0, kInf, -kInf});
  EXPECT_EQ(s.count, 2);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.0));
  EXPECT_EQ(s.p95, 3.0);
  EXPECT_EQ(s.max, 3.0);
}

TEST(SummarizeTest, OneSample) {
  const SampleStatistics s = Summarize({7.5});
  EXPECT_EQ(s.count, 1);
  EXPECT_EQ(s.mean, 7.5);
  EXPECT_EQ(s.std, 0.0);
  EXPECT_EQ(s.p95, 7.5);
  EXPECT_EQ(s.max, 7.5);
}

TEST(SummarizeTest, NoFiniteSamples) {
  for (const std::vector<double>& samples : {std::vector<double>{}, std::vector<double>{kNaN}}) {
    const SampleStatistics s = Summarize(samples);
    EXPECT_EQ(s.count, 0);
    EXPECT_TRUE(std::isnan(s.mean));
    EXPECT_TRUE(std::isnan(s.std));
    EXPECT_TRUE(std::isnan(s.p95));
    EXPECT_TRUE(std::isnan(s.max));
  }
}

TEST(RootMeanSquareTest, Values) {
  EXPECT_DOUBLE_EQ(RootMeanSquare(Eigen::Vector2d(3.0, 4.0)), std::sqrt(12.5));
  EXPECT_EQ(RootMeanSquare(Eigen::VectorXd(0)), 0.0);
}

PoseVector Vector(double x, double y, double z, double phi, double theta, double psi) {
  PoseVector W;
  W << x, y, z, phi, theta, psi;
  return W;
}

TEST(PoseVectorErrorsTest, AbsolutePerAxisErrors) {
  const PoseVector W_true = Vector(0.1, -0.2, 0.3, 10 * kDeg, 20 * kDeg, -30 * kDeg);
  const PoseVector W_hat = Vector(0.09, -0.25, 0.31, 12 * kDeg, 17 * kDeg, -29 * kDeg);
  const PoseVector errors = PoseVectorErrors(PoseFromVector(W_hat), PoseFromVector(W_true));
  const PoseVector expected = Vector(0.01, 0.05, 0.01, 2 * kDeg, 3 * kDeg, 1 * kDeg);
  EXPECT_TRUE(errors.isApprox(expected, 1e-9)) << errors.transpose();
  EXPECT_TRUE((errors.array() >= 0.0).all());
}

TEST(PoseVectorErrorsTest, AnglesAreWrapped) {
  // 359 deg and 1 deg are 2 deg apart, on each angle that can wrap.
  const Pose X_true = PoseFromVector(Vector(0.0, 0.0, 0.0, 1 * kDeg, 0.0, 1 * kDeg));
  const Pose X_hat = PoseFromVector(Vector(0.0, 0.0, 0.0, 359 * kDeg, 0.0, 359 * kDeg));
  const PoseVector errors = PoseVectorErrors(X_hat, X_true);
  EXPECT_NEAR(errors[kPosePhi], 2 * kDeg, 1e-12);
  EXPECT_NEAR(errors[kPosePsi], 2 * kDeg, 1e-12);
  EXPECT_NEAR(errors[kPoseTheta], 0.0, 1e-12);
  // Across +-180 deg as well.
  const PoseVector across = PoseVectorErrors(
      PoseFromVector(Vector(0, 0, 0, 179 * kDeg, 0, 0)),
      PoseFromVector(Vector(0, 0, 0, -179 * kDeg, 0, 0)));
  EXPECT_NEAR(across[kPosePhi], 2 * kDeg, 1e-12);
}

TEST(PoseVectorErrorsTest, IdenticalPosesHaveNoError) {
  const Pose X = PoseFromVector(Vector(0.2, 0.1, 0.4, -3.0, 1.2, 2.9));
  EXPECT_LT(PoseVectorErrors(X, X).norm(), 1e-12);
}

TEST(ModelCoordinateErrorsTest, FreeCoordinatesOnly) {
  const TargetLayout layout = test::PaperLayout();
  const Eigen::Matrix3Xd truth = test::PaperPointsO();
  Eigen::Matrix3Xd estimate = truth;
  estimate(0, 0) += 0.001;   // X1, free
  estimate(1, 0) += 0.5;     // Y1, fixed at 0 by the frame: not a model coordinate
  estimate(2, 1) -= 0.002;   // Z2
  estimate(1, 3) -= 0.003;   // Y4
  estimate(2, 3) += 0.7;     // Z4, fixed
  estimate.col(4) << 0.9, 0.9, 0.9;  // the origin, fixed
  const Eigen::VectorXd errors = ModelCoordinateErrors(layout, estimate, truth);
  ASSERT_EQ(errors.size(), 9);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(9);
  // X1; X2 Y2 Z2; X3 Y3 Z3; X4 Y4 (eq. 15).
  expected[0] = 0.001;
  expected[3] = 0.002;
  expected[8] = 0.003;
  EXPECT_TRUE(errors.isApprox(expected, 1e-9)) << errors.transpose();
  EXPECT_EQ(ModelCoordinateErrors(layout, truth, truth).norm(), 0.0);
}

TEST(RootMeanSquareOverTrialsTest, EveryFiniteEntryOfEverySample) {
  Eigen::VectorXd a(2), b(2);
  a << 3.0, 4.0;
  b << 0.0, std::nan("");
  EXPECT_DOUBLE_EQ(RootMeanSquareOverTrials({a, b}), std::sqrt(25.0 / 3.0));
  EXPECT_TRUE(std::isnan(RootMeanSquareOverTrials({})));
  const Eigen::VectorXd per = RootMeanSquarePerCoordinate({a, b});
  ASSERT_EQ(per.size(), 2);
  EXPECT_DOUBLE_EQ(per[0], std::sqrt(9.0 / 2.0));
  EXPECT_DOUBLE_EQ(per[1], 4.0);
}

TEST(MeanNeesBand95Test, MatchesChiSquareTables) {
  // chi-square(100): 2.5 % and 97.5 % quantiles 74.222 and 129.561 (tables); the band of the
  // mean over 10 trials of 10 dof is those over 10.
  const NeesBand band = MeanNeesBand95(10, 10);
  EXPECT_NEAR(band.lower, 7.4222, 0.005 * 7.4222);
  EXPECT_NEAR(band.upper, 12.9561, 0.005 * 12.9561);
  // It narrows around the dof as trials grow.
  const NeesBand wide = MeanNeesBand95(9, 5);
  const NeesBand narrow = MeanNeesBand95(9, 100);
  EXPECT_LT(wide.lower, narrow.lower);
  EXPECT_GT(wide.upper, narrow.upper);
  EXPECT_LT(narrow.lower, 9.0);
  EXPECT_GT(narrow.upper, 9.0);
}

TEST(MeanNeesBand95Test, RejectsEmptyInput) {
  EXPECT_THROW(MeanNeesBand95(0, 10), std::invalid_argument);
  EXPECT_THROW(MeanNeesBand95(9, 0), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
