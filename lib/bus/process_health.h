#pragma once
// PBVS_HEALTH (process_health_t): every process says once per health_period_s that it is
// alive, what it is doing or waiting for, and what it did with each subscribed channel's
// messages (BusGate's counters), so a refusing or starving process is visible in lcm-spy and
// to the launcher's watchdog.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bus/bus_gate.h"
#include "pbvs/process_health_t.hpp"

namespace pbvs {

struct ProcessHealth {
  int64_t utime = 0;  // us; publish time
  std::string process;
  int pid = 0;
  double uptime_s = 0.0;
  std::string note;
  std::vector<std::pair<std::string, BusInputCounters>> inputs;  // by channel
};

// ToLcm truncates strings to max_string_bytes and the inputs to WireLimits().max_health_inputs
// so the message always passes CheckWire.
process_health_t ToLcm(const ProcessHealth& health, int max_string_bytes);
// Checks counts >= 0 and utime >= 0; throws std::invalid_argument naming the field.
ProcessHealth FromLcm(const process_health_t& message);

// When the next PBVS_HEALTH is due, and its content from a gate.
class HealthReporter {
 public:
  // period_s > 0; start_utime: the process's start on the caller's clock.
  HealthReporter(std::string process, int pid, double period_s, int64_t start_utime);

  bool Due(int64_t now_utime) const { return now_utime >= next_utime_; }
  // The report at now_utime (and schedules the next one period_s later).
  ProcessHealth Report(const BusGate& gate, const std::string& note, int64_t now_utime);

 private:
  std::string process_;
  int pid_;
  int64_t period_utime_;
  int64_t start_utime_;
  int64_t next_utime_;
};

// The tracker's health note on the images it never received (gaps in the camera's
// sequence numbers), written and read here so the status line can count them:
// "<n> images published and never received".
std::string MissedImagesNote(int64_t missed);
// n from a note holding MissedImagesNote(n) anywhere; 0 if it holds none.
int64_t MissedImagesFromNote(const std::string& note);

// One line for the process's log: "ROBOT_STATUS 1234 accepted, 3 refused (2 malformed, 1
// out_of_window): <last reason>" per channel with refusals.
std::string DescribeRefusals(const ProcessHealth& health);

}  // namespace pbvs
