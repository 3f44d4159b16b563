#include "control/controller_bus.h"

#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bus/log_reader.h"
#include "bus/log_replay.h"
#include "config/bus_config.h"
#include "control/control_test_fixtures.h"
#include "lcm_bridge/channels.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/robot_translators.h"
#include "lcm_bridge/servo_translators.h"
#include "lcm_bridge/target_translators.h"
#include "test_support/bus_test_support.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

constexpr int64_t kStart = 1000000;         // us, the bus clock at the first message
constexpr int64_t kStatusPeriod = 100000;  // us: PBVS_STATUS at least at 10 Hz
constexpr int64_t kTickPeriod = 20000;     // us: the command rate, 50 Hz

PbvsControllerOptions Options() {
  PbvsControllerOptions options;
  options.X_EO_desired = test::ShippedX_EO_desired();
  options.excitation = test::ShippedExcitation();
  // The base-frame ellipse needs no TARGET_MODEL to start exciting.
  options.excitation_plan = ExcitationPlanKind::kBaseEllipse;
  return options;
}

// The controller, its endpoint (the test key) and the bus, as pbvs_controller wires them.
struct Rig {
  Rig()
      : controller(test::MakeA255ArmOptions(), test::ShippedX_EC(), test::A255HomePosition(),
                   Options()),
        endpoint(test::TestEndpoint("pbvs_controller",
                                    ForJoints(BusGateOptions(), controller.arm().num_joints()))),
        bus(&controller, &endpoint, nullptr, kStatusPeriod) {}
  PbvsController controller;
  BusEndpoint endpoint;
  ControllerBus bus;
};

RobotStatus StatusAt(int64_t utime) {
  RobotStatus status;
  status.joints.utime = utime;
  status.joints.position = test::A255HomePosition();
  status.joints.velocity = Eigen::VectorXd::Zero(status.joints.position.size());
  status.commanded_position = status.joints.position;
  status.mode = RobotMode::kHolding;
  return status;
}

PoseEstimate PoseAt(int64_t utime) {
  PoseEstimate pose;
  pose.utime = utime;
  pose.publish_utime = utime;
  pose.status = PoseEstimateStatus::kTracking;
  pose.X_EO = test::TrueX_EO(SerialArm(test::MakeA255ArmOptions()), test::A255HomePosition(),
                             test::PaperTableX_BO());
  pose.std = PoseVector::Constant(1e-3);
  pose.num_features_used = 5;
  return pose;
}

std::vector<ServoStatus> Statuses(const std::vector<BusEvent>& events) {
  std::vector<ServoStatus> statuses;
  for (const BusEvent& event : test::OnChannel(events, kServoStatusChannel)) {
    statuses.push_back(FromLcm(DecodeLcm<servo_status_t>(event.data)));
  }
  return statuses;
}

TEST(ControllerBusTest, ReadsAndWritesItsChannels) {
  Rig rig;
  for (const char* channel : {kRobotStatusChannel, kTargetModelChannel, kTargetPoseChannel}) {
    EXPECT_TRUE(rig.bus.IsInputChannel(channel)) << channel;
    EXPECT_FALSE(rig.bus.IsOutputChannel(channel)) << channel;
  }
  EXPECT_TRUE(rig.bus.IsOutputChannel(kRobotCommandChannel));
  EXPECT_TRUE(rig.bus.IsOutputChannel(kServoStatusChannel));
  EXPECT_FALSE(rig.bus.IsInputChannel(kImageFeaturesChannel));
}

TEST(ControllerBusTest, AStatusPeriodMustBePositive) {
  PbvsController controller(test::MakeA255ArmOptions(), test::ShippedX_EC(),
                            test::A255HomePosition(), Options());
  BusEndpoint endpoint = test::TestEndpoint("pbvs_controller");
  EXPECT_THROW(ControllerBus(&controller, &endpoint, nullptr, 0), std::invalid_argument);
}

TEST(ControllerBusTest, WaitingItSaysWhyAtTheStatusPeriod) {
  Rig rig;
  test::TestPublisher robot("pbvs_robot_sim", 1);
  const std::vector<uint8_t> bytes = robot.Bytes(kRobotStatusChannel, ToLcm(StatusAt(kStart)));
  EXPECT_TRUE(rig.bus.OnMessage(kRobotStatusChannel, bytes.data(), bytes.size(), kStart).empty());
  std::vector<ServoStatus> statuses;
  int commands = 0;
  for (int64_t t = kStart; t <= kStart + 500000; t += kTickPeriod) {
    const std::vector<BusEvent> events = rig.bus.OnTick(t);
    commands += static_cast<int>(test::OnChannel(events, kRobotCommandChannel).size());
    for (const ServoStatus& s : Statuses(events)) statuses.push_back(s);
  }
  EXPECT_EQ(commands, 0);  // no pose: nothing to servo to
  // 26 ticks over 0.5 s, the status due every 100 ms: 6 or so, never every tick.
  ASSERT_GE(statuses.size(), 5u);
  EXPECT_LE(statuses.size(), 7u);
  for (const ServoStatus& s : statuses) {
    EXPECT_EQ(s.mode, ServoMode::kWait);
    EXPECT_NE(s.reason, ServoReason::kNone);
    EXPECT_FALSE(s.message.empty());
  }
}

