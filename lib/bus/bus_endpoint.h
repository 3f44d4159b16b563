#pragma once
// One process's end of the bus, free of LCM's transport: the gate its inputs pass
// (bus/bus_gate.h), the signer of what it publishes (bus/message_auth.h) and its PBVS_HEALTH
// reports (bus/process_health.h). Every process's bus adapter (EstimatorBus, ControllerBus,
// RobotSimBus, ...) holds one; the process main only moves bytes between it and LCM.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus_gate.h"
#include "bus/bus_key.h"
#include "bus/message_auth.h"
#include "bus/process_health.h"

namespace pbvs {

// One message to publish: its channel and wire bytes.
struct BusEvent {
  std::string channel;
  std::vector<uint8_t> data;
};

struct BusEndpointOptions {
  std::string process;  // e.g. "pbvs_controller"
  int pid = 0;
  BusGateOptions gate;
  double health_period_s = 1.0;
  uint64_t stream_id = 0;  // 0: draw a random one (live); fixed for a deterministic replay
};

class BusEndpoint {
 public:
  // key: the run's key, or nullopt with no_key_reason saying why (inputs are then refused
  // and outputs unsigned). start_utime: the caller's clock at start.
  BusEndpoint(const BusEndpointOptions& options, std::optional<BusKey> key,
              std::string no_key_reason, int64_t start_utime);

  // The key from $PBVS_BUS_KEY_FILE (bus/bus_key.h): a file that is named but unusable
  // throws std::runtime_error.
  static BusEndpoint FromEnvironment(const BusEndpointOptions& options, int64_t start_utime);

  BusGate& gate() { return gate_; }
  const BusGate& gate() const { return gate_; }

  template <typename Message>
  BusEvent Encode(const std::string& channel, const Message& message) {
    return {channel, signer_.Encode(channel, message)};
  }

  // PBVS_HEALTH if one is due at now_utime.
  std::optional<BusEvent> HealthIfDue(const std::string& note, int64_t now_utime);
  // The latest report made (for the process's periodic log line).
  const ProcessHealth& last_health() const { return last_health_; }

  // "messages signed and checked with the run's bus key (stream 0123...)" or the reason
  // there is no key, for the process's start-up line.
  std::string Describe() const;
  bool has_key() const { return gate_.has_key(); }
  const std::string& source() const { return signer_.source(); }

 private:
  BusEndpointOptions options_;
  BusGate gate_;
  MessageSigner signer_;
  HealthReporter health_;
  ProcessHealth last_health_;
};

}  // namespace pbvs
