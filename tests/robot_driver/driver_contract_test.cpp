#include "robot_driver/driver_contract.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "robot/a255_test_arm.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

constexpr int64_t kT0 = 1700000000000000;  // us
constexpr int64_t kMs = 1000;              // us

DriverContractOptions Options() {
  DriverContractOptions options;
  options.joints = test::MakeA255ArmOptions().joints;
  options.command_expiry_s = 0.1;
  options.limit_margin = 0.01;
  options.max_acceleration = Eigen::VectorXd::Constant(5, 5.0);
  return options;
}

RobotCommand Command(const Eigen::VectorXd& position, int64_t utime) {
  RobotCommand command;
  command.utime = command.source_utime = utime;
  command.position = position;
  command.velocity = Eigen::VectorXd::Zero(position.size());
  return command;
}

JointState Joints(const Eigen::VectorXd& q, int64_t utime) {
  return {utime, q, Eigen::VectorXd::Zero(q.size())};
}

TEST(DriverContractOptionsTest, MaxStepIsDerivedFromTheSpeedTheExpiryAndTheBrakingDistance) {
  DriverContractOptions options = Options();
  const Eigen::VectorXd step = options.MaxStep();
  for (int i = 0; i < 5; ++i) {
    const double v = options.joints[i].max_velocity;
    EXPECT_DOUBLE_EQ(step[i], v * 0.1 + v * v / 10.0);
  }
  options.max_step = Eigen::VectorXd::Constant(5, 0.05);
  EXPECT_EQ(options.MaxStep(), options.max_step);
}

TEST(DriverContractOptionsTest, ValidateNamesWhatIsWrong) {
  auto error_of = [](const DriverContractOptions& options) {
    return test::ErrorOf<std::invalid_argument>([&] { options.Validate(); });
  };
  DriverContractOptions options = Options();
  options.command_expiry_s = 0.0;
  EXPECT_TRUE(Contains(error_of(options), "command_expiry_s: expected a time > 0 s, received 0"));
  options = Options();
  options.max_step = Eigen::VectorXd::Constant(3, 0.1);
  EXPECT_TRUE(Contains(error_of(options), "max_step: expected 5 entries"));
  options = Options();
  options.max_acceleration[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(error_of(options), "max_acceleration[2]"));
  options = Options();
  options.limit_margin = 10.0;
  EXPECT_TRUE(Contains(error_of(options), "a margin below half of joint"));
  options = Options();
  options.joints.clear();
  EXPECT_TRUE(Contains(error_of(options), "at least 1 joint"));
}

TEST(DriverContractTest, AFeedForwardBeyondTheSpeedLimitIsClampedAndReported) {
  DriverContract contract(Options());
  const Eigen::VectorXd home = test::A255HomePosition();
  RobotCommand command = Command(home, kT0);
  command.velocity[3] = -7.0;
  const CommandResult result = contract.HandleCommand(command, home, kT0);
  EXPECT_EQ(result.outcome, CommandOutcome::kClamped);
  EXPECT_TRUE(result.move);
  EXPECT_EQ(result.velocity[3], -Options().joints[3].max_velocity);
  EXPECT_TRUE(Contains(result.reason, "velocity -7 -> -2.5 rad/s")) << result.reason;
  const RobotStatus status = contract.Status(Joints(home, kT0), result.setpoint);
  EXPECT_EQ(status.commands_clamped, 1);
  EXPECT_EQ(status.fault_flags, kRobotFaultJointLimitClamped);
  EXPECT_EQ(contract.Status(Joints(home, kT0), result.setpoint).fault_flags, kRobotFaultNone);
}

TEST(DriverContractTest, TheStepLimitAppliesAfterTheJointLimitsSoTheSetpointStaysInside) {
  DriverContractOptions options = Options();
  options.max_step = Eigen::VectorXd::Constant(5, 0.2);
  DriverContract contract(options);
  Eigen::VectorXd measured = test::A255HomePosition();
  measured[1] = options.joints[1].max_position - 0.05;  // near the limit
  Eigen::VectorXd target = measured;
  target[1] += 1.0;  // beyond the limit and beyond the step
  target[0] -= 0.5;  // beyond the step only
  const CommandResult result = contract.HandleCommand(Command(target, kT0), measured, kT0);
  EXPECT_EQ(result.outcome, CommandOutcome::kClamped);
  EXPECT_DOUBLE_EQ(result.setpoint[1], options.joints[1].max_position - 0.01);
  EXPECT_DOUBLE_EQ(result.setpoint[0], measured[0] - 0.2);
  EXPECT_EQ(result.setpoint[2], measured[2]);
}

