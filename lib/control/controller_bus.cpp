#include "control/controller_bus.h"

#include <stdexcept>

#include "lcm_bridge/channels.h"
#include "lcm_bridge/bus_names.h"
#include "lcm_bridge/robot_translators.h"
#include "lcm_bridge/servo_translators.h"
#include "lcm_bridge/target_translators.h"

namespace pbvs {

ControllerBus::ControllerBus(PbvsController* controller, BusEndpoint* endpoint, ThrottledLog* log)
    : controller_(controller), endpoint_(endpoint), log_(log) {
  endpoint_->gate().Watch(kRobotStatusChannel);
  endpoint_->gate().Watch(kTargetModelChannel);
  endpoint_->gate().Watch(kTargetPoseChannel);
}

void ControllerBus::Refused(const std::string& kind, const std::string& reason,
                            int64_t now_utime) {
  if (log_ != nullptr) log_->Report(kind, "ignoring " + reason, now_utime);
}

std::vector<BusEvent> ControllerBus::OnMessage(const std::string& channel, const void* data,
                                               std::size_t size, int64_t now_utime) {
  std::vector<BusEvent> events;
  BusGate& gate = endpoint_->gate();
  auto note = [&](const std::string& text) {
    if (!text.empty() && log_ != nullptr) log_->Note(text);
  };
  if (channel == kRobotStatusChannel) {
    const Admission<robot_status_t> admission =
        gate.Admit<robot_status_t>(channel, data, size, now_utime);
    note(admission.note);
    if (!admission) {
      Refused(std::string("robot_status_") + ToString(admission.refusal), admission.reason,
              now_utime);
      return events;
    }
    try {
      controller_->OnRobotStatus(FromLcm(*admission.message, controller_->arm().num_joints()));
    } catch (const std::exception& e) {
      gate.CountInvalid(channel, std::string(channel) + ": " + e.what());
      controller_->RejectRobotStatus(std::string("ROBOT_STATUS rejected: ") + e.what());
      Refused("robot_status_invalid", std::string("ROBOT_STATUS: ") + e.what(), now_utime);
    }
    return events;
  }
  if (channel == kTargetModelChannel) {
    const Admission<target_model_t> admission =
        gate.Admit<target_model_t>(channel, data, size, now_utime);
    note(admission.note);
    if (!admission) {
      Refused(std::string("target_model_") + ToString(admission.refusal), admission.reason,
              now_utime);
      return events;
    }
    try {
      controller_->OnModel(FromLcm(*admission.message));
    } catch (const std::exception& e) {
      gate.CountInvalid(channel, std::string(channel) + ": " + e.what());
      Refused("target_model_invalid", std::string("TARGET_MODEL: ") + e.what(), now_utime);
    }
    return events;
  }
  if (channel == kTargetPoseChannel) {
    const Admission<target_pose_t> admission =
        gate.Admit<target_pose_t>(channel, data, size, now_utime);
    note(admission.note);
    if (!admission) {
      Refused(std::string("target_pose_") + ToString(admission.refusal), admission.reason,
              now_utime);
      return events;
    }
    PoseEstimate pose;
    try {
      pose = FromLcm(*admission.message);
    } catch (const std::exception& e) {
      // The estimator itself sent a pose it should not have (NaN, bad status): stop the arm.
      gate.CountInvalid(channel, std::string(channel) + ": " + e.what());
      controller_->RejectPose(std::string("TARGET_POSE rejected: ") + e.what());
      Refused("target_pose_invalid", std::string("holding on a rejected TARGET_POSE: ") + e.what(),
              now_utime);
      Publish(controller_->Tick(now_utime), now_utime, &events);
      return events;
    }
    Publish(controller_->OnPose(pose, now_utime), now_utime, &events);
    return events;
  }
  return events;
}

std::vector<BusEvent> ControllerBus::Tick(int64_t now_utime, int64_t status_period_utime) {
  std::vector<BusEvent> events;
  const ControllerOutput out = controller_->Tick(now_utime);
  if (out.command || !out.events.empty() || now_utime - last_status_utime_ >= status_period_utime) {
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
    if (log_ != nullptr) log_->Report("encode_failure", std::string("not publishing: ") + e.what(), now_utime);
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
