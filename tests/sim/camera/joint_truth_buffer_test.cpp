#include "sim/camera/joint_truth_buffer.h"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

SimRobotTruth Truth(int64_t utime, double a, double b) {
  SimRobotTruth truth;
  truth.utime = utime;
  truth.position = Eigen::Vector2d(a, b);
  return truth;
}

TEST(JointTruthBufferTest, InterpolatesLinearlyBetweenBracketingSamples) {
  JointTruthBuffer buffer(2, 1000000, 20000);
  buffer.Add(Truth(1000000, 0.0, 1.0));
  buffer.Add(Truth(1010000, 1.0, -1.0));
  const auto q = buffer.Interpolate(1002500);
  ASSERT_TRUE(q.has_value());
  EXPECT_DOUBLE_EQ((*q)[0], 0.25);
  EXPECT_DOUBLE_EQ((*q)[1], 0.5);
  // Exactly on a sample, first and last included.
  EXPECT_DOUBLE_EQ((*buffer.Interpolate(1000000))[1], 1.0);
  EXPECT_DOUBLE_EQ((*buffer.Interpolate(1010000))[0], 1.0);
}

TEST(JointTruthBufferTest, NeverExtrapolatesOrBridgesWideGaps) {
  JointTruthBuffer buffer(2, 1000000, 20000);
  EXPECT_FALSE(buffer.Covers(5));
  EXPECT_EQ(buffer.WhyNotCovered(5), "no SIM_ROBOT_TRUTH received yet");
  buffer.Add(Truth(1000000, 0.0, 0.0));
  buffer.Add(Truth(1010000, 0.0, 0.0));
  buffer.Add(Truth(1050000, 0.0, 0.0));  // 40 ms after the previous one
  EXPECT_FALSE(buffer.Covers(999999));
  EXPECT_FALSE(buffer.Covers(1050001));
  EXPECT_FALSE(buffer.Covers(1030000));
  EXPECT_FALSE(buffer.Interpolate(1030000).has_value());
  EXPECT_TRUE(buffer.Covers(1005000));
  EXPECT_EQ(buffer.WhyNotCovered(1005000), "");
  EXPECT_EQ(buffer.WhyNotCovered(1060000),
            "the newest SIM_ROBOT_TRUTH is 10.0 ms older than the exposure");
  EXPECT_EQ(buffer.WhyNotCovered(1030000),
            "the SIM_ROBOT_TRUTH samples around the exposure are 40.0 ms apart (max 20.0 ms)");
  EXPECT_EQ(buffer.WhyNotCovered(990000),
            "the exposure is 10.0 ms older than the SIM_ROBOT_TRUTH history");
}

TEST(JointTruthBufferTest, SortsLateSamplesReplacesDuplicatesAndForgetsOldOnes) {
  JointTruthBuffer buffer(2, 100000, 20000);
  buffer.Add(Truth(1020000, 2.0, 0.0));
  buffer.Add(Truth(1000000, 0.0, 0.0));
  buffer.Add(Truth(1010000, 9.0, 0.0));
  buffer.Add(Truth(1010000, 1.0, 0.0));  // replaces
  EXPECT_EQ(buffer.size(), 3u);
  EXPECT_DOUBLE_EQ((*buffer.Interpolate(1015000))[0], 1.5);
  buffer.Add(Truth(1115000, 0.0, 0.0));  // history 100 ms: 1000000 and 1010000 go
  EXPECT_EQ(buffer.oldest_utime(), 1020000);
  EXPECT_EQ(buffer.newest_utime(), 1115000);
}

TEST(JointTruthBufferTest, RejectsMalformedSamples) {
  JointTruthBuffer buffer(2, 100000, 20000);
  SimRobotTruth wrong_size;
  wrong_size.position = Eigen::VectorXd::Zero(5);
  EXPECT_THROW(buffer.Add(wrong_size), std::invalid_argument);
  EXPECT_THROW(buffer.Add(Truth(0, std::numeric_limits<double>::quiet_NaN(), 0.0)),
               std::invalid_argument);
  EXPECT_THROW(buffer.Add(Truth(-1, 0.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(JointTruthBuffer(0, 1, 1), std::invalid_argument);
  EXPECT_THROW(JointTruthBuffer(2, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
