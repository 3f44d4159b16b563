#include "monitor/status_bus.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bus/process_health.h"
#include "lcm_bridge/servo_translators.h"
#include "lcm_bridge/target_translators.h"
#include "test_support/bus_test_support.h"

namespace pbvs {
namespace {

constexpr int64_t kNow = 1000000000;  // utime

ServoStatus Servo(ServoMode mode) {
  ServoStatus status;
  status.utime = kNow;
  status.publish_utime = kNow;
  status.mode = mode;
  return status;
}

ProcessHealth Health(const std::string& process, const std::string& note) {
  ProcessHealth health;
  health.utime = kNow;
  health.process = process;
  health.pid = 7;
  health.note = note;
  return health;
}

class StatusBusTest : public testing::Test {
 protected:
  StatusBusTest() : status_({}, kNow, 60.0), bus_(&status_, {}, test::TestBusKey(), "") {}
  template <typename Message>
  std::string Send(test::TestPublisher* publisher, const std::string& channel,
                   const Message& message) {
    const std::vector<uint8_t> bytes = publisher->Bytes(channel, message);
    return bus_.OnMessage(channel, bytes.data(), bytes.size(), kNow);
  }
  RunStatus status_;
  StatusBus bus_;
};

TEST_F(StatusBusTest, SignedMessagesReachTheStatus) {
  test::TestPublisher controller("pbvs_controller", 1);
  EXPECT_EQ(Send(&controller, "PBVS_STATUS", ToLcm(Servo(ServoMode::kServo))), "");
  test::TestPublisher estimator("pbvs_estimator", 2);
  PoseEstimate pose;
  pose.utime = kNow - 20000;
  pose.publish_utime = kNow;
  pose.status = PoseEstimateStatus::kTracking;
  pose.num_features_used = 5;
  EXPECT_EQ(Send(&estimator, "TARGET_POSE", ToLcm(pose)), "");
  const RunStatusSnapshot s = status_.Take(kNow);
  EXPECT_EQ(*s.mode, ServoMode::kServo);
  EXPECT_EQ(s.features_used, 5);
  EXPECT_EQ(bus_.refused(), 0);
}

TEST_F(StatusBusTest, ForgedMalformedAndSecondPublishersNeverReachTheStatus) {
  test::TestPublisher rogue("pbvs_controller", 1, test::OtherBusKey());
  EXPECT_NE(Send(&rogue, "PBVS_STATUS", ToLcm(Servo(ServoMode::kConverged))), "");
  const std::vector<uint8_t> junk(40, 0xff);
  EXPECT_NE(bus_.OnMessage("PBVS_STATUS", junk.data(), junk.size(), kNow), "");
  EXPECT_NE(bus_.OnMessage("PBVS_STATUS", nullptr, 0, kNow), "");
  EXPECT_FALSE(status_.Take(kNow).mode.has_value());

  test::TestPublisher controller("pbvs_controller", 1);
  EXPECT_EQ(Send(&controller, "PBVS_STATUS", ToLcm(Servo(ServoMode::kServo))), "");
  test::TestPublisher second("another controller", 3);
  EXPECT_NE(Send(&second, "PBVS_STATUS", ToLcm(Servo(ServoMode::kConverged))), "");
  EXPECT_EQ(*status_.Take(kNow).mode, ServoMode::kServo);
  EXPECT_EQ(bus_.refused(), 4);
}

TEST_F(StatusBusTest, EveryProcessesHealthIsFollowedOnItsOwn) {
  test::TestPublisher tracker("pbvs_tracker pid 7", 4);
  test::TestPublisher estimator("pbvs_estimator pid 8", 5);
  EXPECT_EQ(Send(&tracker, "PBVS_HEALTH", ToLcm(Health("pbvs_tracker", MissedImagesNote(2)), 4096)),
            "");
  EXPECT_EQ(Send(&estimator, "PBVS_HEALTH", ToLcm(Health("pbvs_estimator", ""), 4096)), "");
  EXPECT_EQ(status_.Take(kNow).missed_images, 2);
  EXPECT_EQ(bus_.refused(), 0);
  // A flood of invented publishers is bounded: past the limit they are refused unread.
  for (size_t i = 0; i < StatusBus::kMaxHealthSources + 5; ++i) {
    test::TestPublisher invented("invented " + std::to_string(i), 100 + i);
    Send(&invented, "PBVS_HEALTH", ToLcm(Health("invented", ""), 4096));
  }
  EXPECT_EQ(bus_.refused(), 7);  // 64 gates in all: the two above and 62 invented
}

}  // namespace
}  // namespace pbvs
