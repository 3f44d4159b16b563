#include "robot_driver/driver_bus.h"

#include <stdexcept>
#include <utility>

#include "lcm_bridge/channels.h"
#include "lcm_bridge/bus_names.h"
#include "lcm_bridge/robot_translators.h"

namespace pbvs {

CommandRefusal RefusalOf(BusRefusal refusal) {
  switch (refusal) {
    case BusRefusal::kUnauthenticated:
    case BusRefusal::kReplayed:
      return CommandRefusal::kUnauthenticated;
    case BusRefusal::kForeign:
      return CommandRefusal::kForeign;
    case BusRefusal::kOutOfWindow:
      return CommandRefusal::kStale;
    default:
      return CommandRefusal::kMalformed;
  }
}

const char* ModeName(RobotMode mode) {
  switch (mode) {
    case RobotMode::kIdle:
      return "IDLE";
    case RobotMode::kHolding:
      return "HOLDING";
    case RobotMode::kTracking:
      return "TRACKING";
    case RobotMode::kFault:
      return "FAULT";
  }
  return "UNKNOWN";
}

DriverBus::DriverBus(CommandHandler* driver, BusEndpoint* endpoint, RateLimitedLog::Sink note)
    : driver_(driver), endpoint_(endpoint), note_(std::move(note)) {
  endpoint_->gate().Watch(kRobotCommandChannel);
  if (!endpoint_->has_key()) {
    driver_->SetStandingRefusal("unauthenticated: " + endpoint_->gate().no_key_reason() +
                                ": refusing every ROBOT_COMMAND");
  }
}

void DriverBus::OnMessage(const std::string& channel, const void* data, std::size_t size,
                          int64_t now_utime) {
  if (channel != kRobotCommandChannel) return;
  BusGate& gate = endpoint_->gate();
  const Admission<robot_command_t> admission =
      gate.Admit<robot_command_t>(channel, data, size, now_utime);
  if (!admission) {
    driver_->RefuseCommand(RefusalOf(admission.refusal), admission.reason, now_utime);
    return;
  }
  RobotCommand command;
  try {
    command = FromLcm(*admission.message);
  } catch (const std::invalid_argument& e) {
    gate.CountInvalid(channel, std::string(channel) + ": " + e.what());
    driver_->RefuseCommand(CommandRefusal::kMalformed, e.what(), now_utime);
    return;
  }
  const CommandResult result = driver_->HandleCommand(command, now_utime);
  if (result.outcome == CommandOutcome::kRejected || result.outcome == CommandOutcome::kStale) {
    // Not acted on: its stream does not become (or stay) the followed one for it.
    gate.CountInvalid(channel, std::string(channel) + ": " + result.reason);
    return;
  }
  if (!admission.note.empty()) {
    // A new stream is followed (a takeover comes after stream_takeover_s of silence, so
    // the old stream's stamps, older than that, could not have refused this one).
    driver_->SetCommandSource(admission.message->auth.source);
    if (note_) note_(admission.note);
  }
}

BusEvent DriverBus::EncodeStatus(const RobotStatus& status) {
  return endpoint_->Encode(kRobotStatusChannel, ToLcm(status));
}

std::optional<BusEvent> DriverBus::HealthIfDue(int64_t now_utime) {
  return endpoint_->HealthIfDue(std::string("mode ") + ModeName(driver_->mode()), now_utime);
}

}  // namespace pbvs
