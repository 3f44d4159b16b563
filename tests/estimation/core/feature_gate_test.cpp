#include "estimation/core/feature_gate.h"

#include <gtest/gtest.h>

namespace pbvs {
namespace {

// p features (default 4) with H = I (state = the stacked pixels), P = 0, r = 1: S_k = I, so
// each feature's normalised innovation is its squared pixel error.
struct GateCase {
  explicit GateCase(int p = 4)
      : uv(Eigen::Matrix2Xd::Zero(2, p)),
        predicted(Eigen::VectorXd::Zero(2 * p)),
        H(Eigen::MatrixXd::Identity(2 * p, 2 * p)),
        P(Eigen::MatrixXd::Zero(2 * p, 2 * p)) {
    for (int j = 0; j < p; ++j) used.push_back(j);
  }
  Eigen::Matrix2Xd uv;
  std::vector<int> used;
  Eigen::VectorXd predicted;
  Eigen::MatrixXd H;
  Eigen::MatrixXd P;
};

TEST(FeatureGateTest, RejectsTheFeaturesBeyondTheThreshold) {
  GateCase c(5);
  c.uv.col(2) << 3.0, 0.0;  // 9 > 4
  const FeatureGate gate = GateFeatures(c.uv, c.used, c.predicted, c.H, c.P, 1.0, 4.0);
  EXPECT_EQ(gate.kept, (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(gate.gated, (std::vector<int>{2}));
  EXPECT_FALSE(gate.overridden);
}

TEST(FeatureGateTest, AGateThatWouldKeepFewerThanFourIsOverridden) {
  // Three points leave the pose ambiguous: of four, or of five with two outliers, the gate
  // rejects none.
  GateCase four;
  four.uv.col(2) << 3.0, 0.0;
  FeatureGate gate = GateFeatures(four.uv, four.used, four.predicted, four.H, four.P, 1.0, 4.0);
  EXPECT_TRUE(gate.overridden);
  EXPECT_EQ(gate.kept, four.used);
  GateCase five(5);
  five.uv.col(1) << 3.0, 0.0;
  five.uv.col(3) << 0.0, 3.0;
  gate = GateFeatures(five.uv, five.used, five.predicted, five.H, five.P, 1.0, 4.0);
  EXPECT_TRUE(gate.overridden);
  EXPECT_TRUE(gate.gated.empty());
}

TEST(FeatureGateTest, AllowancesAndTheStateCovarianceWidenTheGate) {
  GateCase c(5);
  c.uv.col(2) << 3.0, 0.0;
  const std::vector<Eigen::Matrix2d> allowances(5, 2.0 * Eigen::Matrix2d::Identity());
  EXPECT_TRUE(
      GateFeatures(c.uv, c.used, c.predicted, c.H, c.P, 1.0, 4.0, allowances).gated.empty());
  c.P = 2.0 * Eigen::MatrixXd::Identity(10, 10);  // S_k = 3 I: 9 / 3 = 3 < 4
  EXPECT_EQ(GateFeatures(c.uv, c.used, c.predicted, c.H, Eigen::MatrixXd::Zero(10, 10), 1.0, 4.0)
                .gated,
            (std::vector<int>{2}));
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
