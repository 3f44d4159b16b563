#pragma once
// The PBVS controller at the bus boundary: raw LCM bytes in (ROBOT_STATUS, TARGET_MODEL,
// TARGET_POSE), signed encoded messages out (ROBOT_COMMAND, PBVS_STATUS, PBVS_HEALTH).
// Inputs pass the endpoint's gate (bus/bus_gate.h) first. What the gate refuses (malformed,
// unauthenticated, replayed, a second publisher, out of the time window) is counted and
// logged but never acted on: no such message can make the controller move, hold or change
// mode. An authentic message whose values the translator refuses (a NaN pose from the
// estimator itself) is acted on as a refusal: the controller holds. No network and no clock:
// app/controller_main.cpp moves the bytes and passes the time.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bus/bus_endpoint.h"
#include "control/pbvs_controller.h"
#include "runtime/throttled_log.h"

namespace pbvs {

class ControllerBus {
 public:
  // controller, endpoint and log must outlive the bus; log may be null.
  ControllerBus(PbvsController* controller, BusEndpoint* endpoint, ThrottledLog* log);

  // One received message; now_utime is the bus clock (us).
  std::vector<BusEvent> OnMessage(const std::string& channel, const void* data,
                                  std::size_t size, int64_t now_utime);
  // At the command rate: the controller's Tick, published if it commands, has events, or
  // the status is due (status_period_utime since the last PBVS_STATUS); PBVS_HEALTH if due.
  std::vector<BusEvent> Tick(int64_t now_utime, int64_t status_period_utime);

  const BusEndpoint& endpoint() const { return *endpoint_; }

 private:
  void Publish(const ControllerOutput& out, int64_t now_utime, std::vector<BusEvent>* events);
  void Refused(const std::string& kind, const std::string& reason, int64_t now_utime);
  void Health(int64_t now_utime, std::vector<BusEvent>* events);

  PbvsController* controller_;
  BusEndpoint* endpoint_;
  ThrottledLog* log_;
  int64_t last_status_utime_ = 0;
  std::string last_message_;
};

}  // namespace pbvs
