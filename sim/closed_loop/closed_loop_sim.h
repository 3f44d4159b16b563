#pragma once
// The whole closed loop in one process and in simulated time, for studies of hundreds of
// runs (pbvs_experiment, kind closed_loop): the robot sim (robot/robot_sim.h), the
// estimator node (estimator_node/estimator_node.h) and the PBVS controller
// (control/pbvs_controller.h), the same library objects the processes of sim/launch.sh
// wrap, wired as the bus wires them, with the camera and tracker replaced by
// FeatureCamera (projection, visibility and pixel noise; no rendering).
//
// Timing, in 1 ms steps of the robot's servo: ROBOT_STATUS at status_rate_hz to the
// estimator and the controller; an exposure every 1 / frame_rate s whose IMAGE_FEATURES
// reach the estimator feature_latency later (in the processes: render, transfer and
// tracking); every TARGET_POSE and TARGET_MODEL straight to the controller, every
// ROBOT_COMMAND straight to the arm; the controller's Tick at its command rate. Deterministic
// for a seed.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/closed_loop/feature_camera.h"
#include "config/camera_config.h"
#include "config/target_config.h"
#include "control/controller_config.h"
#include "estimator_node/estimator_node_config.h"
#include "sim/robot/robot_sim_config.h"

namespace pbvs {

struct ClosedLoopSetup {
  RobotSimConfig robot_sim;         // the arm as simulated (its robot: the true kinematics)
  EstimatorNodeConfig estimator;    // what the estimator is told (camera, robot, target)
  ControllerConfig controller;      // what the controller is told, and its options
  CameraConfig camera;              // the true camera: intrinsics and X_EC
  TargetConfig target;              // the true target: points and dot diameters
  Pose X_BO = Pose::Identity();     // the true target pose
  double frame_rate = 30.0;         // Hz
  double feature_latency = 0.03;    // s, exposure to IMAGE_FEATURES, >= 0
  FeatureCameraOptions feature_camera;
  double duration = 30.0;           // s, > 0
  double history_interval = 0.5;    // s between ClosedLoopTrial::history samples, > 0
  uint64_t seed = 1;
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

// One event of a run: a controller mode change or refusal, or an estimator event.
struct ClosedLoopEvent {
  double t = 0.0;      // s since the start
  std::string source;  // "controller" or "estimator:<kind>"
  std::string text;
};

struct ModeInterval {
  ServoMode mode = ServoMode::kWait;
  double start = 0.0;  // s
  double end = 0.0;    // s
  std::string reason;  // the PBVS_STATUS message when it began
};

// The run sampled every ClosedLoopSetup::history_interval s.
struct ClosedLoopSample {
  double t = 0.0;                    // s
  ServoMode mode = ServoMode::kWait;
  double translation_error = 0.0;    // m, true |p_E*E|
  double rotation_error = 0.0;       // rad, true |theta u|
  double pose_translation_error = -1.0;  // m, latest TARGET_POSE against the truth (-1: none)
  double pose_rotation_error = -1.0;     // rad
  double model_rmse = -1.0;          // m, estimated model against the truth (-1: none)
};

struct ClosedLoopTrial {
  uint64_t seed = 0;
  Pose X_BO = Pose::Identity();
  int num_features = 0;
  // The goal checked against the true target (control/reachability.h) from home.
  bool goal_reachable = false;
  std::string goal_check;
  // rad, the rotation the true goal releases (a target tilted across a 5-joint arm's plane);
  // the true errors below are against the goal as released, not counting it.
  double released_rotation = 0.0;
  bool converged = false;          // the controller reached CONVERGED
  double time_to_converged = -1.0; // s, -1 if never
  double time_to_servo = -1.0;     // s, first SERVO, -1 if never
  double time_model_converged = -1.0;  // s, TARGET_MODEL.converged first true, -1 if never
  // At the end of the run: the true PBVS error |p_E*E|, |theta u| (from the true joints
  // and target; E* the goal as released), the controller's estimate of it, the mode and its
  // message.
  double final_translation_error = -1.0;  // m
  double final_rotation_error = -1.0;     // rad
  double final_estimated_translation_error = -1.0;  // m
  double final_estimated_rotation_error = -1.0;     // rad
  // The last TARGET_POSE against the true X_EO at its exposure (m, rad).
  double final_pose_translation_error = -1.0;
  double final_pose_rotation_error = -1.0;
  ServoMode final_mode = ServoMode::kWait;
  std::string final_message;
  std::string final_reason;    // ToString of PBVS_STATUS.reason at the end ("NONE", ...)
  int holds = 0;               // entries into HOLD
  std::vector<ModeInterval> modes;
  std::vector<ClosedLoopSample> history;
  std::vector<ClosedLoopEvent> events;
  EstimatorNodeCounters estimator_counters;
  // The hand-eye pose the estimator ended with against the true X_EC (m, rad; the told one's
  // error when it was never refined), when it first applied a refinement (s, -1 if never),
  // how many adjustments it ran, and its last refinement message.
  double told_X_EC_translation_error = 0.0;
  double told_X_EC_rotation_error = 0.0;
  double final_X_EC_translation_error = 0.0;
  double final_X_EC_rotation_error = 0.0;
  double time_hand_eye_refined = -1.0;
  std::string hand_eye_state = "CONFIG";
  std::string hand_eye_message;
  double model_rmse_at_servo = -1.0;  // m, over the free coordinates, when SERVO began
  double final_model_rmse = -1.0;     // m, at the end
  double features_lost_fraction = 0.0;  // of feature observations, over the run
  double wall_seconds = 0.0;
};

// Runs one closed loop for setup.duration s. Throws std::invalid_argument for an invalid
// setup (the controller's and estimator's own checks included).
ClosedLoopTrial RunClosedLoop(const ClosedLoopSetup& setup);

}  // namespace pbvs