TEST(DriverContractTest, AnArmFaultRejectsCommandsUntilItClears) {
  DriverContract contract(Options());
  const Eigen::VectorXd home = test::A255HomePosition();
  EXPECT_TRUE(contract.HandleCommand(Command(home, kT0), home, kT0).move);
  contract.SetArmFault("emergency stop pressed", kT0 + kMs);
  EXPECT_EQ(contract.mode(), RobotMode::kFault);
  const CommandResult refused = contract.HandleCommand(Command(home, kT0 + 2 * kMs), home, kT0 + 2 * kMs);
  EXPECT_EQ(refused.outcome, CommandOutcome::kRejected);
  EXPECT_FALSE(refused.move);
  EXPECT_TRUE(Contains(refused.reason, "emergency stop pressed"));
  // A fault is not a timeout: the mode stays FAULT, nothing more to stop.
  EXPECT_FALSE(contract.CheckTimeout(kT0 + 500 * kMs));
  const RobotStatus status = contract.Status(Joints(home, kT0), home);
  EXPECT_EQ(status.mode, RobotMode::kFault);
  EXPECT_TRUE(Contains(status.last_refusal, "arm fault: emergency stop pressed"));
  contract.ClearArmFault(kT0 + 600 * kMs);
  EXPECT_EQ(contract.mode(), RobotMode::kHolding);
  EXPECT_TRUE(contract.HandleCommand(Command(home, kT0 + 601 * kMs), home, kT0 + 601 * kMs).move);
  EXPECT_EQ(contract.mode(), RobotMode::kTracking);
}

TEST(DriverContractTest, ABrokenReadingIsTheArmsFaultNotTheCommands) {
  DriverContract contract(Options());
  Eigen::VectorXd reading = test::A255HomePosition();
  reading[4] = std::numeric_limits<double>::infinity();
  const CommandResult result =
      contract.HandleCommand(Command(test::A255HomePosition(), kT0), reading, kT0);
  EXPECT_EQ(result.outcome, CommandOutcome::kRejected);
  EXPECT_FALSE(result.move);
  EXPECT_EQ(contract.mode(), RobotMode::kFault);
}

TEST(DriverContractTest, TheTimeoutHoldsOnceAndAnExpiredCommandStopsATrackingArm) {
  DriverContract contract(Options());
  const Eigen::VectorXd home = test::A255HomePosition();
  // From IDLE an expired command stops nothing: the arm already holds its start.
  EXPECT_FALSE(contract.HandleCommand(Command(home, kT0 - 200 * kMs), home, kT0).stop);
  EXPECT_TRUE(contract.HandleCommand(Command(home, kT0), home, kT0).move);
  EXPECT_FALSE(contract.CheckTimeout(kT0 + 100 * kMs));  // exactly the expiry: still fresh
  EXPECT_TRUE(contract.CheckTimeout(kT0 + 100 * kMs + 1));
  EXPECT_FALSE(contract.CheckTimeout(kT0 + 200 * kMs));  // once
  EXPECT_EQ(contract.mode(), RobotMode::kHolding);
  EXPECT_TRUE(contract.HandleCommand(Command(home, kT0 + 300 * kMs), home, kT0 + 300 * kMs).move);
  const CommandResult expired =
      contract.HandleCommand(Command(home, kT0 + 100 * kMs), home, kT0 + 301 * kMs);
  EXPECT_EQ(expired.outcome, CommandOutcome::kStale);
  EXPECT_TRUE(expired.stop);
  EXPECT_EQ(contract.mode(), RobotMode::kHolding);
}

TEST(DriverContractTest, ANewStreamDoesNotSetOffTheTimeout) {
  DriverContract contract(Options());
  const Eigen::VectorXd home = test::A255HomePosition();
  EXPECT_TRUE(contract.HandleCommand(Command(home, kT0), home, kT0).move);
  contract.SetCommandSource("pbvs_controller pid 7");  // the gate follows its stream
  EXPECT_FALSE(contract.CheckTimeout(kT0 + 50 * kMs));
  EXPECT_EQ(contract.mode(), RobotMode::kTracking);
  EXPECT_EQ(contract.Status(Joints(home, kT0), home).commands_stale, 0);
}

}  // namespace
}  // namespace pbvs
