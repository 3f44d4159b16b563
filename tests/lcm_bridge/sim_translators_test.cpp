#include "lcm_bridge/sim_translators.h"

#include <limits>

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_test_helpers.h"

namespace pbvs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SimTruth MakeSimTruth() {
  SimTruth truth;
  truth.utime = 9'000'000;
  truth.image_seq = 270;
  PoseVector W_EO, W_BC;
  W_EO << 0.02, 0.01, 0.5, -0.1, 0.05, 3.0;
  W_BC << 0.4, 0.1, 0.6, 1.0, 0.2, -2.5;
  truth.X_EO = PoseFromVector(W_EO);
  truth.X_BC = PoseFromVector(W_BC);
  truth.labels = {1, 2, 3};
  truth.points_O.resize(3, 3);
  truth.points_O << 0.0, 0.1, 0.05,  //
      0.0, 0.0, 0.08,                //
      0.0, 0.0, 0.01;
  truth.uv.resize(2, 3);
  truth.uv << 320.5, 400.25, 0.0,  //
      240.125, 250.0, 0.0;
  truth.visible = {true, true, false};
  return truth;
}

TEST(SimTranslatorsTest, RobotTruthRoundTripThroughBytesIsExact) {
  SimRobotTruth sent;
  sent.utime = 123;
  sent.position = (Eigen::VectorXd(5) << 0.1, 0.2, -0.3, 1.0 / 7.0, -3.1).finished();
  const SimRobotTruth received = FromLcm(test::EncodeDecode(ToLcm(sent)));
  EXPECT_EQ(received.utime, sent.utime);
  EXPECT_TRUE(received.position == sent.position);
}

TEST(SimTranslatorsTest, RobotTruthRejectsBadInput) {
  SimRobotTruth truth;
  truth.position = Eigen::VectorXd::Constant(5, 0.5);
  const sim_robot_truth_t good = ToLcm(truth);
  sim_robot_truth_t message = good;
  message.num_joints = 6;
  EXPECT_REJECTED(FromLcm(message), "sim_robot_truth_t.position: expected 6 entries");
  message = good;
  message.position[4] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "sim_robot_truth_t.position[4]: expected a finite number");
  truth.position[0] = kInf;
  EXPECT_REJECTED(ToLcm(truth), "sim_robot_truth_t.position[0]");
}

TEST(SimTranslatorsTest, TruthRoundTripThroughBytes) {
  const SimTruth sent = MakeSimTruth();
  const SimTruth received = FromLcm(test::EncodeDecode(ToLcm(sent)));
  EXPECT_EQ(received.utime, sent.utime);
  EXPECT_EQ(received.image_seq, sent.image_seq);
  EXPECT_TRUE(received.X_EO.translation() == sent.X_EO.translation());
  EXPECT_TRUE(received.X_BC.translation() == sent.X_BC.translation());
  // Poses travel as rpy: exact to rounding only.
  EXPECT_TRUE(received.X_EO.linear().isApprox(sent.X_EO.linear(), 1e-14));
  EXPECT_TRUE(received.X_BC.linear().isApprox(sent.X_BC.linear(), 1e-14));
  EXPECT_EQ(received.labels, sent.labels);
  EXPECT_TRUE(received.points_O == sent.points_O);
  EXPECT_TRUE(received.uv == sent.uv);
  EXPECT_EQ(received.visible, sent.visible);
}

TEST(SimTranslatorsTest, TruthFromLcmRejectsBadInput) {
  const sim_truth_t good = ToLcm(MakeSimTruth());
  sim_truth_t message = good;
  message.u.pop_back();
  EXPECT_REJECTED(FromLcm(message), "sim_truth_t.u: expected 3 entries");
  message = good;
  message.visible.push_back(1);
  EXPECT_REJECTED(FromLcm(message), "sim_truth_t.visible");
  message = good;
  message.v[1] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "sim_truth_t.v[1]: expected a finite number");
  message = good;
  message.points_O[2][0] = kInf;
  EXPECT_REJECTED(FromLcm(message), "sim_truth_t.points_O[2][0]");
  message = good;
  message.rpy_BC[2] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "sim_truth_t.rpy_BC[2]");
  message = good;
  message.p_EO[0] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "sim_truth_t.p_EO[0]");
  message = good;
  message.labels[2] = 1;
  EXPECT_REJECTED(FromLcm(message), "sim_truth_t.labels[2]: expected unique labels");
}

TEST(SimTranslatorsTest, TruthToLcmRefusesInconsistentTruth) {
  SimTruth truth = MakeSimTruth();
  truth.visible.pop_back();
  EXPECT_REJECTED(ToLcm(truth), "SimTruth.points_O/uv/visible: expected 3 entries each");
  truth = MakeSimTruth();
  truth.uv(0, 2) = kNaN;  // an invisible feature must still carry a finite (0) position
  EXPECT_REJECTED(ToLcm(truth), "sim_truth_t.u[2]");
  truth = MakeSimTruth();
  truth.X_BC.linear()(1, 1) = -1.0;
  EXPECT_REJECTED(ToLcm(truth), "SimTruth.X_BC: expected a rotation matrix");
}

}  // namespace
}  // namespace pbvs
