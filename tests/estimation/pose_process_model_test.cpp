#include "estimation/pose_process_model.h"

#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

namespace pbvs {
namespace {

TEST(PoseTransitionMatrixTest, IsBlockDiagonalConstantVelocity) {
  const double dt = 0.0333;
  const PoseCovariance A = PoseTransitionMatrix(dt);
  PoseCovariance expected = PoseCovariance::Zero();
  for (int i = 0; i < 6; ++i) {
    expected.block<2, 2>(2 * i, 2 * i) << 1.0, dt, 0.0, 1.0;
  }
  EXPECT_EQ(A, expected);
  EXPECT_EQ(PoseTransitionMatrix(0.0), PoseCovariance::Identity());
}

TEST(PoseTransitionMatrixTest, AdvancesEachPoseComponentByItsOwnRate) {
  PoseVector W, W_dot;
  W << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
  W_dot << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  const PoseState x = PoseTransitionMatrix(0.5) * PoseStateFrom(W, W_dot);
  EXPECT_TRUE(PoseVectorOf(x).isApprox(W + 0.5 * W_dot));
  EXPECT_EQ(PoseRatesOf(x), W_dot);
  EXPECT_EQ(x[kZ], 0.3 + 0.5 * 3.0);
  EXPECT_EQ(x[kPsiDot], 6.0);
}

TEST(PoseProcessCovarianceTest, IsWhiteAccelerationPerComponent) {
  PoseProcessNoise noise;
  noise.linear_acceleration_psd = 0.2;
  noise.angular_acceleration_psd = 3.0;
  const double T = 0.1;
  const PoseCovariance Q = PoseProcessCovariance(T, noise);
  for (int i = 0; i < 6; ++i) {
    const double q = i < 3 ? 0.2 : 3.0;
    const int p = PositionIndexOf(i), v = RateIndexOf(i);
    EXPECT_DOUBLE_EQ(Q(p, p), q * T * T * T / 3.0);
    EXPECT_DOUBLE_EQ(Q(p, v), q * T * T / 2.0);
    EXPECT_DOUBLE_EQ(Q(v, p), q * T * T / 2.0);
    EXPECT_DOUBLE_EQ(Q(v, v), q * T);
  }
  // Nothing couples different pose components.
  PoseCovariance off_blocks = Q;
  for (int i = 0; i < 6; ++i) off_blocks.block<2, 2>(2 * i, 2 * i).setZero();
  EXPECT_EQ(off_blocks, PoseCovariance::Zero());
  // Symmetric positive definite.
  EXPECT_EQ(Q, Q.transpose());
  EXPECT_EQ(Q.llt().info(), Eigen::Success);
}

TEST(PoseProcessCovarianceTest, ZeroPsdGivesZeroNoise) {
  PoseProcessNoise noise;
  noise.linear_acceleration_psd = 0.0;
  noise.angular_acceleration_psd = 0.0;
  EXPECT_EQ(PoseProcessCovariance(0.03, noise), PoseCovariance::Zero());
}

TEST(PoseProcessNoiseTest, ValidateRejectsNegativeOrNaN) {
  PoseProcessNoise noise;
  EXPECT_NO_THROW(noise.Validate());
  noise.linear_acceleration_psd = -1.0;
  EXPECT_THROW(noise.Validate(), std::invalid_argument);
  noise.linear_acceleration_psd = 0.1;
  noise.angular_acceleration_psd = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(noise.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
