#include "estimator_node/estimator_bus.h"

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimator_node/synthetic_bus_stream.h"
#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/robot_translators.h"
#include "lcm_bridge/target_translators.h"
#include "test_support/bus_test_support.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::StreamEvent;

const test::SyntheticStream& Stream() {
  static const test::SyntheticStream stream = [] {
    test::StreamOptions options;
    options.duration_s = 3.0;
    return test::MakeSyntheticStream(test::PaperDekfScenario(), options);
  }();
  return stream;
}

EstimatorNode MakeNode() {
  const Scenario& s = Stream().scenario;
  return EstimatorNode(s.camera, s.robot, s.target, s.estimator, {});
}

const char* Channel(const StreamEvent& event) {
  return event.kind == StreamEvent::kStatus ? kRobotStatusChannel : kImageFeaturesChannel;
}
std::vector<uint8_t> Bytes(const StreamEvent& event, test::TestPublisher* publisher) {
  return event.kind == StreamEvent::kStatus ? publisher->Bytes(Channel(event), ToLcm(event.status))
                                            : publisher->Bytes(Channel(event), ToLcm(event.features));
}

TEST(EstimatorBusTest, DecodesRunsTheNodeAndEncodesWhatItPublishes) {
  EstimatorNode node = MakeNode();
  BusEndpoint endpoint = test::TestEndpoint("pbvs_estimator");
  EstimatorBus bus(&node, &endpoint, nullptr);
  test::TestPublisher robot("robot", 1), tracker("tracker", 2);
  std::vector<BusEvent> published;
  for (const StreamEvent& event : Stream().events) {
    const std::vector<uint8_t> bytes =
        Bytes(event, event.kind == StreamEvent::kStatus ? &robot : &tracker);
    for (BusEvent& e :
         bus.OnMessage(Channel(event), bytes.data(), bytes.size(), event.receive_utime)) {
      published.push_back(std::move(e));
    }
  }
  int poses = 0, models = 0, predictions = 0, health = 0;
  for (const BusEvent& e : published) {
    // Everything the estimator publishes is signed with the run's key.
    EXPECT_TRUE(MessageMacMatches(test::TestBusKey(), e.channel, e.data.data(), e.data.size()))
        << e.channel;
    if (e.channel == kHealthChannel) {
      ++health;
      continue;
    }
    if (e.channel == kTargetPoseChannel) {
      ++poses;
      EXPECT_NO_THROW(FromLcm(DecodeLcm<target_pose_t>(e.data)));
    } else if (e.channel == kTargetModelChannel) {
      ++models;
      EXPECT_NO_THROW(FromLcm(DecodeLcm<target_model_t>(e.data)));
    } else {
      ASSERT_EQ(e.channel, kFeaturePredictionChannel);
      ++predictions;
      EXPECT_NO_THROW(FromLcm(DecodeLcm<image_features_t>(e.data)));
    }
  }
  EXPECT_EQ(poses, static_cast<int>(Stream().frames.size()));
  EXPECT_GE(models, 2);  // initialisation and the model update at 2 s
  EXPECT_EQ(predictions, poses);
  EXPECT_GE(health, 3);  // once a second over the 3 s stream
  EXPECT_EQ(bus.counters().robot_status_invalid, 0);
  EXPECT_EQ(bus.counters().image_features_invalid, 0);
  EXPECT_EQ(node.status(), PoseEstimateStatus::kTracking);
}

