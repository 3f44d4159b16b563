#include "sim/robot/robot_sim_bus.h"

#include <utility>

#include "lcm_bridge/channels.h"
#include "lcm_bridge/sim_translators.h"

namespace pbvs {

RobotSimBus::RobotSimBus(RobotSim* sim, BusEndpoint* endpoint, RateLimitedLog::Sink note)
    : sim_(sim), endpoint_(endpoint), bus_(sim, endpoint, std::move(note)) {}

BusEvent RobotSimBus::Truth(int64_t now_utime) {
  return endpoint_->Encode(kSimRobotTruthChannel, ToLcm(sim_->Truth(now_utime)));
}

}  // namespace pbvs
