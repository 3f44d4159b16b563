#include "bench/stage_targets.h"

#include <cstdio>

namespace pbvs::bench {

const std::vector<StageTarget>& StageTargets() {
  // One camera frame is 33 ms at 30 Hz; the targets keep the whole chain (render, track,
  // estimate, control) well inside it on the 2-core machine the sim shares with the rest.
  static const std::vector<StageTarget> targets = {
      {"BM_CameraSimFrame/3", "render: camera sim frame, supersampling 3 (shipped)", 5e-3, ""},
      {"BM_CameraSimFrame/1", "render: camera sim frame, supersampling 1", 5e-3, ""},
      {"BM_DotTrackingWithPrediction", "track: dots, prediction windows", 1e-3, ""},
      {"BM_AprilTagDetection", "track: AprilTag, 5 tags, whole frame", 15e-3, ""},
      {"BM_EstimatorFrame", "paper-pair estimator frame (model update averaged in)", 50e-6, ""},
      // 1801 frames at the 50 us mean target; the per-frame mean and p99 are its counters.
      {"BM_EstimatorFrameShipped",
       "shipped estimator, whole 60 s run (1801 frames; mean_us, p99_us counters)",
       1801 * 50e-6, ""},
      {"BM_AugmentedFrame", "augmented-state EKF frame (baseline)", 50e-6, ""},
      {"BM_DualEkfFrame", "dual EKF frame (baseline)", 50e-6, ""},
      {"BM_IdealModelFrame", "ideal-model pose EKF frame (baseline)", 50e-6, ""},
      {"BM_PoseEkfStep", "pose-EKF step (predict + update)", 20e-6, ""},
      // The controller acts on every pose, between the estimator and the robot: 100 us is
      // under 10 % of the measured image-to-command latency (about 1.2 ms at the median)
      // and 0.3 % of a frame, so it never shows in the loop's delay.
      {"BM_ControllerStep", "controller step: status + pose -> command", 100e-6, ""},
      {"BM_ModelEkfUpdate", "model-EKF update", std::nullopt,
       "every 60th frame, inside the estimator frame"},
      {"BM_MidpointOfPoints", "midpoint of 5 points", std::nullopt,
       "every 60th frame, inside the estimator frame"},
      {"BM_RoughEstimation", "rough estimation (roll search + refinement)", std::nullopt,
       "once, at start and re-initialisation"},
      {"BM_BundleAdjustment", "bundle adjustment, whole 60 s run (every view)", std::nullopt,
       "offline"},
  };
  return targets;
}

const StageTarget* FindStageTarget(const std::string& benchmark) {
  for (const StageTarget& target : StageTargets()) {
    if (target.benchmark == benchmark) return &target;
  }
  return nullptr;
}

std::string FormatSeconds(double seconds) {
  const char* unit = "s";
  double value = seconds;
  if (seconds < 1e-6) {
    unit = "ns";
    value = seconds * 1e9;
  } else if (seconds < 1e-3) {
    unit = "us";
    value = seconds * 1e6;
  } else if (seconds < 1.0) {
    unit = "ms";
    value = seconds * 1e3;
  }
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g %s", value, unit);
  return text;
}

std::string FormatTarget(const StageTarget& target, bool with_reason) {
  if (target.target_s) return "<= " + FormatSeconds(*target.target_s);
  return with_reason ? "no target (" + target.why_none + ")" : "no target";
}

}  // namespace pbvs::bench