TEST(EstimatorBusTest, MalformedMessagesAreCountedAndLoggedRateLimited) {
  EstimatorNode node = MakeNode();
  std::ostringstream out;
  RateLimitedLog log(&out, "test: ");
  BusEndpoint endpoint = test::TestEndpoint("pbvs_estimator");
  EstimatorBus bus(&node, &endpoint, &log);
  test::TestPublisher publisher;
  const std::vector<uint8_t> garbage = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(test::WithoutHealth(bus.OnMessage(kImageFeaturesChannel, garbage.data(),
                                                  garbage.size(), 1000 * i))
                    .empty());
    EXPECT_TRUE(test::WithoutHealth(
                    bus.OnMessage(kRobotStatusChannel, garbage.data(), garbage.size(), 1000 * i))
                    .empty());
  }
  // A well-formed message that fails validation: a duplicated label; a wrong joint count.
  const StreamEvent* frame_event = nullptr;
  for (const StreamEvent& e : Stream().events) {
    if (e.kind == StreamEvent::kFeatures) frame_event = &e;
  }
  ASSERT_NE(frame_event, nullptr);
  image_features_t features = ToLcm(frame_event->features);
  features.features.push_back(features.features.front());
  features.num_features += 1;
  std::vector<uint8_t> bytes = publisher.Bytes(kImageFeaturesChannel, features);
  bus.OnMessage(kImageFeaturesChannel, bytes.data(), bytes.size(), frame_event->receive_utime);
  robot_status_t status = ToLcm(Stream().events.front().status);
  status.num_joints = 2;
  status.position.resize(2);
  status.velocity.resize(2);
  status.commanded_position.resize(2);
  bytes = publisher.Bytes(kRobotStatusChannel, status);
  bus.OnMessage(kRobotStatusChannel, bytes.data(), bytes.size(), Stream().events.front().receive_utime);
  bus.OnMessage("SOMETHING_ELSE", bytes.data(), bytes.size(), 20000);

  EXPECT_EQ(bus.counters().image_features_invalid, 11);
  EXPECT_EQ(bus.counters().robot_status_invalid, 11);
  EXPECT_EQ(bus.counters().other_channels, 1);
  EXPECT_EQ(node.counters().frames_received, 0);
  EXPECT_EQ(node.counters().robot_status_received, 0);
  // One line per kind within the 5 s interval.
  const std::string text = out.str();
  EXPECT_TRUE(Contains(text, "test: rejected an IMAGE_FEATURES: IMAGE_FEATURES: DecodeLcm<"));
  EXPECT_TRUE(Contains(text, "test: rejected a ROBOT_STATUS: ROBOT_STATUS: DecodeLcm<"));
  EXPECT_TRUE(Contains(text, "labels"));       // the duplicated label, by the translator
  EXPECT_TRUE(Contains(text, "joints"));       // the wrong joint count
  EXPECT_TRUE(Contains(text, "following 'test publisher'"));  // the stream, noted once
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 6) << text;
  EXPECT_EQ(log.total("image_features_malformed"), 10);
  EXPECT_EQ(log.total("image_features_invalid"), 1);
  // The gate's counters (PBVS_HEALTH) say the same.
  const BusInputCounters& features_in = endpoint.gate().inputs().at(kImageFeaturesChannel);
  EXPECT_EQ(features_in.malformed, 10);
  EXPECT_EQ(features_in.invalid, 1);
  // Let through by the gate, refused by the translator: counted invalid, not accepted, and
  // its stream is not followed for it.
  EXPECT_EQ(features_in.accepted, 0);
  EXPECT_EQ(features_in.stream_source, "");
  // After the interval the next one is printed with the count held back.
  bus.OnMessage(kImageFeaturesChannel, garbage.data(), garbage.size(), 6000000);
  EXPECT_TRUE(Contains(out.str(), "(9 more since the last report)"));
}

TEST(EstimatorBusTest, Channels) {
  EstimatorNode node = MakeNode();
  BusEndpoint endpoint = test::TestEndpoint("pbvs_estimator");
  const EstimatorBus bus(&node, &endpoint, nullptr);
  EXPECT_TRUE(bus.IsInputChannel("ROBOT_STATUS"));
  EXPECT_TRUE(bus.IsInputChannel("IMAGE_FEATURES"));
  EXPECT_FALSE(bus.IsInputChannel("TARGET_POSE"));
  EXPECT_TRUE(bus.IsOutputChannel("TARGET_POSE"));
  EXPECT_TRUE(bus.IsOutputChannel("TARGET_MODEL"));
  EXPECT_TRUE(bus.IsOutputChannel("FEATURE_PREDICTION"));
  EXPECT_FALSE(bus.IsOutputChannel("SIM_TRUTH"));
}

}  // namespace
}  // namespace pbvs
