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

const char* ToString(ServoReason reason) {
  switch (reason) {
    case ServoReason::kNone:
      return "NONE";
    case ServoReason::kRobotStatus:
      return "ROBOT_STATUS";
    case ServoReason::kPose:
      return "POSE";
    case ServoReason::kNotTracking:
      return "NOT_TRACKING";
    case ServoReason::kModel:
      return "MODEL";
    case ServoReason::kOutOfView:
      return "OUT_OF_VIEW";
    case ServoReason::kGoalUnreachable:
      return "GOAL_UNREACHABLE";
    case ServoReason::kExcitation:
      return "EXCITATION";
    case ServoReason::kCommand:
      return "COMMAND";
  }
  return "UNKNOWN";
}

const char* ToString(HandEyeState state) {
  switch (state) {
    case HandEyeState::kConfig:
      return "CONFIG";
    case HandEyeState::kRefining:
      return "REFINING";
    case HandEyeState::kRefined:
      return "REFINED";
  }
  return "UNKNOWN";
}

}  // namespace pbvs
