#include "estimation/core/kalman_update.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include <Eigen/Eigenvalues>

namespace pbvs {
namespace {

TEST(KalmanUpdateTest, ScalarCaseIsTheWeightedMean) {
  // Prior 0 with variance 4, a measurement 1 with variance 1: posterior 0.8, variance 0.8.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd P = 4.0 * Eigen::MatrixXd::Identity(1, 1);
  KalmanUpdate(Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Ones(1), 1.0, &x, &P);
  EXPECT_NEAR(x[0], 0.8, 1e-15);
  EXPECT_NEAR(P(0, 0), 0.8, 1e-15);
}

TEST(KalmanUpdateTest, UnmeasuredStatesMoveOnlyThroughTheirCorrelation) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  Eigen::MatrixXd P(2, 2);
  P << 1.0, 0.5, 0.5, 1.0;
  Eigen::MatrixXd H(1, 2);
  H << 1.0, 0.0;
  KalmanUpdate(H, Eigen::VectorXd::Constant(1, 2.0), 1.0, &x, &P);
  EXPECT_NEAR(x[0], 1.0, 1e-15);  // K = [0.5, 0.25]
  EXPECT_NEAR(x[1], 0.5, 1e-15);
  EXPECT_NEAR(P(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(P(1, 1), 0.875, 1e-15);
  EXPECT_EQ(P(0, 1), P(1, 0));  // symmetric
}

TEST(KalmanUpdateTest, FixedAndDynamicStatesGiveTheSameUpdate) {
  // The pose EKF's fixed 12-state and the augmented filter's dynamic one run the same code.
  std::srand(7);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(12, 12);
  const Eigen::MatrixXd P0 = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(12, 12);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Random(8, 12);
  const Eigen::VectorXd nu = Eigen::VectorXd::Random(8);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Random(12);
  Eigen::VectorXd x_dynamic = x0;
  Eigen::MatrixXd P_dynamic = P0;
  KalmanUpdate(H, nu, 0.25, &x_dynamic, &P_dynamic);
  Eigen::Matrix<double, 12, 1> x_fixed = x0;
  Eigen::Matrix<double, 12, 12> P_fixed = P0;
  KalmanUpdate(H, nu, 0.25, &x_fixed, &P_fixed);
  EXPECT_LT((x_fixed - x_dynamic).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((P_fixed - P_dynamic).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(P_fixed.isApprox(P_fixed.transpose(), 0.0));
  // The information added is H^T H / r: the update never grows P.
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P0 - P_dynamic).eigenvalues().minCoeff(),
            -1e-12);
}

}  // namespace
}  // namespace pbvs
