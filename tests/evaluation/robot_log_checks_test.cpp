#include "evaluation/robot_log_checks.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "lcm_bridge/channels.h"

namespace pbvs {
namespace {

// 101 statuses and truths at 100 Hz over 1 s; the encoders 1e-4 rad off the truth; the last
// status holding at [0.1, 0.2] with two stale commands flagged.
BusLog HundredHzLog() {
  BusLog log;
  for (int k = 0; k <= 100; ++k) {
    const int64_t utime = 1000000 + 10000 * k;
    SimRobotTruth truth;
    truth.utime = utime;
    truth.position = Eigen::Vector2d(0.1, 0.2);
    log.robot_truth.push_back(truth);
    RobotStatus status;
    status.joints.utime = utime;
    status.joints.position = truth.position + Eigen::Vector2d(1e-4, 0.0);
    status.mode = k == 100 ? RobotMode::kHolding : RobotMode::kTracking;
    status.commands_received = k;
    status.commands_stale = k / 50;
    status.fault_flags = k == 50 ? kRobotFaultCommandStale : kRobotFaultNone;
    log.robot_status.push_back(status);
  }
  return log;
}

bool Lists(const std::vector<std::string>& failures, const std::string& text) {
  for (const std::string& failure : failures) {
    if (failure.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(RobotLogChecksTest, SummaryCountsRatesGapsAndEncoderPairs) {
  const RobotTraffic t = SummarizeRobotTraffic(HundredHzLog());
  EXPECT_EQ(t.status.count, 101);
  EXPECT_NEAR(t.status.RateHz(), 100.0, 1e-9);
  EXPECT_EQ(t.truth.max_gap_utime, 10000);
  ASSERT_TRUE(t.last_status.has_value());
  EXPECT_EQ(t.last_status->mode, RobotMode::kHolding);
  EXPECT_EQ(t.fault_flags_seen, kRobotFaultCommandStale);
  EXPECT_EQ(t.encoder_pairs, 101);
  EXPECT_NEAR(t.max_encoder_error_rad, 1e-4, 1e-12);
  std::ostringstream out;
  WriteRobotTraffic(t, out);
  EXPECT_NE(out.str().find("final status: mode holding, commands received 100"), std::string::npos)
      << out.str();
}

TEST(RobotLogChecksTest, MetExpectationsPass) {
  RobotLogExpectations expected;
  expected.status_rate_hz = 100.0;
  expected.truth_rate_hz = 95.0;  // within 10 %
  expected.min_received = 100;
  expected.min_stale = 2;
  expected.final_mode = "holding";
  expected.final_position = std::vector<double>{0.1, 0.2};
  expected.max_encoder_error_rad = 2e-4;
  EXPECT_EQ(CheckRobotTraffic(SummarizeRobotTraffic(HundredHzLog()), expected),
            std::vector<std::string>());
}

TEST(RobotLogChecksTest, EachMissedExpectationSaysWhatWasExpectedAndReceived) {
  RobotLogExpectations expected;
  expected.status_rate_hz = 50.0;
  expected.min_received = 101;
  expected.min_rejected = 1;  // none rejected, and no FAULT_COMMAND_REJECTED
  expected.final_mode = "idle";
  expected.final_position = std::vector<double>{0.1};
  expected.max_encoder_error_rad = 1e-5;
  const std::vector<std::string> failures =
      CheckRobotTraffic(SummarizeRobotTraffic(HundredHzLog()), expected);
  EXPECT_TRUE(Lists(failures, "--status-rate: expected 50 Hz +- 10 %, received 100 Hz"));
  EXPECT_TRUE(Lists(failures, "--min-received: expected >= 101, received 100"));
  EXPECT_TRUE(Lists(failures, "--min-rejected: expected >= 1, received 0"));
  EXPECT_TRUE(Lists(failures, "--min-rejected: expected fault flag 4"));
  EXPECT_TRUE(Lists(failures, "--final-mode: expected idle, received holding"));
  EXPECT_TRUE(Lists(failures, "--final-position: expected 1 joints, received 2"));
  EXPECT_TRUE(Lists(failures, "--max-encoder-error: expected status/truth pairs with error <= 1e-05"));
  EXPECT_EQ(failures.size(), 7u);
}

TEST(RobotLogChecksTest, AnEmptyLogFailsTheChecksThatNeedAStatus) {
  RobotLogExpectations expected;
  expected.final_mode = "idle";
  expected.max_encoder_error_rad = 1.0;
  const RobotTraffic t = SummarizeRobotTraffic(BusLog());
  EXPECT_EQ(t.status.RateHz(), 0.0);
  const std::vector<std::string> failures = CheckRobotTraffic(t, expected);
  EXPECT_TRUE(Lists(failures, "no ROBOT_STATUS in the log to check"));
  EXPECT_TRUE(Lists(failures, "received 0 pairs"));
}

TEST(RobotLogChecksTest, RefusedMessagesAreAlwaysAFailure) {
  BusLog log = HundredHzLog();
  log.channels[kRobotStatusChannel].invalid = 3;
  log.channels[kRobotStatusChannel].first_error = "robot_status_t.position: 99 joints";
  log.channels[kRobotCommandChannel].invalid = 5;  // not the robot's report: not counted
  const RobotTraffic t = SummarizeRobotTraffic(log);
  EXPECT_EQ(t.refused, 3);
  ASSERT_EQ(t.refusals.size(), 1u);
  EXPECT_EQ(t.refusals[0],
            "ROBOT_STATUS: 3 messages refused, the first: robot_status_t.position: 99 joints");
  EXPECT_TRUE(Lists(CheckRobotTraffic(t, {}), "3 messages failed to decode"));
}

}  // namespace
}  // namespace pbvs
