#include "evaluation/joint_motion.h"

#include <gtest/gtest.h>

namespace pbvs {
namespace {

TEST(JointMotionTest, PeakSpeedAndAccelerationOfAConstantAcceleration) {
  // q = 0.5 a t^2 with a = 4 rad/s^2 on joint 1, still joint 0, at 100 Hz.
  std::vector<SimRobotTruth> truth;
  for (int k = 0; k <= 100; ++k) {
    SimRobotTruth t;
    t.utime = 10000 * k;
    const double s = 0.01 * k;
    t.position = Eigen::Vector2d(0.0, 2.0 * s * s);
    truth.push_back(t);
  }
  truth.push_back(truth.back());  // a repeated sample is skipped
  const JointMotionPeaks peaks = EvaluateJointMotion(truth);
  EXPECT_EQ(peaks.samples, 101);
  EXPECT_DOUBLE_EQ(peaks.max_speed[0], 0.0);
  // Over 100 ms spans: the last span's midpoint is t = 0.95 s.
  EXPECT_NEAR(peaks.max_speed[1], 4.0 * 0.95, 1e-9);
  EXPECT_NEAR(peaks.max_acceleration[1], 4.0, 1e-6);
}

TEST(JointMotionTest, ClockJitterOfASampleDoesNotMakeASpike) {
  // 1 rad/s, but one sample stamped 4 ms late: neighbouring differences would say 0.6 and
  // 1.7 rad/s; spans of 100 ms stay within 5 %.
  std::vector<SimRobotTruth> truth;
  for (int k = 0; k <= 30; ++k) {
    SimRobotTruth t;
    t.utime = 10000 * k + (k == 15 ? 4000 : 0);
    t.position = Eigen::VectorXd::Constant(1, 0.01 * k);
    truth.push_back(t);
  }
  const JointMotionPeaks peaks = EvaluateJointMotion(truth);
  EXPECT_NEAR(peaks.max_speed[0], 1.0, 0.05);
}

TEST(JointMotionTest, EmptyTruthGivesNoSamples) { EXPECT_EQ(EvaluateJointMotion({}).samples, 0); }

}  // namespace
}  // namespace pbvs
