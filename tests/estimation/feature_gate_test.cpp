#include "estimation/feature_gate.h"

#include <gtest/gtest.h>

namespace pbvs {
namespace {

// Four features with H = I (state = the stacked pixels), P = 0, r = 1: S_k = I, so each
// feature's normalised innovation is its squared pixel error.
struct GateCase {
  Eigen::Matrix2Xd uv = Eigen::Matrix2Xd::Zero(2, 4);
  std::vector<int> used = {0, 1, 2, 3};
  Eigen::VectorXd predicted = Eigen::VectorXd::Zero(8);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(8, 8);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(8, 8);
};

TEST(FeatureGateTest, RejectsTheFeaturesBeyondTheThreshold) {
  GateCase c;
  c.uv.col(2) << 3.0, 0.0;  // 9 > 4
  const FeatureGate gate = GateFeatures(c.uv, c.used, c.predicted, c.H, c.P, 1.0, 4.0);
  EXPECT_EQ(gate.kept, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(gate.gated, (std::vector<int>{2}));
  EXPECT_FALSE(gate.overridden);
}

TEST(FeatureGateTest, AllowancesAndTheStateCovarianceWidenTheGate) {
  GateCase c;
  c.uv.col(2) << 3.0, 0.0;
  const std::vector<Eigen::Matrix2d> allowances(4, 2.0 * Eigen::Matrix2d::Identity());
  EXPECT_TRUE(
      GateFeatures(c.uv, c.used, c.predicted, c.H, c.P, 1.0, 4.0, allowances).gated.empty());
  c.P = 2.0 * Eigen::MatrixXd::Identity(8, 8);  // S_k = 3 I: 9 / 3 = 3 < 4
  EXPECT_TRUE(GateFeatures(c.uv, c.used, c.predicted, c.H, c.P, 1.0, 4.0).gated.empty());
}

TEST(FeatureGateTest, AGateThatWouldRejectMostIsOverridden) {
  GateCase c;
  for (int j = 0; j < 3; ++j) c.uv.col(j) << 5.0, 5.0;
  const FeatureGate gate = GateFeatures(c.uv, c.used, c.predicted, c.H, c.P, 1.0, 4.0);
  EXPECT_TRUE(gate.overridden);
  EXPECT_TRUE(gate.gated.empty());
  EXPECT_EQ(gate.kept, c.used);
}

}  // namespace
}  // namespace pbvs
