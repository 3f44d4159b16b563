#include "control/controller_bus.h"

#include <stdexcept>

#include "lcm_bridge/channels.h"
#include "lcm_bridge/bus_names.h"
#include "lcm_bridge/robot_translators.h"
#include "lcm_bridge/servo_translators.h"
#include "lcm_bridge/target_translators.h"

namespace pbvs {

ControllerBus::ControllerBus(PbvsController* controller, BusEndpoint* endpoint, RateLimitedLog* log,
                             int64_t status_period_utime)
    : controller_(controller),
      endpoint_(endpoint),
      log_(log),
      status_period_utime_(status_period_utime) {
  if (status_period_utime <= 0) {
    throw std::invalid_argument("controller bus: status period: expected > 0 us, received " +
                                std::to_string(status_period_utime));
  }
  endpoint_->gate().Watch(kRobotStatusChannel);
  endpoint_->gate().Watch(kTargetModelChannel);
  endpoint_->gate().Watch(kTargetPoseChannel);
}

bool ControllerBus::IsInputChannel(const std::string& channel) const {
  return channel == kRobotStatusChannel || channel == kTargetModelChannel ||
         channel == kTargetPoseChannel;
}

bool ControllerBus::IsOutputChannel(const std::string& channel) const {
  return channel == kRobotCommandChannel || channel == kServoStatusChannel;
}

void ControllerBus::Refused(const std::string& kind, const std::string& reason,
                            int64_t now_utime) {
  if (log_ != nullptr) log_->Log(kind, "ignoring " + reason, now_utime);
}

template <typename LcmMessage>
std::optional<LcmMessage> ControllerBus::Admit(const std::string& channel, const char* kind,
                                               const void* data, std::size_t size,
                                               int64_t now_utime) {
  const Admission<LcmMessage> admission =
      endpoint_->gate().Admit<LcmMessage>(channel, data, size, now_utime);
  if (!admission.note.empty() && log_ != nullptr) log_->Note(admission.note);
  if (!admission) {
    Refused(std::string(kind) + "_" + ToString(admission.refusal), admission.reason, now_utime);
    return std::nullopt;
  }
  return *admission.message;
}

void ControllerBus::Invalid(const std::string& channel, const char* kind, const std::string& what,
                            int64_t now_utime) {
  endpoint_->gate().CountInvalid(channel, channel + ": " + what);
  Refused(std::string(kind) + "_invalid", channel + ": " + what, now_utime);
}

std::vector<BusEvent> ControllerBus::OnMessage(const std::string& channel, const void* data,
                                               std::size_t size, int64_t now_utime) {
  std::vector<BusEvent> events;
  if (channel == kRobotStatusChannel) {
    const auto message = Admit<robot_status_t>(channel, "robot_status", data, size, now_utime);
    if (!message) return events;
    try {
      controller_->OnRobotStatus(FromLcm(*message, controller_->arm().num_joints()));
    } catch (const std::exception& e) {
      controller_->RejectRobotStatus(std::string("ROBOT_STATUS rejected: ") + e.what());
      Invalid(channel, "robot_status", e.what(), now_utime);
    }
  } else if (channel == kTargetModelChannel) {
    const auto message = Admit<target_model_t>(channel, "target_model", data, size, now_utime);
    if (!message) return events;
    try {
      controller_->OnModel(FromLcm(*message));
    } catch (const std::exception& e) {
      Invalid(channel, "target_model", e.what(), now_utime);
    }
  } else if (channel == kTargetPoseChannel) {
    const auto message = Admit<target_pose_t>(channel, "target_pose", data, size, now_utime);
    if (!message) return events;
    PoseEstimate pose;
    try {
      pose = FromLcm(*message);
    } catch (const std::exception& e) {
      // The estimator itself sent a pose it should not have (NaN, bad status): stop the arm.
      controller_->RejectPose(std::string("TARGET_POSE rejected: ") + e.what());
      Invalid(channel, "target_pose", std::string("holding on a rejected pose: ") + e.what(),
              now_utime);
      Publish(controller_->Tick(now_utime), now_utime, &events);
      return events;
    }
    Publish(controller_->OnPose(pose, now_utime), now_utime, &events);
  }
  return events;
}

std::vector<BusEvent> ControllerBus::OnTick(int64_t now_utime) {
  std::vector<BusEvent> events;
  const ControllerOutput out = controller_->Tick(now_utime);
  if (out.command || !out.events.empty() || now_utime - last_status_utime_ >= status_period_utime_) {
    Publish(out, now_utime, &events);
  }
  Health(now_utime, &events);
  return events;
}

void ControllerBus::Publish(const ControllerOutput& out, int64_t now_utime,
                            std::vector<BusEvent>* events) {
  if (log_ != nullptr) {
    for (const std::string& event : out.events) log_->Note(event);
  }
  try {
    if (out.command) {
      RobotCommand command = *out.command;
      command.utime = now_utime;
      events->push_back(endpoint_->Encode(kRobotCommandChannel, ToLcm(command)));
    }
    ServoStatus status = out.status;
    status.publish_utime = now_utime;
    events->push_back(endpoint_->Encode(kServoStatusChannel, ToLcm(status)));
  } catch (const std::invalid_argument& e) {
    // The controller checks every command finite; this would be a bug. Say it, send nothing.
    if (log_ != nullptr) log_->Log("encode_failure", std::string("not publishing: ") + e.what(), now_utime);
  }
  last_status_utime_ = now_utime;
  last_message_ = std::string(ToString(out.status.mode)) +
                  (out.status.reason != ServoReason::kNone
                       ? std::string(" (") + ToString(out.status.reason) + ")"
                       : std::string()) +
                  (out.status.message.empty() ? std::string() : ": " + out.status.message);
}

void ControllerBus::Health(int64_t now_utime, std::vector<BusEvent>* events) {
  std::string note = last_message_;
  if (!endpoint_->has_key()) note = endpoint_->gate().no_key_reason() + "; " + note;
  if (std::optional<BusEvent> health = endpoint_->HealthIfDue(note, now_utime)) {
    events->push_back(std::move(*health));
  }
}

}  // namespace pbvs
