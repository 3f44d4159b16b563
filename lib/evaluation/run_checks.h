#pragma once
// Checks of a recorded run for the fault suite (app/run_check_main.cpp,
// tests/integration/fault_suite.sh): what must hold while the bus is attacked or the loop is
// disturbed, judged from the authentic messages of the log (bus_log.h) and the simulator's
// truth.

#include <cstdint>
#include <optional>
#include <string>

#include "evaluation/bus_log.h"

namespace pbvs {

// rad: the largest true joint motion (SIM_ROBOT_TRUTH) in [from, to] (logger receive time,
// us) against the first truth sample at or after `from`; nullopt if no sample is in it.
std::optional<double> MaxJointMotion(const BusLog& log, int64_t from_utime, int64_t to_utime);

// The receive time of the first ROBOT_STATUS at or after from_utime whose fault_flags has
// any of `flags`.
std::optional<int64_t> FirstFaultFlag(const BusLog& log, int flags, int64_t from_utime);

// Whether the controller servoed only on estimates it could trust: for every PBVS_STATUS in
// SERVO or CONVERGED, the TARGET_POSE it acted on (its utime) was updated from at least
// min_features features and made with a model version whose TARGET_MODEL, the latest of that
// version received before the pose, was converged.
struct ServoSafety {
  int servo_statuses = 0;          // PBVS_STATUS in SERVO or CONVERGED
  int on_too_few_features = 0;
  int on_unconverged_model = 0;    // the pose's model version not (yet) converged
  std::string first_violation;     // "" if none
  bool ok() const { return on_too_few_features == 0 && on_unconverged_model == 0; }
};
ServoSafety CheckServoSafety(const BusLog& log, int min_features);

// Mode changes on PBVS_STATUS: how often the controller entered HOLD and EXCITE after its
// first SERVO (chatter), and every change as "t s: FROM -> TO" (t from the log's first
// status).
struct ModeHistory {
  int holds = 0;                   // entries into HOLD
  int excites_after_servo = 0;     // entries into EXCITE after the first SERVO
  std::string changes;             // one per line
};
ModeHistory DescribeModes(const BusLog& log);

}  // namespace pbvs
