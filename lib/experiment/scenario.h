#pragma once
// An offline experiment scenario (config/scenarios/*.yaml): the world (arm, camera, target
// and where it stands), the sensor noise, and what to run: a two-view comparison of the
// midpoint and rough initialisations (the paper's Tables 1 and 2) or a decoupled-EKF run
// over time (section V.B).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/camera_config.h"
#include "config/robot_config.h"
#include "config/target_config.h"
#include "config/yaml_reader.h"
#include "estimation/decoupled_estimator.h"
#include "estimation/baselines/estimator_factory.h"
#include "experiment/scene_distribution_options.h"
#include "robot/camera_motion.h"

namespace pbvs {

enum class ScenarioKind { kTwoView, kDecoupledEkf };

// How the estimators of a decoupled-EKF scenario start.
enum class StartMethod {
  kEstimatorConfig,  // each as its estimator config says (initialization: rough | midpoint)
  kRough,            // all from the rough single-view estimate (section III)
  kMidpoint,         // all from the midpoint estimate (section II)
  kPerturbedTruth,   // all from the true model and pose plus Gaussian errors, at frame 0
};
const char* ToString(StartMethod method);

struct ScenarioStart {
  StartMethod method = StartMethod::kEstimatorConfig;
  double model_std = 0.005;                 // m, per model coordinate (kPerturbedTruth)
  double position_std = 0.01;               // m, per axis of the start pose
  double angle_std = 5.0 * M_PI / 180.0;    // rad, per angle of the start pose
};

// One online estimator run on the scenario's frames.
struct ScenarioEstimator {
  std::string name;  // its row in the tables
  EstimatorMethod method = EstimatorMethod::kDecoupled;
  EstimatorOptions options;
};

struct ScenarioEvaluation {
  double converge_rms = 0.001;     // m: "converged" once the model RMS stays below this...
  double converge_within = 20.0;   // s: ...from no later than this
  double final_rms = 0.0005;       // m: and ends below this
  double pose_error_after = 20.0;  // s: pose errors are averaged from here to the end
  // m: a trial has diverged for an estimator whose final model RMS error is above this,
  // whose estimate is not finite, or that is not tracking at the end.
  double divergence_rms = 0.005;
  double history_interval = 0.5;   // s between the samples of the model error history
};

// Every feature hidden (not found, u = v = NaN, as a tracker reports them) for `duration`
// s from `at` s: the loss test of the model-kept-across-a-loss item.
struct FeatureLoss {
  double at = 0.0;        // s
  double duration = 0.0;  // s; 0: no loss
  // After the features are back, the model error is compared with the one before the loss
  // this long after the return (s).
  double judge_after = 1.0;
  bool active() const { return duration > 0.0; }
  bool Hides(double t) const { return active() && t >= at && t < at + duration; }
};

struct Scenario {
  std::string name;
  std::string description;
  std::string file;
  ScenarioKind kind = ScenarioKind::kDecoupledEkf;
  CameraConfig camera;
  RobotConfig robot;
  TargetConfig target;
  EstimatorOptions estimator;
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
  ScenarioStart start;
  FeatureLoss loss;
  // The estimators run on the same frames (default: dekf and ideal_model with `estimator`);
  // the first of method dekf is the primary one, whose consumed views the bound and the
  // bundle adjustment use.
  std::vector<ScenarioEstimator> estimators;
  // Batch bundle adjustment of each trial over the views the primary estimator consumed,
  // and over every image.
  bool bundle_adjustment_consumed = false;
  bool bundle_adjustment_all = false;
  // Set: every trial is a scene of its own drawn from this (experiment/scene_distribution.h)
  // instead of the scene above, and the figures are reported over the scenes.
  std::optional<SceneDistributionOptions> scene_distribution;
};

// Loads a scenario and the camera, robot, target and estimator files it names (paths
// relative to the scenario file). Throws ConfigError naming file, key, expected, received.
Scenario LoadScenario(const std::string& path);
// The same from a reader (a study's variant: the base scenario with overrides merged in).
Scenario LoadScenario(const YamlReader& reader);

}  // namespace pbvs
