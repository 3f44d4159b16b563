#include "estimation/kalman_update.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace pbvs
