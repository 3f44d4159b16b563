// EstimatorBus through the log replay (bus/log_replay.h): what pbvs_estimator --replay runs.
#include "estimator_node/estimator_bus.h"

#include "bus/log_replay.h"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "estimator_node/synthetic_bus_stream.h"
#include "evaluation/bus_log.h"
#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/robot_translators.h"
#include "test_support/bus_test_support.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::StreamEvent;

const test::SyntheticStream& Stream() {
  static const test::SyntheticStream stream = [] {
    test::StreamOptions options;
    options.duration_s = 4.0;
    return test::MakeSyntheticStream(test::PaperDekfScenario(), options);
  }();
  return stream;
}

EstimatorNode MakeNode() {
  const Scenario& s = Stream().scenario;
  return EstimatorNode(s.camera, s.robot, s.target, s.estimator, {});
}

struct RecordedEvent {
  int64_t timestamp;
  std::string channel;
  std::vector<uint8_t> data;
  bool operator==(const RecordedEvent& o) const {
    return timestamp == o.timestamp && channel == o.channel && data == o.data;
  }
};

// The synthetic stream as lcm-logger would record it, plus a message the estimator ignores
// and one it must reject.
void WriteInputLog(const std::string& path) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good());
  auto write = [&](const std::string& channel, const std::vector<uint8_t>& data, int64_t t) {
    lcm::LogEvent event{};
    event.timestamp = t;
    event.channel = channel;
    event.datalen = static_cast<int32_t>(data.size());
    event.data = const_cast<uint8_t*>(data.data());
    ASSERT_EQ(log.writeEvent(&event), 0);
  };
  test::TestPublisher robot("robot", 1), tracker("tracker", 2);
  for (const StreamEvent& e : Stream().events) {
    if (e.kind == StreamEvent::kStatus) {
      write(kRobotStatusChannel, robot.Bytes(kRobotStatusChannel, ToLcm(e.status)), e.receive_utime);
    } else {
      write(kImageFeaturesChannel, tracker.Bytes(kImageFeaturesChannel, ToLcm(e.features)),
            e.receive_utime);
    }
    if (e.frame_index == 10) {
      write("CAMERA_IMAGE_OTHER", {1, 2, 3}, e.receive_utime);
      write(kImageFeaturesChannel, {9, 9, 9}, e.receive_utime);
      write(kTargetPoseChannel, {7, 7}, e.receive_utime);  // the recorded run's own output
    }
  }
}

