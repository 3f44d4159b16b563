#include "evaluation/bus_log.h"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <string>
#include <vector>

#include "lcm_bridge/channels.h"
#include "lcm_bridge/robot_translators.h"
#include "robot/a255_test_arm.h"
#include "test_support/bus_test_support.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

// One publisher's ROBOT_STATUS with sequence numbers 1..10 written with gaps and out of
// order: 4 and 8 never written, 6 written after 7.
TEST(BusLogTest, CountsLostAndReorderedMessagesFromTheSequenceNumbers) {
  test::TempDir dir;
  const std::string path = (dir.path() / "run.lcmlog").string();
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    test::TestPublisher robot("robot", 1);
    std::vector<std::vector<uint8_t>> messages;
    const int64_t t0 = 1700000000000000;
    for (int k = 1; k <= 10; ++k) {
      RobotStatus status;
      status.joints = {t0 + k * 10000, test::A255HomePosition(), Eigen::VectorXd::Zero(5)};
      status.commanded_position = test::A255HomePosition();
      messages.push_back(robot.Bytes(kRobotStatusChannel, ToLcm(status)));
    }
    std::vector<int> order = {1, 2, 3, 5, 7, 6, 9, 10};
    int64_t t = t0;
    auto write = [&](const std::vector<uint8_t>& data) {
      lcm::LogEvent event{};
      event.timestamp = (t += 10000) + 500;
      event.channel = kRobotStatusChannel;
      event.datalen = static_cast<int32_t>(data.size());
      event.data = const_cast<uint8_t*>(data.data());
      ASSERT_EQ(log.writeEvent(&event), 0);
    };
    for (int k : order) write(messages[static_cast<size_t>(k - 1)]);
  }
  BusLogOptions options;
  options.look_for_key_beside_log = false;
  const BusLog log = ReadBusLog(path, options);
  const ChannelRecord& record = log.channels.at(kRobotStatusChannel);
  EXPECT_EQ(record.sequence_span, 10);
  EXPECT_EQ(record.sequence_lost, 2);
  EXPECT_EQ(record.sequence_reordered, 1);
  EXPECT_DOUBLE_EQ(record.LossRate(), 0.2);
}

}  // namespace
}  // namespace pbvs
