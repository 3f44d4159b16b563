#include "sim/robot/robot_sim_bus.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lcm_bridge/channels.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/robot_translators.h"
#include "robot/a255_test_arm.h"
#include "test_support/bus_test_support.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::Contains;

constexpr int64_t kT0 = 1700000000000000;  // us
constexpr int64_t kMs = 1000;

RobotSimOptions Options() {
  RobotSimOptions options;
  options.robot.arm = test::MakeA255ArmOptions();
  options.robot.home_position = test::A255HomePosition();
  options.robot.encoder_resolution = 1e-4;
  return options;
}

robot_command_t CommandTo(const std::vector<double>& q, int64_t utime) {
  RobotCommand command;
  command.utime = command.source_utime = utime;
  command.position = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<int>(q.size()));
  command.velocity = Eigen::VectorXd::Zero(command.position.size());
  return ToLcm(command);
}

class RobotSimBusTest : public ::testing::Test {
 protected:
  RobotSimBusTest()
      : sim_(Options()), endpoint_(test::TestEndpoint("pbvs_robot_sim")), bus_(&sim_, &endpoint_) {}

  void Send(test::TestPublisher* publisher, const robot_command_t& command, int64_t now) {
    const std::vector<uint8_t> bytes = publisher->Bytes(kRobotCommandChannel, command);
    bus_.OnMessage(kRobotCommandChannel, bytes.data(), bytes.size(), now);
  }
  // Runs 1 ms steps, the controller commanding `q` every 10 ms.
  void Run(test::TestPublisher* controller, const std::vector<double>& q, int ms) {
    for (int k = 0; k < ms; ++k) {
      if (controller != nullptr && k % 10 == 0) Send(controller, CommandTo(q, now_), now_);
      now_ += kMs;
      sim_.Step(0.001, now_);
    }
  }
  RobotStatus DecodedStatus() {
    const BusEvent event = bus_.Status(now_);
    return FromLcm(DecodeLcm<robot_status_t>(event.data));
  }

  RobotSim sim_;
  BusEndpoint endpoint_;
  RobotSimBus bus_;
  int64_t now_ = kT0;
};

TEST_F(RobotSimBusTest, ASecondControllerIsRefusedAndReportedAndNeverMovesTheArm) {
  test::TestPublisher controller("pbvs_controller pid 1", 1), rogue("rogue", 2);
  const std::vector<double> home = {0.0, -0.610865, 0.174533, 0.436332, 0.0};
  Run(&controller, home, 300);
  const Eigen::VectorXd before = sim_.Truth(now_).position;
  for (int k = 0; k < 50; ++k) {  // 0.5 s of a second controller at 100 Hz, +0.3 rad waist
    Send(&rogue, CommandTo({0.3, -0.610865, 0.174533, 0.436332, 0.0}, now_), now_);
    Run(&controller, home, 10);
  }
  EXPECT_LT((sim_.Truth(now_).position - before).cwiseAbs().maxCoeff(), 1e-3);
  const RobotStatus status = DecodedStatus();
  EXPECT_EQ(status.commands_foreign, 50);
  EXPECT_NE(status.fault_flags & kRobotFaultSecondPublisher, 0);
  EXPECT_EQ(status.command_source, "pbvs_controller pid 1");
  EXPECT_TRUE(Contains(status.last_refusal, "second publisher 'rogue'")) << status.last_refusal;
}

TEST_F(RobotSimBusTest, UnsignedAndOtherKeyCommandsAreRefusedAsUnauthenticated) {
  test::TestPublisher unsigned_sender("nobody", 3, std::nullopt);
  test::TestPublisher other_run("another run", 4, test::OtherBusKey());
  Send(&unsigned_sender, CommandTo({0.3, 0, 0, 0, 0}, now_), now_);
  Send(&other_run, CommandTo({0.3, 0, 0, 0, 0}, now_), now_);
  Run(nullptr, {}, 200);
  const RobotStatus status = DecodedStatus();
  EXPECT_EQ(status.commands_unauthenticated, 2);
  EXPECT_NE(status.fault_flags & kRobotFaultCommandUnauthenticated, 0);
  EXPECT_EQ(status.mode, RobotMode::kIdle);
}

TEST_F(RobotSimBusTest, AnInvalidCommandDoesNotMakeItsStreamTheFollowedOne) {
  // A NaN command from a stream heard first must not lock out the real controller.
  test::TestPublisher broken("broken", 5), controller("pbvs_controller pid 1", 1);
  robot_command_t nan_command = CommandTo({0, 0, 0, 0, 0}, now_);
  nan_command.position[0] = std::nan("");
  Send(&broken, nan_command, now_);
  Run(&controller, {0.1, -0.6, 0.2, 0.4, 0.0}, 100);
  const RobotStatus status = DecodedStatus();
  EXPECT_EQ(status.mode, RobotMode::kTracking);
  EXPECT_EQ(status.command_source, "pbvs_controller pid 1");
  EXPECT_EQ(status.commands_foreign, 0);
}

TEST_F(RobotSimBusTest, ControlBytesInASendersSourceNeverReachTheStatus) {
  // A source with a NUL and control bytes: quoted in the refusal, it must still encode (LCM's
  // encoder stops at a NUL) and be shown without them.
  test::TestPublisher controller("pbvs_controller pid 1", 1);
  Run(&controller, {0.0, -0.6, 0.2, 0.4, 0.0}, 50);
  // The generated encoder cannot write a NUL inside a string: patch it into the bytes, then
  // seal them as a holder of the key would.
  test::TestPublisher rogue("roXgue\n\x1b[2J", 6);
  std::vector<uint8_t> bytes = rogue.Bytes(kRobotCommandChannel, CommandTo({0.3, 0, 0, 0, 0}, now_));
  const std::string marker = "roXgue";
  const auto at = std::search(bytes.begin(), bytes.end(), marker.begin(), marker.end());
  ASSERT_NE(at, bytes.end());
  *(at + 2) = 0;
  const MessageMac mac = ComputeMessageMac(test::TestBusKey(), kRobotCommandChannel, bytes.data(),
                                           bytes.size());
  std::copy(mac.begin(), mac.end(), bytes.end() - static_cast<std::ptrdiff_t>(kAuthMacBytes));
  bus_.OnMessage(kRobotCommandChannel, bytes.data(), bytes.size(), now_);
  RobotStatus status;
  ASSERT_NO_THROW(status = DecodedStatus());
  EXPECT_TRUE(Contains(status.last_refusal, "'ro?gue??[2J'")) << status.last_refusal;
  EXPECT_EQ(status.last_refusal.find('\0'), std::string::npos);
}

}  // namespace
}  // namespace pbvs