TEST(ControllerBusTest, RefusedMessagesAreCountedAndNeverActedOn) {
  Rig rig;
  test::TestPublisher stranger("not the run", 5, test::OtherBusKey());
  const std::vector<uint8_t> unsigned_pose =
      stranger.Bytes(kTargetPoseChannel, ToLcm(PoseAt(kStart)));
  const std::vector<uint8_t> garbage{1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_TRUE(rig.bus.OnMessage(kTargetPoseChannel, unsigned_pose.data(), unsigned_pose.size(),
                                kStart)
                  .empty());
  EXPECT_TRUE(rig.bus.OnMessage(kTargetPoseChannel, garbage.data(), garbage.size(), kStart).empty());
  EXPECT_TRUE(rig.bus.OnMessage(kRobotStatusChannel, garbage.data(), garbage.size(), kStart).empty());
  const BusInputCounters& pose = rig.endpoint.gate().inputs().at(kTargetPoseChannel);
  EXPECT_EQ(pose.unauthenticated, 1);
  EXPECT_EQ(pose.malformed, 1);
  EXPECT_EQ(pose.accepted, 0);
  EXPECT_EQ(rig.endpoint.gate().inputs().at(kRobotStatusChannel).malformed, 1);
  EXPECT_EQ(rig.controller.mode(), ServoMode::kWait);
}

TEST(ControllerBusTest, AnAuthenticPoseWithBadValuesHoldsAndSaysSo) {
  Rig rig;
  test::TestPublisher robot("pbvs_robot_sim", 1), estimator("pbvs_estimator", 2);
  const std::vector<uint8_t> status = robot.Bytes(kRobotStatusChannel, ToLcm(StatusAt(kStart)));
  rig.bus.OnMessage(kRobotStatusChannel, status.data(), status.size(), kStart);
  target_pose_t bad = ToLcm(PoseAt(kStart));
  bad.p_EO[0] = std::numeric_limits<double>::quiet_NaN();
  const std::vector<uint8_t> bytes = estimator.Bytes(kTargetPoseChannel, bad);
  const std::vector<BusEvent> events =
      rig.bus.OnMessage(kTargetPoseChannel, bytes.data(), bytes.size(), kStart + 1000);
  EXPECT_TRUE(test::OnChannel(events, kRobotCommandChannel).empty());
  const std::vector<ServoStatus> statuses = Statuses(events);
  ASSERT_EQ(statuses.size(), 1u);
  EXPECT_NE(statuses[0].message.find("TARGET_POSE rejected"), std::string::npos)
      << statuses[0].message;
  EXPECT_EQ(rig.endpoint.gate().inputs().at(kTargetPoseChannel).invalid, 1);
}

// A log of 1 s: ROBOT_STATUS at 100 Hz, TARGET_POSE at 30 Hz, and a recorded PBVS_STATUS
// (the live controller's own output, not an input).
void WriteRunLog(const std::string& path) {
  test::TestPublisher robot("pbvs_robot_sim", 1), estimator("pbvs_estimator", 2),
      old_controller("pbvs_controller", 3);
  LogWriter log(path);
  for (int64_t t = kStart; t <= kStart + 1000000; t += 1000) {
    if ((t - kStart) % 10000 == 0) {
      const std::vector<uint8_t> b = robot.Bytes(kRobotStatusChannel, ToLcm(StatusAt(t)));
      log.Write(kRobotStatusChannel, b.data(), b.size(), t + 200);
    }
    if ((t - kStart) % 33000 == 0) {
      const std::vector<uint8_t> b = estimator.Bytes(kTargetPoseChannel, ToLcm(PoseAt(t)));
      log.Write(kTargetPoseChannel, b.data(), b.size(), t + 15000);
      const std::vector<uint8_t> s = old_controller.Bytes(kServoStatusChannel, ToLcm(ServoStatus()));
      log.Write(kServoStatusChannel, s.data(), s.size(), t + 15500);
    }
  }
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(ControllerBusTest, ReplaysARecordedRunDeterministicallyAtTheCommandRate) {
  test::TempDir dir;
  const std::string input = (dir.path() / "run.lcmlog").string();
  WriteRunLog(input);
  ReplayOptions options;
  options.tick_period_utime = kTickPeriod;
  std::vector<ReplaySummary> summaries;
  for (const char* name : {"a.lcmlog", "b.lcmlog"}) {
    Rig rig;
    summaries.push_back(ReplayLog(input, (dir.path() / name).string(), &rig.bus, options));
    EXPECT_NE(rig.controller.mode(), ServoMode::kWait) << "a tracking pose at home: it excites";
  }
  EXPECT_EQ(FileBytes((dir.path() / "a.lcmlog").string()),
            FileBytes((dir.path() / "b.lcmlog").string()));
  const ReplaySummary& s = summaries[0];
  EXPECT_EQ(s.input_events.at(kRobotStatusChannel), 101);
  EXPECT_EQ(s.input_events.at(kTargetPoseChannel), 31);
  EXPECT_EQ(s.input_events.count(kServoStatusChannel), 0u);  // the recorded output is not read
  // Ticks every 20 ms of log time from the first event to the last (at 1.0155 s).
  EXPECT_EQ(s.ticks, 1015500 / kTickPeriod + 1);
  // What the replayed controller wrote: its statuses and commands, nothing else.
  LogReader out((dir.path() / "a.lcmlog").string());
  LogRecord record;
  int statuses = 0, commands = 0;
  while (out.Next(&record)) {
    ASSERT_TRUE(record.channel == kServoStatusChannel || record.channel == kRobotCommandChannel)
        << record.channel;
    (record.channel == kServoStatusChannel ? statuses : commands)++;
  }
  EXPECT_EQ(statuses + commands, s.events_written);
  EXPECT_GE(statuses, 31);  // one per pose at least
  EXPECT_GT(commands, 0);
}

}  // namespace
}  // namespace pbvs
