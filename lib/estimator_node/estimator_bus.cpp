#include "estimator_node/estimator_bus.h"

#include <stdexcept>
#include <utility>

#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/robot_translators.h"
#include "lcm_bridge/target_translators.h"

namespace pbvs {
namespace {

// Node events printed every time (one per state change), the others rate-limited per kind.
bool IsStateChange(const std::string& kind) {
  return kind == "init" || kind == "reinit" || kind == "midpoint" || kind == "status";
}

std::vector<uint8_t> EncodeMessage(const EstimatorNodeMessage& message) {
  if (const auto* model = std::get_if<ModelEstimate>(&message)) {
    return EncodeLcm(ToLcm(*model));
  }
  if (const auto* pose = std::get_if<PoseEstimate>(&message)) return EncodeLcm(ToLcm(*pose));
  return EncodeLcm(ToLcm(std::get<FeatureFrame>(message)));
}

}  // namespace

EstimatorBus::EstimatorBus(EstimatorNode* node, ThrottledLog* log) : node_(node), log_(log) {
  if (log_ != nullptr) {
    node_->SetEventSink([log](const std::string& kind, const std::string& what, int64_t now_utime) {
      if (IsStateChange(kind)) {
        log->Note(what);
      } else {
        log->Report(kind, what, now_utime);
      }
    });
  }
}

bool EstimatorBus::IsInputChannel(const std::string& channel) {
  return channel == kRobotStatusChannel || channel == kImageFeaturesChannel;
}

bool EstimatorBus::IsOutputChannel(const std::string& channel) {
  return channel == kTargetPoseChannel || channel == kTargetModelChannel ||
         channel == kFeaturePredictionChannel;
}

void EstimatorBus::Warn(const std::string& kind, const std::string& what, int64_t now_utime) {
  if (log_ != nullptr) log_->Report(kind, what, now_utime);
}

std::vector<BusEvent> EstimatorBus::OnMessage(const std::string& channel, const void* data,
                                              size_t size, int64_t now_utime) {
  if (channel == kRobotStatusChannel) {
    RobotStatus status;
    try {
      status = FromLcm(DecodeLcm<robot_status_t>(data, size), node_->num_joints());
    } catch (const std::invalid_argument& e) {
      ++counters_.robot_status_invalid;
      Warn("invalid_robot_status", std::string("rejected a ROBOT_STATUS: ") + e.what(), now_utime);
      return Encode(node_->OnTick(now_utime), now_utime);
    }
    return Encode(node_->OnRobotStatus(status, now_utime), now_utime);
  }
  if (channel == kImageFeaturesChannel) {
    FeatureFrame frame;
    try {
      frame = FromLcm(DecodeLcm<image_features_t>(data, size));
    } catch (const std::invalid_argument& e) {
      ++counters_.image_features_invalid;
      Warn("invalid_image_features", std::string("rejected an IMAGE_FEATURES: ") + e.what(),
           now_utime);
      return Encode(node_->OnTick(now_utime), now_utime);
    }
    return Encode(node_->OnFeatures(frame, now_utime), now_utime);
  }
  ++counters_.other_channels;
  return Encode(node_->OnTick(now_utime), now_utime);
}

std::vector<BusEvent> EstimatorBus::OnTick(int64_t now_utime) {
  return Encode(node_->OnTick(now_utime), now_utime);
}

std::vector<BusEvent> EstimatorBus::Flush(int64_t now_utime) {
  return Encode(node_->Flush(now_utime), now_utime);
}

std::vector<BusEvent> EstimatorBus::Encode(std::vector<EstimatorNodeMessage> messages,
                                           int64_t now_utime) {
  std::vector<BusEvent> events;
  events.reserve(messages.size());
  for (const EstimatorNodeMessage& message : messages) {
    try {
      events.push_back({ChannelOf(message), EncodeMessage(message)});
    } catch (const std::invalid_argument& e) {
      ++counters_.encode_failures;
      Warn("encode_failure",
           std::string("not publishing a ") + ChannelOf(message) + ": " + e.what(), now_utime);
    }
  }
  return events;
}

}  // namespace pbvs