std::vector<RecordedEvent> ReadLog(const std::string& path) {
  lcm::LogFile log(path, "r");
  EXPECT_TRUE(log.good()) << path;
  std::vector<RecordedEvent> events;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    const auto* bytes = static_cast<const uint8_t*>(e->data);
    events.push_back({e->timestamp, e->channel, std::vector<uint8_t>(bytes, bytes + e->datalen)});
  }
  return events;
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(EstimatorBusReplayTest, TwoReplaysAreByteIdenticalAndEqualTheNodeRunDirectly) {
  test::TempDir dir;
  const std::string input = (dir.path() / "input.lcmlog").string();
  WriteInputLog(input);

  std::vector<ReplaySummary> summaries;
  for (const char* name : {"out1.lcmlog", "out2.lcmlog"}) {
    EstimatorNode node = MakeNode();
    BusEndpoint endpoint = test::TestEndpoint("pbvs_estimator");
    EstimatorBus bus(&node, &endpoint, nullptr);
    summaries.push_back(ReplayLog(input, (dir.path() / name).string(), &bus));
    EXPECT_EQ(bus.counters().image_features_invalid, 1);
    EXPECT_EQ(node.status(), PoseEstimateStatus::kTracking);
  }
  const std::string out1 = FileBytes((dir.path() / "out1.lcmlog").string());
  ASSERT_FALSE(out1.empty());
  EXPECT_EQ(out1, FileBytes((dir.path() / "out2.lcmlog").string()));
  const ReplaySummary& s = summaries.front();
  EXPECT_EQ(s.input_events.at("ROBOT_STATUS"), 401);
  EXPECT_EQ(s.input_events.at("IMAGE_FEATURES"), static_cast<int64_t>(Stream().frames.size()) + 1);
  EXPECT_EQ(s.input_events.size(), 2u);
  EXPECT_EQ(s.events_read, s.input_events.at("ROBOT_STATUS") + s.input_events.at("IMAGE_FEATURES") + 2);
  EXPECT_EQ(s.ticks, s.events_read);  // one tick before each event
  EXPECT_EQ(s.events_copied, 0);
  const std::string counts = "(" + std::to_string(Stream().frames.size() + 1) +
                             " IMAGE_FEATURES, 401 ROBOT_STATUS)";
  EXPECT_NE(DescribeReplay(s).find(counts), std::string::npos)
      << DescribeReplay(s);
  EXPECT_NE(DescribeReplay(s).find("messages written"), std::string::npos);

  // The node driven directly with the same messages and the log's timestamps as its clock.
  EstimatorNode node = MakeNode();
  BusEndpoint endpoint = test::TestEndpoint("pbvs_estimator");
  EstimatorBus bus(&node, &endpoint, nullptr);
  std::vector<RecordedEvent> direct;
  auto add = [&](const std::vector<BusEvent>& events, int64_t t) {
    for (const BusEvent& e : test::WithoutHealth(events)) direct.push_back({t, e.channel, e.data});
  };
  int64_t last = 0;
  for (const RecordedEvent& e : ReadLog(input)) {
    add(bus.OnTick(e.timestamp), e.timestamp);
    add(bus.OnMessage(e.channel, e.data.data(), e.data.size(), e.timestamp), e.timestamp);
    last = e.timestamp;
  }
  add(bus.Flush(last), last);
  const std::vector<RecordedEvent> replayed = ReadLog((dir.path() / "out1.lcmlog").string());
  ASSERT_EQ(replayed.size(), direct.size());
  EXPECT_TRUE(replayed == direct);
  EXPECT_EQ(static_cast<int64_t>(replayed.size()), s.events_written);

  // The output reads back as a bus log (its MACs checked with the run's key); publish_utime
  // is the triggering event's timestamp.
  BusLogOptions read_options;
  read_options.key = test::TestBusKey();
  const BusLog log = ReadBusLog((dir.path() / "out1.lcmlog").string(), read_options);
  EXPECT_TRUE(log.authenticated);
  EXPECT_EQ(log.channels.at("TARGET_POSE").invalid, 0);
  EXPECT_EQ(log.target_pose.size(), Stream().frames.size());
  EXPECT_GE(log.target_model.size(), 2u);
  EXPECT_GT(log.predictions.size(), 100u);
  for (size_t i = 0; i < log.target_pose.size(); ++i) {
    EXPECT_EQ(log.target_pose[i].publish_utime, log.channels.at("TARGET_POSE").receive_utime[i]);
  }
}

TEST(EstimatorBusReplayTest, CopyInputsMakesACompleteLog) {
  test::TempDir dir;
  const std::string input = (dir.path() / "input.lcmlog").string();
  WriteInputLog(input);
  EstimatorNode node = MakeNode();
  BusEndpoint endpoint = test::TestEndpoint("pbvs_estimator");
  EstimatorBus bus(&node, &endpoint, nullptr);
  ReplayOptions options;
  options.copy_inputs = true;
  const std::string output = (dir.path() / "out.lcmlog").string();
  const ReplaySummary s = ReplayLog(input, output, &bus, options);
  // Everything but the recorded run's TARGET_POSE is copied.
  EXPECT_EQ(s.events_copied, s.events_read - 1);
  const BusLog log = ReadBusLog(output);
  EXPECT_EQ(log.robot_status.size(), 401u);
  EXPECT_EQ(log.features.size(), Stream().frames.size());
  EXPECT_EQ(log.target_pose.size(), Stream().frames.size());
  EXPECT_EQ(log.channels.at("TARGET_POSE").invalid, 0);
}

TEST(EstimatorBusReplayTest, MissingFilesThrow) {
  test::TempDir dir;
  EstimatorNode node = MakeNode();
  BusEndpoint endpoint = test::TestEndpoint("pbvs_estimator");
  EstimatorBus bus(&node, &endpoint, nullptr);
  EXPECT_THROW(
      ReplayLog((dir.path() / "none.lcmlog").string(), (dir.path() / "out.lcmlog").string(), &bus),
      std::runtime_error);
  const std::string input = (dir.path() / "input.lcmlog").string();
  WriteInputLog(input);
  EXPECT_THROW(ReplayLog(input, input, &bus), std::runtime_error);
  EXPECT_THROW(ReplayLog(input, (dir.path() / "no_dir" / "out.lcmlog").string(), &bus),
               std::runtime_error);
}

}  // namespace
}  // namespace pbvs
