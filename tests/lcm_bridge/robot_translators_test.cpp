#include "lcm_bridge/robot_translators.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "lcm_bridge/lcm_test_helpers.h"

namespace pbvs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

RobotStatus MakeStatus() {
  RobotStatus status;
  status.joints.utime = 1'234'567'890;
  status.joints.position = (Eigen::VectorXd(5) << 0.1, -0.7, 1.3, -2.9, 3.1).finished();
  status.joints.velocity = (Eigen::VectorXd(5) << 0.01, 0.0, -0.25, 1e-9, 0.5).finished();
  status.commanded_position = (Eigen::VectorXd(5) << 0.11, -0.69, 1.29, -2.8, 3.0).finished();
  status.mode = RobotMode::kTracking;
  status.fault_flags = kRobotFaultJointLimitClamped | kRobotFaultCommandRejected;
  status.commands_received = 1000;
  status.commands_rejected = 3;
  status.commands_clamped = 7;
  status.commands_stale = 2;
  status.last_command_utime = 1'234'500'000;
  return status;
}

RobotCommand MakeCommand() {
  RobotCommand command;
  command.utime = 2'000'000;
  command.source_utime = 1'966'667;
  command.position = (Eigen::VectorXd(5) << 0.2, 0.3, -0.4, 0.5, -0.6).finished();
  command.velocity = (Eigen::VectorXd(5) << -0.02, 0.03, 0.0, 0.05, 1.0 / 3.0).finished();
  return command;
}

TEST(RobotTranslatorsTest, StatusRoundTripThroughBytesIsExact) {
  const RobotStatus sent = MakeStatus();
  const RobotStatus received = FromLcm(test::EncodeDecode(ToLcm(sent)));
  EXPECT_EQ(received.joints.utime, sent.joints.utime);
  EXPECT_TRUE(received.joints.position == sent.joints.position);
  EXPECT_TRUE(received.joints.velocity == sent.joints.velocity);
  EXPECT_TRUE(received.commanded_position == sent.commanded_position);
  EXPECT_EQ(received.mode, sent.mode);
  EXPECT_EQ(received.fault_flags, sent.fault_flags);
  EXPECT_EQ(received.commands_received, sent.commands_received);
  EXPECT_EQ(received.commands_rejected, sent.commands_rejected);
  EXPECT_EQ(received.commands_clamped, sent.commands_clamped);
  EXPECT_EQ(received.commands_stale, sent.commands_stale);
  EXPECT_EQ(received.last_command_utime, sent.last_command_utime);
}

TEST(RobotTranslatorsTest, StatusUsesTheLcmConstants) {
  const robot_status_t message = ToLcm(MakeStatus());
  EXPECT_EQ(message.num_joints, 5);
  EXPECT_EQ(message.mode, robot_status_t::MODE_TRACKING);
  EXPECT_EQ(message.fault_flags,
            robot_status_t::FAULT_JOINT_LIMIT_CLAMPED | robot_status_t::FAULT_COMMAND_REJECTED);
  for (RobotMode mode :
       {RobotMode::kIdle, RobotMode::kHolding, RobotMode::kTracking, RobotMode::kFault}) {
    RobotStatus status = MakeStatus();
    status.mode = mode;
    EXPECT_EQ(FromLcm(test::EncodeDecode(ToLcm(status))).mode, mode);
  }
}

TEST(RobotTranslatorsTest, StatusWithNoJointsRoundTrips) {
  RobotStatus status;
  const RobotStatus received = FromLcm(test::EncodeDecode(ToLcm(status)));
  EXPECT_EQ(received.joints.position.size(), 0);
  EXPECT_EQ(received.mode, RobotMode::kIdle);
}

TEST(RobotTranslatorsTest, StatusFromLcmRejectsSizeMismatches) {
  const robot_status_t good = ToLcm(MakeStatus());
  robot_status_t message = good;
  message.position.pop_back();
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.position: expected 5 entries");
  message = good;
  message.velocity.push_back(0.0);
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.velocity");
  message = good;
  message.commanded_position.clear();
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.commanded_position");
  message = good;
  message.num_joints = 6;
  EXPECT_REJECTED(FromLcm(message), "received 5");
  message = good;
  message.num_joints = -1;
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.num_joints");
  EXPECT_REJECTED(FromLcm(good, /* expected_num_joints = */ 6),
                  "robot_status_t.num_joints: expected 6 joints");
  EXPECT_NO_THROW(FromLcm(good, 5));
}

