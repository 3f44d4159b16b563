#pragma once
// The estimator node at the bus boundary: raw LCM message bytes in (ROBOT_STATUS,
// IMAGE_FEATURES), signed encoded messages out (TARGET_MODEL, TARGET_POSE,
// FEATURE_PREDICTION, PBVS_HEALTH). Every input passes the endpoint's gate (bus/bus_gate.h:
// bounds, authentication, stamps, one publisher) and then the translator's checks, so a bad
// message is counted and reported (rate-limited), never fatal; the live process hands it
// what LCM receives and the replay what the log holds, so both go through exactly the same
// code. No network: LCM's own transport stays in app/estimator_main.cpp.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bus/bus_endpoint.h"
#include "bus/log_replay.h"
#include "lcm_bridge/channels.h"
#include "estimator_node/estimator_node.h"
#include "runtime/rate_limited_log.h"

namespace pbvs {

struct EstimatorBusCounters {
  int64_t robot_status_invalid = 0;  // refused by the gate or by FromLcm's checks
  int64_t image_features_invalid = 0;
  int64_t other_channels = 0;   // messages on channels the estimator does not read
  int64_t encode_failures = 0;  // outgoing messages ToLcm refused (not published)
};

class EstimatorBus final : public ReplayedBus {
 public:
  // `node` and `endpoint` must outlive the bus. With a log, the node's events go to it:
  // state changes (initialised, re-initialised, status) as plain lines, repeated problems
  // rate-limited.
  EstimatorBus(EstimatorNode* node, BusEndpoint* endpoint, RateLimitedLog* log);

  // One received message; now_utime is the caller's clock (see estimator_node.h).
  std::vector<BusEvent> OnMessage(const std::string& channel, const void* data, size_t size,
                                  int64_t now_utime) override;
  std::vector<BusEvent> OnTick(int64_t now_utime) override;
  std::vector<BusEvent> Flush(int64_t now_utime) override;

  const EstimatorBusCounters& counters() const { return counters_; }
  const EstimatorNode& node() const { return *node_; }
  const BusEndpoint& endpoint() const { return *endpoint_; }

  // The channels the estimator reads (ROBOT_STATUS, IMAGE_FEATURES) / writes (TARGET_*,
  // FEATURE_PREDICTION).
  bool IsInputChannel(const std::string& channel) const override;
  bool IsOutputChannel(const std::string& channel) const override;

 private:
  std::vector<BusEvent> Encode(std::vector<EstimatorNodeMessage> messages, int64_t now_utime);
  void Warn(const std::string& kind, const std::string& what, int64_t now_utime);
  // What PBVS_HEALTH says the node is doing.
  std::string HealthNote() const;
  // events plus PBVS_HEALTH when one is due.
  std::vector<BusEvent> WithHealth(std::vector<BusEvent> events, int64_t now_utime);

  EstimatorNode* node_;
  BusEndpoint* endpoint_;
  RateLimitedLog* log_;
  EstimatorBusCounters counters_;
};

}  // namespace pbvs
