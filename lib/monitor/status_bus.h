#pragma once
// The status monitor at the bus boundary: raw LCM message bytes in (PBVS_STATUS,
// TARGET_POSE, TARGET_MODEL, ROBOT_COMMAND, PBVS_HEALTH), nothing out. Every message passes
// a gate (bus/bus_gate.h: bounds, the run's key, stamps, one publisher) and its translator's
// checks before RunStatus sees it, so a forged or malformed message can neither crash the
// monitor nor put a false state on the operator's screen. PBVS_HEALTH has one publisher per
// process: each process's reports get a gate of their own (at most kMaxHealthSources).
// No network: LCM's transport stays in app/status_main.cpp.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus_gate.h"
#include "bus/bus_key.h"
#include "monitor/run_status.h"

namespace pbvs {

class StatusBus {
 public:
  static constexpr size_t kMaxHealthSources = 64;

  // `status` must outlive the bus. key: the run's key, or nullopt with no_key_reason (every
  // message is then refused, as everywhere on the loop).
  StatusBus(RunStatus* status, const BusGateOptions& gate_options, std::optional<BusKey> key,
            std::string no_key_reason);

  // The channels it reads.
  static std::vector<std::string> Channels();

  // One received message at now_utime (the caller's clock). Returns "" if it reached the
  // status, else why it was refused (for the caller's rate-limited log).
  std::string OnMessage(const std::string& channel, const void* data, size_t size,
                        int64_t now_utime);

  int64_t refused() const { return refused_; }

 private:
  template <typename Message, typename Translate>
  std::string Pass(BusGate* gate, const std::string& channel, const void* data, size_t size,
                   int64_t now_utime, Translate&& translate);
  BusGate* HealthGate(const void* data, size_t size, std::string* why);

  RunStatus* status_;
  BusGateOptions gate_options_;
  std::optional<BusKey> key_;
  std::string no_key_reason_;
  BusGate gate_;
  std::map<std::string, BusGate> health_gates_;  // by publisher (auth_t.source)
  int64_t refused_ = 0;
};

}  // namespace pbvs
