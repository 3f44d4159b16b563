#include "robot/robot_sim_bus.h"

#include <stdexcept>

#include "bus/channels.h"
#include "lcm_bridge/bus_names.h"
#include "lcm_bridge/robot_translators.h"
#include "lcm_bridge/sim_translators.h"

namespace pbvs {
namespace {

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

}  // namespace

RobotSimBus::RobotSimBus(RobotSim* sim, BusEndpoint* endpoint, RateLimitedLog::Sink note)
    : sim_(sim), endpoint_(endpoint), note_(std::move(note)) {
  endpoint_->gate().Watch(kRobotCommandChannel);
  if (!endpoint_->has_key()) {
    sim_->SetStandingRefusal("unauthenticated: " + endpoint_->gate().no_key_reason() +
                             ": refusing every ROBOT_COMMAND");
  }
}

void RobotSimBus::OnMessage(const std::string& channel, const void* data, std::size_t size,
                            int64_t now_utime) {
  if (channel != kRobotCommandChannel) return;
  BusGate& gate = endpoint_->gate();
  const Admission<robot_command_t> admission =
      gate.Admit<robot_command_t>(channel, data, size, now_utime);
  if (!admission) {
    sim_->RefuseCommand(RefusalOf(admission.refusal), admission.reason, now_utime);
    return;
  }
  RobotCommand command;
  try {
    command = FromLcm(*admission.message);
  } catch (const std::invalid_argument& e) {
    gate.CountInvalid(channel, std::string(channel) + ": " + e.what());
    sim_->RefuseCommand(CommandRefusal::kMalformed, e.what(), now_utime);
    return;
  }
  const CommandResult result = sim_->HandleCommand(command, now_utime);
  if (result.outcome == CommandOutcome::kRejected || result.outcome == CommandOutcome::kStale) {
    // Not acted on: its stream does not become (or stay) the followed one for it.
    gate.CountInvalid(channel, std::string(channel) + ": " + result.reason);
    return;
  }
  if (!admission.note.empty()) {
    sim_->SetCommandSource(admission.message->auth.source);
    if (note_) note_(admission.note);
  }
}

BusEvent RobotSimBus::Status(int64_t now_utime) {
  return endpoint_->Encode(kRobotStatusChannel, ToLcm(sim_->Status(now_utime)));
}

BusEvent RobotSimBus::Truth(int64_t now_utime) {
  return endpoint_->Encode(kSimRobotTruthChannel, ToLcm(sim_->Truth(now_utime)));
}

std::optional<BusEvent> RobotSimBus::HealthIfDue(int64_t now_utime) {
  const std::string note = std::string("mode ") +
                           (sim_->mode() == RobotMode::kIdle       ? "IDLE"
                            : sim_->mode() == RobotMode::kHolding  ? "HOLDING"
                            : sim_->mode() == RobotMode::kTracking ? "TRACKING"
                                                                   : "FAULT");
  return endpoint_->HealthIfDue(note, now_utime);
}

}  // namespace pbvs