TEST(RobotTranslatorsTest, StatusFromLcmRejectsNonFiniteValues) {
  const robot_status_t good = ToLcm(MakeStatus());
  robot_status_t message = good;
  message.position[2] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.position[2]: expected a finite number");
  message = good;
  message.velocity[0] = kInf;
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.velocity[0]");
  message = good;
  message.commanded_position[4] = -kInf;
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.commanded_position[4]");
}

TEST(RobotTranslatorsTest, StatusFromLcmRejectsUnknownModesFlagsAndNegativeCounters) {
  const robot_status_t good = ToLcm(MakeStatus());
  robot_status_t message = good;
  message.mode = 4;
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.mode: expected one of MODE_IDLE (0)");
  message = good;
  message.mode = -1;
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.mode");
  message = good;
  message.fault_flags = 32;  // above every defined flag
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.fault_flags");
  message = good;
  message.commands_rejected = -1;
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.commands_rejected");
  message = good;
  message.utime = -5;
  EXPECT_REJECTED(FromLcm(message), "robot_status_t.utime");
}

TEST(RobotTranslatorsTest, StatusToLcmRefusesToSendBadValues) {
  RobotStatus status = MakeStatus();
  status.joints.velocity.resize(4);
  EXPECT_REJECTED(ToLcm(status), "RobotStatus.joints.velocity: expected 5 entries");
  status = MakeStatus();
  status.commanded_position.resize(6);
  EXPECT_REJECTED(ToLcm(status), "RobotStatus.commanded_position");
  status = MakeStatus();
  status.joints.position[1] = kNaN;
  EXPECT_REJECTED(ToLcm(status), "position[1]: expected a finite number");
  status = MakeStatus();
  status.mode = static_cast<RobotMode>(9);
  EXPECT_REJECTED(ToLcm(status), "mode");
}

TEST(RobotTranslatorsTest, CommandRoundTripThroughBytesIsExact) {
  const RobotCommand sent = MakeCommand();
  const RobotCommand received = FromLcm(test::EncodeDecode(ToLcm(sent)), 5);
  EXPECT_EQ(received.utime, sent.utime);
  EXPECT_EQ(received.source_utime, sent.source_utime);
  EXPECT_TRUE(received.position == sent.position);
  EXPECT_TRUE(received.velocity == sent.velocity);
}

TEST(RobotTranslatorsTest, CommandFromLcmRejectsBadInput) {
  const robot_command_t good = ToLcm(MakeCommand());
  robot_command_t message = good;
  message.velocity.pop_back();
  EXPECT_REJECTED(FromLcm(message), "robot_command_t.velocity: expected 5 entries");
  message = good;
  message.position[3] = kNaN;
  EXPECT_REJECTED(FromLcm(message), "robot_command_t.position[3]");
  message = good;
  message.velocity[0] = kInf;
  EXPECT_REJECTED(FromLcm(message), "robot_command_t.velocity[0]");
  message = good;
  message.source_utime = -1;
  EXPECT_REJECTED(FromLcm(message), "robot_command_t.source_utime");
  // A driver for a 6-joint arm must refuse a 5-joint command rather than guess.
  EXPECT_REJECTED(FromLcm(good, 6), "robot_command_t.num_joints: expected 6 joints");
}

TEST(RobotTranslatorsTest, CommandToLcmRefusesToSendBadValues) {
  RobotCommand command = MakeCommand();
  command.velocity.resize(3);
  EXPECT_REJECTED(ToLcm(command), "RobotCommand.velocity: expected 5 entries");
  command = MakeCommand();
  command.velocity[2] = kNaN;
  EXPECT_REJECTED(ToLcm(command), "robot_command_t.velocity[2]");
}

}  // namespace
}  // namespace pbvs
