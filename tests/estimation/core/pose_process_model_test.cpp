#include "estimation/core/pose_process_model.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <limits>
#include <random>
#include <stdexcept>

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

namespace pbvs {
namespace {

PoseState RandomState(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PoseVector W, W_dot;
  W << 0.1 * u(*rng), 0.1 * u(*rng), 0.3 + 0.05 * u(*rng), 2.0 * u(*rng), 0.8 * u(*rng),
      2.0 * u(*rng);
  for (int i = 0; i < 6; ++i) W_dot[i] = 0.2 * u(*rng);
  return PoseStateFrom(W, W_dot);
}

Pose SmallMotion(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector3 axis = Vector3(u(*rng), u(*rng), u(*rng)).normalized();
  return MakePose(Eigen::AngleAxisd(0.05 * u(*rng), axis).toRotationMatrix(),
                  Vector3(0.01 * u(*rng), 0.01 * u(*rng), 0.01 * u(*rng)));
}

TEST(EgoMotionTransitionTest, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const PoseState x = RandomState(&rng);
    const Pose X_EkEkm1 = SmallMotion(&rng);
    PoseCovariance F, unused;
    EgoMotionTransition(x, X_EkEkm1, 1.0 / 30.0, &F);
    constexpr double kStep = 1e-6;
    for (int c = 0; c < kPoseStateSize; ++c) {
      PoseState plus = x, minus = x;
      plus[c] += kStep;
      minus[c] -= kStep;
      const PoseState numeric = (EgoMotionTransition(plus, X_EkEkm1, 1.0 / 30.0, &unused) -
                                 EgoMotionTransition(minus, X_EkEkm1, 1.0 / 30.0, &unused)) /
                                (2.0 * kStep);
      EXPECT_LT((F.col(c) - numeric).norm(), 1e-6) << "trial " << trial << ", column " << c;
    }
  }
}

TEST(EgoMotionTransitionTest, MovesTheRelativePoseByTheEndEffectorMotion) {
  std::mt19937 rng(3);
  PoseState x = RandomState(&rng);
  for (int i = 0; i < 6; ++i) x[RateIndexOf(i)] = 0.0;
  const Pose X_EkEkm1 = SmallMotion(&rng);
  PoseCovariance F;
  const PoseState next = EgoMotionTransition(x, X_EkEkm1, 0.1, &F);
  const Pose expected = X_EkEkm1 * PoseFromVector(PoseVectorOf(x));
  EXPECT_TRUE(PoseFromVector(PoseVectorOf(next)).isApprox(expected, 1e-12));
  EXPECT_EQ(PoseRatesOf(next), PoseRatesOf(x));
}

TEST(EgoMotionTransitionTest, RejectsNegativeTimeAndGimbalLock) {
  PoseCovariance F;
  EXPECT_THROW(EgoMotionTransition(PoseState::Zero(), Pose::Identity(), -0.1, &F),
               std::invalid_argument);
  PoseState locked = PoseState::Zero();
  locked[kTheta] = M_PI / 2.0;
  EXPECT_THROW(EgoMotionTransition(locked, Pose::Identity(), 0.1, &F), std::domain_error);
}

}  // namespace
}  // namespace pbvs
