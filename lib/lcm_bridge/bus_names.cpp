#include "lcm_bridge/bus_names.h"

namespace pbvs {

const char* ToString(PoseEstimateStatus status) {
  switch (status) {
    case PoseEstimateStatus::kInitialising:
      return "INITIALISING";
    case PoseEstimateStatus::kTracking:
      return "TRACKING";
    case PoseEstimateStatus::kLost:
      return "LOST";
  }
  return "UNKNOWN";
}

const char* ToString(ServoMode mode) {
  switch (mode) {
    case ServoMode::kWait:
      return "WAIT";
    case ServoMode::kExcite:
      return "EXCITE";
    case ServoMode::kServo:
      return "SERVO";
    case ServoMode::kConverged:
      return "CONVERGED";
    case ServoMode::kHold:
      return "HOLD";
  }
  return "UNKNOWN";
}

}  // namespace pbvs
