#pragma once
// Library-side twins of the LCM messages in lcm_types/: plain structs in SI units with
// monogram frame names (docs/DESIGN.md "Frames and notation"), free of any LCM header, so the
// estimator, tracker and controller never see an LCM struct. The translators
// (lcm_bridge/*_translators.h) convert and validate at the bus boundary. Units and frames of
// every field are documented once, in the .lcm file of the same message.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose.h"

namespace pbvs {

// ---- ROBOT_STATUS / ROBOT_COMMAND / SIM_ROBOT_TRUTH (robot_status_t, robot_command_t,
// sim_robot_truth_t) ----

// Joint-space state of the arm at one instant.
struct JointState {
  int64_t utime = 0;          // us; encoder read time
  Eigen::VectorXd position;   // rad, measured
  Eigen::VectorXd velocity;   // rad/s, estimated; same size as position
};

// Values match robot_status_t::MODE_*.
enum class RobotMode : int8_t { kIdle = 0, kHolding = 1, kTracking = 2, kFault = 3 };

// Bits of RobotStatus::fault_flags; values match robot_status_t::FAULT_*.
inline constexpr int32_t kRobotFaultNone = 0;
inline constexpr int32_t kRobotFaultJointLimitClamped = 1;
inline constexpr int32_t kRobotFaultCommandStale = 2;
inline constexpr int32_t kRobotFaultCommandRejected = 4;
inline constexpr int32_t kRobotFaultCommandUnauthenticated = 8;
inline constexpr int32_t kRobotFaultSecondPublisher = 16;
inline constexpr int32_t kRobotFaultAllFlags =
    kRobotFaultJointLimitClamped | kRobotFaultCommandStale | kRobotFaultCommandRejected |
    kRobotFaultCommandUnauthenticated | kRobotFaultSecondPublisher;

struct RobotStatus {
  JointState joints;                   // joints.utime is the message utime
  Eigen::VectorXd commanded_position;  // rad; same size as joints.position
  RobotMode mode = RobotMode::kIdle;
  int32_t fault_flags = kRobotFaultNone;  // bitmask of kRobotFault*
  int64_t commands_received = 0;
  int64_t commands_rejected = 0;
  int64_t commands_clamped = 0;
  int64_t commands_stale = 0;
  int64_t last_command_utime = 0;  // us; 0 if no command accepted yet
  int64_t commands_unauthenticated = 0;  // refused: no key, bad MAC, replayed
  int64_t commands_foreign = 0;          // refused: a second controller's
  std::string command_source;  // the controller followed (auth_t.source), "" if none yet
  std::string last_refusal;    // why the latest refused command was refused, "" if none
};

struct RobotCommand {
  int64_t utime = 0;         // us; publish time
  int64_t source_utime = 0;  // us; utime of the measurement it was computed from
  Eigen::VectorXd position;  // rad
  Eigen::VectorXd velocity;  // rad/s feed-forward; same size as position
};

// The sim's true joint angles (SIM_* channels: sim and evaluation tools only).
struct SimRobotTruth {
  int64_t utime = 0;         // us
  Eigen::VectorXd position;  // rad
};

// ---- CAMERA_IMAGE (image_t) ----

// 8-bit grey image, row-major with no row padding: pixel (u, v) is pixels[v * width + u].
struct GrayImage {
  int64_t utime = 0;  // us; exposure time
  int64_t seq = 0;    // camera frame sequence number
  int width = 0;      // pixels
  int height = 0;     // pixels
  std::vector<uint8_t> pixels;  // width * height bytes
};

// ---- IMAGE_FEATURES / FEATURE_PREDICTION (image_features_t) ----

struct ImageFeature {
  int label = 0;
  Vector2 uv = Vector2::Zero();  // pixels, image frame I (u right, v down)
  bool found = false;
  // pixels; search window half size for predictions, 0 for measurements.
  Vector2 window_half_size = Vector2::Zero();
  // pixels; predicted std of uv, 0 if unknown.
  Vector2 std_px = Vector2::Zero();
};

struct FeatureFrame {
  int64_t utime = 0;          // us; exposure time of the image
  int64_t publish_utime = 0;  // us
  int64_t image_seq = 0;      // GrayImage::seq of that image
  std::vector<ImageFeature> features;  // labels unique
};

// ---- TARGET_POSE / TARGET_MODEL (target_pose_t, target_model_t) ----

// Values match target_pose_t::STATUS_*.
enum class PoseEstimateStatus : int8_t { kInitialising = 0, kTracking = 1, kLost = 2 };

struct PoseEstimate {
  int64_t utime = 0;          // us; exposure time of the image it includes
  int64_t publish_utime = 0;  // us
  PoseEstimateStatus status = PoseEstimateStatus::kInitialising;
  int model_version = 0;
  Pose X_EO = Pose::Identity();  // target O in the end-effector frame E
  // d/dt of the pose vector W = [X Y Z phi theta psi] (m/s, rad/s), indexed by
  // PoseVectorIndex (kPx ... kPsi).
  PoseVector velocity = PoseVector::Zero();
  PoseVector std = PoseVector::Zero();  // per-axis std of W (m, rad)
  int num_features_used = 0;
};

// Values match target_model_t::HAND_EYE_*.
enum class HandEyeState : int8_t { kConfig = 0, kRefining = 1, kRefined = 2 };

struct ModelEstimate {
  int64_t utime = 0;          // us; exposure time of the latest image used
  int64_t publish_utime = 0;  // us
  std::vector<int> labels;    // unique; column i of points_O and std_O is labels[i]
  Eigen::Matrix3Xd points_O;  // m, target frame O
  Eigen::Matrix3Xd std_O;     // m, per-axis std in O
  int update_count = 0;
  int model_version = 0;
  bool converged = false;
  double converged_std = 0.0;  // m, the threshold of `converged` on every coordinate's std
  // Skipped model updates since the start, per kind, and the latest attempt's reason.
  int skips_feature_missing = 0;
  int skips_low_parallax = 0;
  int skips_degenerate = 0;
  std::string last_skip_reason;
  // The features that define O (docs/DESIGN.md): origin, +x axis, xy-plane.
  int origin_label = 0;
  int axis_label = 0;
  int plane_label = 0;
  // Why `converged` is withheld by the innovations (NIS monitor), "" while they fit; the
  // pixel noise they fit (px, 0 while unknown).
  std::string consistency_warning;
  double innovation_fit_px = 0.0;
  // The X_EC in use and its std (m, rad, along/about C's axes; zero for camera.yaml's), how it
  // came to be, and what the latest refinement found (target_model_t.hand_eye_*).
  Pose X_EC = Pose::Identity();
  Vector3 std_p_EC = Vector3::Zero();
  Vector3 std_theta_EC = Vector3::Zero();
  HandEyeState hand_eye_state = HandEyeState::kConfig;
  std::string hand_eye_message;
};

// ---- PBVS_STATUS (servo_status_t) ----

// Values match servo_status_t::MODE_*.
enum class ServoMode : int8_t { kWait = 0, kExcite = 1, kServo = 2, kConverged = 3, kHold = 4 };

// Values match servo_status_t::REASON_*: what the controller waits for, or why it refuses.
enum class ServoReason : int8_t {
  kNone = 0,
  kRobotStatus = 1,     // no, stale or rejected ROBOT_STATUS
  kPose = 2,            // no, stale or rejected TARGET_POSE
  kNotTracking = 3,     // TARGET_POSE INITIALISING or LOST
  kModel = 4,           // exciting until the model has converged
  kOutOfView = 5,       // features out of view or not used
  kGoalUnreachable = 6, // the desired pose is refused
  kExcitation = 7,      // no feasible excitation from here
  kCommand = 8,         // the law or a command was not finite
};

struct ServoStatus {
  int64_t utime = 0;          // us; utime of the pose estimate acted on
  int64_t publish_utime = 0;  // us
  ServoMode mode = ServoMode::kWait;
  // PBVS error e = [t, theta*u] of X_E*E = X_EO_desired * X_EO^-1, both in E* (m, rad).
  Vector3 error_translation = Vector3::Zero();
  Vector3 error_theta_u = Vector3::Zero();
  double error_translation_norm = 0.0;  // m
  double error_rotation_norm = 0.0;     // rad
  Pose X_EO_desired = Pose::Identity();
  // rad, theta*u in E* of the rotation the goal releases (control/reachability.h).
  Vector3 released_theta_u = Vector3::Zero();
  ServoReason reason = ServoReason::kNone;
  std::string message;
};

// ---- SIM_TRUTH (sim_truth_t; sim and evaluation tools only) ----

struct SimTruth {
  int64_t utime = 0;  // us; exposure time
  int64_t image_seq = 0;
  Pose X_EO = Pose::Identity();  // true target pose in E
  Pose X_BC = Pose::Identity();  // true camera pose in the base B
  std::vector<int> labels;       // unique; column i of points_O / uv is labels[i]
  Eigen::Matrix3Xd points_O;     // m, true model in O
  Eigen::Matrix2Xd uv;           // pixels, true projections in I (0 when behind the camera)
  std::vector<bool> visible;     // centre in front of the camera and inside the image
};

}  // namespace pbvs
