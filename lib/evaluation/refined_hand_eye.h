#pragma once
// The hand-eye pose a run refined from its target (estimator_node/hand_eye_refiner.h), read
// back from the run's log for the next run (pbvs_calibrate_hand_eye --from-target): the last
// TARGET_MODEL whose hand_eye_state is REFINED carries the X_EC the estimator used, its std
// and the refinement's message.

#include <optional>
#include <string>

#include "evaluation/bus_log.h"

namespace pbvs {

struct RefinedHandEye {
  ModelEstimate model;  // the last TARGET_MODEL with hand_eye_state REFINED
  int refined_messages = 0;  // TARGET_MODELs with it
  int total_messages = 0;    // TARGET_MODELs in the log
};

// The last refined X_EC of the log, or nothing, with *why_not saying what the log holds
// instead (no TARGET_MODEL, refinement off, never trusted, with its last message).
std::optional<RefinedHandEye> LatestRefinedHandEye(const BusLog& log, std::string* why_not);

// "X_EC refined from the target: p_EC = [...] m, rpy = [...] deg, std [...] mm / [...] deg"
std::string DescribeRefinedHandEye(const RefinedHandEye& refined);

}  // namespace pbvs
