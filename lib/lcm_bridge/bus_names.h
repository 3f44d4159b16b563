#pragma once
// The names of the bus enums as they appear in logs, status lines and the viewer.

#include "lcm_bridge/bus_types.h"

namespace pbvs {

const char* ToString(PoseEstimateStatus status);  // "INITIALISING", "TRACKING", "LOST"
const char* ToString(ServoMode mode);             // "WAIT", "EXCITE", ..., "HOLD"
const char* ToString(ServoReason reason);         // "NONE", "ROBOT_STATUS", ..., "COMMAND"
const char* ToString(HandEyeState state);         // "CONFIG", "REFINING", "REFINED"

}  // namespace pbvs
