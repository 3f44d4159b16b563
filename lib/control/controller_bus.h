#pragma once
// The PBVS controller at the bus boundary: raw LCM bytes in (ROBOT_STATUS, TARGET_MODEL,
// TARGET_POSE), signed encoded messages out (ROBOT_COMMAND, PBVS_STATUS, PBVS_HEALTH).
// Inputs pass the endpoint's gate (bus/bus_gate.h) first. What the gate refuses (malformed,
// unauthenticated, replayed, a second publisher, out of the time window) is counted and
// logged but never acted on: no such message can make the controller move, hold or change
// mode. An authentic message whose values the translator refuses (a NaN pose from the
// estimator itself) is acted on as a refusal: the controller holds. No network and no clock:
// app/controller_main.cpp moves the bytes and passes the time, live or from a recorded log
// (bus/log_replay.h, ticked at the command rate).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus_endpoint.h"
#include "bus/log_replay.h"
#include "control/pbvs_controller.h"
#include "runtime/rate_limited_log.h"

namespace pbvs {

class ControllerBus final : public ReplayedBus {
 public:
  // controller, endpoint and log must outlive the bus; log may be null. PBVS_STATUS goes out
  // at least every status_period_utime (> 0).
  ControllerBus(PbvsController* controller, BusEndpoint* endpoint, RateLimitedLog* log,
                int64_t status_period_utime);

  // One received message; now_utime is the bus clock (us).
  std::vector<BusEvent> OnMessage(const std::string& channel, const void* data,
                                  std::size_t size, int64_t now_utime) override;
  // At the command rate: the controller's Tick, published if it commands, has events, or
  // the status is due; PBVS_HEALTH if due.
  std::vector<BusEvent> OnTick(int64_t now_utime) override;

  // ROBOT_STATUS, TARGET_MODEL, TARGET_POSE in; ROBOT_COMMAND, PBVS_STATUS out.
  bool IsInputChannel(const std::string& channel) const override;
  bool IsOutputChannel(const std::string& channel) const override;

  const BusEndpoint& endpoint() const { return *endpoint_; }

 private:
  // The message if the gate admits it; else nullopt, the refusal logged as <kind>_<refusal>.
  template <typename LcmMessage>
  std::optional<LcmMessage> Admit(const std::string& channel, const char* kind, const void* data,
                                  std::size_t size, int64_t now_utime);
  // An admitted message whose values the translator refused: counted and logged as <kind>_invalid.
  void Invalid(const std::string& channel, const char* kind, const std::string& what,
               int64_t now_utime);
  void Publish(const ControllerOutput& out, int64_t now_utime, std::vector<BusEvent>* events);
  void Refused(const std::string& kind, const std::string& reason, int64_t now_utime);
  void Health(int64_t now_utime, std::vector<BusEvent>* events);

  PbvsController* controller_;
  BusEndpoint* endpoint_;
  RateLimitedLog* log_;
  int64_t status_period_utime_;
  int64_t last_status_utime_ = 0;
  std::string last_message_;
};

}  // namespace pbvs
