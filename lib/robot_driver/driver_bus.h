#pragma once
// Any robot driver at the bus boundary, free of LCM's transport and the clock: raw
// ROBOT_COMMAND bytes in, signed ROBOT_STATUS and PBVS_HEALTH out. Every command passes the
// endpoint's gate (bus/bus_gate.h) first: what it refuses (malformed, unauthenticated or
// replayed, a second controller, out of the time window) is counted on ROBOT_STATUS with the
// reason (DriverContract::RefuseCommand) and never moves or stops the arm; a driver without
// the bus key refuses every command and says so. The robot sim (sim/robot/robot_sim_bus.h)
// and the arm driver template (robot_driver/arm_driver.h) both sit behind one.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "bus/bus_endpoint.h"
#include "lcm_bridge/bus_types.h"
#include "robot_driver/driver_contract.h"
#include "runtime/rate_limited_log.h"

namespace pbvs {

// What a driver does with the commands the gate let through: decide by its DriverContract
// and move its arm. The sim's RobotSim and the template's ArmDriver are ones.
class CommandHandler {
 public:
  virtual ~CommandHandler() = default;
  virtual CommandResult HandleCommand(const RobotCommand& command, int64_t now_utime) = 0;
  virtual CommandResult RefuseCommand(CommandRefusal kind, const std::string& reason,
                                      int64_t now_utime) = 0;
  virtual void SetCommandSource(const std::string& source) = 0;
  virtual void SetStandingRefusal(const std::string& reason) = 0;
  virtual RobotMode mode() const = 0;
};

// How the contract counts a command the bus gate refused.
CommandRefusal RefusalOf(BusRefusal refusal);

// "IDLE", "HOLDING", "TRACKING" or "FAULT".
const char* ModeName(RobotMode mode);

class DriverBus {
 public:
  // driver and endpoint must outlive the bus. note: the log's sink for stream changes.
  DriverBus(CommandHandler* driver, BusEndpoint* endpoint, RateLimitedLog::Sink note = {});

  void OnMessage(const std::string& channel, const void* data, std::size_t size,
                 int64_t now_utime);

  BusEvent EncodeStatus(const RobotStatus& status);
  // PBVS_HEALTH, its note the driver's mode, if one is due.
  std::optional<BusEvent> HealthIfDue(int64_t now_utime);
  BusEndpoint* endpoint() { return endpoint_; }

 private:
  CommandHandler* driver_;
  BusEndpoint* endpoint_;
  RateLimitedLog::Sink note_;
};

}  // namespace pbvs
