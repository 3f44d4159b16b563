#pragma once
// The channel names of the bus (README "Channels"; docs/DESIGN.md "Processes").

namespace pbvs {

inline constexpr char kRobotCommandChannel[] = "ROBOT_COMMAND";
inline constexpr char kRobotStatusChannel[] = "ROBOT_STATUS";
inline constexpr char kSimRobotTruthChannel[] = "SIM_ROBOT_TRUTH";
inline constexpr char kCameraImageChannel[] = "CAMERA_IMAGE";
inline constexpr char kSimTruthChannel[] = "SIM_TRUTH";
inline constexpr char kImageFeaturesChannel[] = "IMAGE_FEATURES";
inline constexpr char kFeaturePredictionChannel[] = "FEATURE_PREDICTION";
inline constexpr char kTargetPoseChannel[] = "TARGET_POSE";
inline constexpr char kTargetModelChannel[] = "TARGET_MODEL";
inline constexpr char kServoStatusChannel[] = "PBVS_STATUS";
inline constexpr char kHealthChannel[] = "PBVS_HEALTH";

}  // namespace pbvs
