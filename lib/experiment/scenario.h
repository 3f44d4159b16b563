#pragma once
// An offline experiment scenario (config/scenarios/*.yaml): the world (arm, camera, target
// and where it stands), the sensor noise, and what to run: a two-view comparison of the
// midpoint and rough initialisations (the paper's Tables 1 and 2) or a decoupled-EKF run
// over time (section V.B).

#include <cstdint>
#include <string>
#include <vector>

#include "config/camera_config.h"
#include "config/robot_config.h"
#include "config/target_config.h"
#include "estimation/decoupled_estimator.h"
#include "robot/camera_motion.h"

namespace pbvs {

enum class ScenarioKind { kTwoView, kDecoupledEkf };

struct ScenarioEvaluation {
  double converge_rms = 0.001;     // m: "converged" once the model RMS stays below this...
  double converge_within = 20.0;   // s: ...from no later than this
  double final_rms = 0.0005;       // m: and ends below this
  double pose_error_after = 20.0;  // s: pose errors are averaged from here to the end
};

struct Scenario {
  std::string name;
  std::string description;
  std::string file;
  ScenarioKind kind = ScenarioKind::kDecoupledEkf;
  CameraConfig camera;
  RobotConfig robot;
  TargetConfig target;
  DecoupledEstimatorOptions estimator;
  Pose X_BO = Pose::Identity();    // true target frame in the base
  double pixel_noise_std = 0.5;    // px, simulated measurement noise
  double encoder_resolution = 0.0; // rad
  int trials = 1;
  uint64_t seed = 1;
  // kTwoView
  std::vector<CameraView> views;   // exactly two: k = 1, k = 2
  // kDecoupledEkf
  double duration = 60.0;          // s
  double camera_rate = 30.0;       // Hz
  EllipseMotion motion;
  ScenarioEvaluation evaluation;
};

// Loads a scenario and the camera, robot, target and estimator files it names (paths
// relative to the scenario file). Throws ConfigError naming file, key, expected, received.
Scenario LoadScenario(const std::string& path);

}  // namespace pbvs
