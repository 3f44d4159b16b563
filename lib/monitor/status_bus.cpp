#include "monitor/status_bus.h"

#include <stdexcept>
#include <utility>

#include "bus/process_health.h"
#include "lcm_bridge/channels.h"
#include "lcm_bridge/field_checks.h"
#include "lcm_bridge/lcm_codec.h"
#include "lcm_bridge/robot_translators.h"
#include "lcm_bridge/servo_translators.h"
#include "lcm_bridge/target_translators.h"

namespace pbvs {

StatusBus::StatusBus(RunStatus* status, const BusGateOptions& gate_options,
                     std::optional<BusKey> key, std::string no_key_reason)
    : status_(status),
      gate_options_(gate_options),
      key_(std::move(key)),
      no_key_reason_(std::move(no_key_reason)),
      gate_(gate_options_, key_, no_key_reason_) {}

std::vector<std::string> StatusBus::Channels() {
  return {kServoStatusChannel, kTargetPoseChannel, kTargetModelChannel, kRobotCommandChannel,
          kHealthChannel};
}

template <typename Message, typename Translate>
std::string StatusBus::Pass(BusGate* gate, const std::string& channel, const void* data,
                            size_t size, int64_t now_utime, Translate&& translate) {
  const Admission<Message> admission = gate->Admit<Message>(channel, data, size, now_utime);
  if (!admission) {
    ++refused_;
    return admission.reason;
  }
  try {
    translate(*admission.message);
  } catch (const std::invalid_argument& e) {
    gate->CountInvalid(channel, e.what());
    ++refused_;
    return channel + ": " + e.what();
  }
  return "";
}

BusGate* StatusBus::HealthGate(const void* data, size_t size, std::string* why) {
  // The publisher's name picks the gate; the gate then checks the message as a whole (a
  // forged name fails its MAC there). Decoding twice costs nothing at 1 Hz per process.
  process_health_t health;
  try {
    health = DecodeLcm<process_health_t>(data, size, gate_options_.limits);
  } catch (const std::invalid_argument& e) {
    *why = std::string(kHealthChannel) + ": " + e.what();
    return nullptr;
  }
  const std::string source = LcmText(health.auth.source, 256);
  auto found = health_gates_.find(source);
  if (found == health_gates_.end()) {
    if (health_gates_.size() >= kMaxHealthSources) {
      *why = std::string(kHealthChannel) + ": more than " + std::to_string(kMaxHealthSources) +
             " publishers; '" + source + "' not followed";
      return nullptr;
    }
    found = health_gates_.emplace(source, BusGate(gate_options_, key_, no_key_reason_)).first;
  }
  return &found->second;
}

std::string StatusBus::OnMessage(const std::string& channel, const void* data, size_t size,
                                 int64_t now_utime) {
  if (channel == kServoStatusChannel) {
    return Pass<servo_status_t>(&gate_, channel, data, size, now_utime, [&](const auto& m) {
      status_->OnServoStatus(FromLcm(m), now_utime);
    });
  }
  if (channel == kTargetPoseChannel) {
    return Pass<target_pose_t>(&gate_, channel, data, size, now_utime, [&](const auto& m) {
      status_->OnPose(FromLcm(m), now_utime);
    });
  }
  if (channel == kTargetModelChannel) {
    return Pass<target_model_t>(&gate_, channel, data, size, now_utime, [&](const auto& m) {
      status_->OnModel(FromLcm(m), now_utime);
    });
  }
  if (channel == kRobotCommandChannel) {
    return Pass<robot_command_t>(&gate_, channel, data, size, now_utime, [&](const auto& m) {
      status_->OnCommand(FromLcm(m), now_utime);
    });
  }
  if (channel == kHealthChannel) {
    std::string why;
    BusGate* gate = HealthGate(data, size, &why);
    if (gate == nullptr) {
      ++refused_;
      return why;
    }
    return Pass<process_health_t>(gate, channel, data, size, now_utime, [&](const auto& m) {
      status_->OnHealth(FromLcm(m), now_utime);
    });
  }
  return "";  // not ours: LCM delivers only what was subscribed
}

}  // namespace pbvs
