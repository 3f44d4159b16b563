#pragma once
// The robot sim at the bus boundary, free of LCM's transport and the clock: raw
// ROBOT_COMMAND bytes in, signed ROBOT_STATUS, SIM_ROBOT_TRUTH and PBVS_HEALTH out. Every
// command passes the endpoint's gate (bus/bus_gate.h) first: what it refuses (malformed,
// unauthenticated or replayed, a second controller, out of the time window) is counted on
// ROBOT_STATUS with the reason (RobotSim::RefuseCommand) and never moves or stops the arm;
// a driver without the bus key refuses every command and says so. This is the part a real
// driver reuses: the contract of ROBOT_COMMAND / ROBOT_STATUS is here and in robot_sim.h.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "bus/bus_endpoint.h"
#include "robot/robot_sim.h"

namespace pbvs {

class RobotSimBus {
 public:
  // sim and endpoint must outlive the bus. note: the log's sink for stream changes.
  RobotSimBus(RobotSim* sim, BusEndpoint* endpoint, RateLimitedLog::Sink note = {});

  void OnMessage(const std::string& channel, const void* data, std::size_t size,
                 int64_t now_utime);

  BusEvent Status(int64_t now_utime);
  BusEvent Truth(int64_t now_utime);
  std::optional<BusEvent> HealthIfDue(int64_t now_utime);

 private:
  RobotSim* sim_;
  BusEndpoint* endpoint_;
  RateLimitedLog::Sink note_;
};

}  // namespace pbvs
