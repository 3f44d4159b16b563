#pragma once
// The robot sim at the bus boundary, free of LCM's transport and the clock: the driver kit's
// DriverBus (robot_driver/driver_bus.h: the gate, the contract's refusals, ROBOT_STATUS and
// PBVS_HEALTH) over the sim, plus the sim's own SIM_ROBOT_TRUTH.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "bus/bus_endpoint.h"
#include "sim/robot/robot_sim.h"
#include "robot_driver/driver_bus.h"

namespace pbvs {

class RobotSimBus {
 public:
  // sim and endpoint must outlive the bus. note: the log's sink for stream changes.
  RobotSimBus(RobotSim* sim, BusEndpoint* endpoint, RateLimitedLog::Sink note = {});

  void OnMessage(const std::string& channel, const void* data, std::size_t size,
                 int64_t now_utime) {
    bus_.OnMessage(channel, data, size, now_utime);
  }

  BusEvent Status(int64_t now_utime) { return bus_.EncodeStatus(sim_->Status(now_utime)); }
  BusEvent Truth(int64_t now_utime);
  std::optional<BusEvent> HealthIfDue(int64_t now_utime) { return bus_.HealthIfDue(now_utime); }
  DriverBus& driver_bus() { return bus_; }

 private:
  RobotSim* sim_;
  BusEndpoint* endpoint_;
  DriverBus bus_;
};

}  // namespace pbvs
