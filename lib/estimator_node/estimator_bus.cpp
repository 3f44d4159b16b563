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

BusEvent EncodeMessage(const EstimatorNodeMessage& message, BusEndpoint* endpoint) {
  if (const auto* model = std::get_if<ModelEstimate>(&message)) {
    return endpoint->Encode(kTargetModelChannel, ToLcm(*model));
  }
  if (const auto* pose = std::get_if<PoseEstimate>(&message)) {
    return endpoint->Encode(kTargetPoseChannel, ToLcm(*pose));
  }
  return endpoint->Encode(kFeaturePredictionChannel, ToLcm(std::get<FeatureFrame>(message)));
}

}  // namespace

EstimatorBus::EstimatorBus(EstimatorNode* node, BusEndpoint* endpoint, RateLimitedLog* log)
    : node_(node), endpoint_(endpoint), log_(log) {
  endpoint_->gate().Watch(kRobotStatusChannel);
  endpoint_->gate().Watch(kImageFeaturesChannel);
  if (log_ != nullptr) {
    node_->SetEventSink([log](const std::string& kind, const std::string& what, int64_t now_utime) {
      if (IsStateChange(kind)) {
        log->Note(what);
      } else {
        log->Log(kind, what, now_utime);
      }
    });
  }
}

bool EstimatorBus::IsInputChannel(const std::string& channel) const {
  return channel == kRobotStatusChannel || channel == kImageFeaturesChannel;
}

bool EstimatorBus::IsOutputChannel(const std::string& channel) const {
  return channel == kTargetPoseChannel || channel == kTargetModelChannel ||
         channel == kFeaturePredictionChannel;
}

void EstimatorBus::Warn(const std::string& kind, const std::string& what, int64_t now_utime) {
  if (log_ != nullptr) log_->Log(kind, what, now_utime);
}

std::vector<BusEvent> EstimatorBus::OnMessage(const std::string& channel, const void* data,
                                              size_t size, int64_t now_utime) {
  BusGate& gate = endpoint_->gate();
  if (channel == kRobotStatusChannel) {
    RobotStatus status;
    const Admission<robot_status_t> admission =
        gate.Admit<robot_status_t>(channel, data, size, now_utime);
    if (!admission.note.empty() && log_ != nullptr) log_->Note(admission.note);
    try {
      if (!admission) throw std::invalid_argument(admission.reason);
      status = FromLcm(*admission.message, node_->num_joints());
    } catch (const std::invalid_argument& e) {
      if (admission) gate.CountInvalid(channel, e.what());
      ++counters_.robot_status_invalid;
      Warn(std::string("robot_status_") + ToString(admission ? BusRefusal::kInvalid : admission.refusal),
           std::string("rejected a ROBOT_STATUS: ") + e.what(), now_utime);
      return OnTick(now_utime);
    }
    return WithHealth(Encode(node_->OnRobotStatus(status, now_utime), now_utime), now_utime);
  }
  if (channel == kImageFeaturesChannel) {
    FeatureFrame frame;
    const Admission<image_features_t> admission =
        gate.Admit<image_features_t>(channel, data, size, now_utime);
    if (!admission.note.empty() && log_ != nullptr) log_->Note(admission.note);
    try {
      if (!admission) throw std::invalid_argument(admission.reason);
      frame = FromLcm(*admission.message);
    } catch (const std::invalid_argument& e) {
      if (admission) gate.CountInvalid(channel, e.what());
      ++counters_.image_features_invalid;
      Warn(std::string("image_features_") +
               ToString(admission ? BusRefusal::kInvalid : admission.refusal),
           std::string("rejected an IMAGE_FEATURES: ") + e.what(), now_utime);
      return OnTick(now_utime);
    }
    return WithHealth(Encode(node_->OnFeatures(frame, now_utime), now_utime), now_utime);
  }
  ++counters_.other_channels;
  return OnTick(now_utime);
}

std::vector<BusEvent> EstimatorBus::OnTick(int64_t now_utime) {
  return WithHealth(Encode(node_->OnTick(now_utime), now_utime), now_utime);
}

std::vector<BusEvent> EstimatorBus::WithHealth(std::vector<BusEvent> events, int64_t now_utime) {
  if (std::optional<BusEvent> health = endpoint_->HealthIfDue(HealthNote(), now_utime)) {
    events.push_back(std::move(*health));
  }
  return events;
}

std::string EstimatorBus::HealthNote() const {
  const EstimatorNodeCounters& c = node_->counters();
  std::string note = std::to_string(c.frames_processed) + " frames processed, " +
                     std::to_string(c.pose_updates) + " pose updates, " +
                     std::to_string(c.model_updates) + " model updates";
  const std::string warning = node_->estimator().consistency_warning();
  if (!warning.empty()) note = warning + "; " + note;
  if (!endpoint_->has_key()) note = endpoint_->gate().no_key_reason() + "; " + note;
  return note;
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
      events.push_back(EncodeMessage(message, endpoint_));
    } catch (const std::invalid_argument& e) {
      ++counters_.encode_failures;
      Warn("encode_failure",
           std::string("not publishing a ") + ChannelOf(message) + ": " + e.what(), now_utime);
    }
  }
  return events;
}

}  // namespace pbvs
