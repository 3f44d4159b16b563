#pragma once
// The estimator study over random scenes: a dekf scenario with a `scene_distribution:` block
// runs each trial on a scene of its own (experiment/scene_distribution.h), its estimators
// from the scenario's start, the batch bundle adjustment over all of its images alongside,
// and reports every figure over the scenes (median, p95, worst) against the targets the
// estimator is held to (docs/RESULTS.md, "Beyond the paper's scene").

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "experiment/scenario.h"
#include "geometry/pose.h"

namespace pbvs {

struct SceneRecord {
  uint64_t seed = 0;
  std::string description;  // DrawnScene::Describe()
  std::string family;
  int features = 0;
  int dof = 0;                       // 3p - 6
  double rmse = std::nan("");        // m, the primary's final model RMS error
  double ba_rmse = std::nan("");     // m, the bundle adjustment over every image
  double ratio = std::nan("");       // rmse / ba_rmse
  double nees = std::nan("");        // the primary's final e^T P^-1 e
  bool nees_in_band = false;         // inside chi-square(dof)'s 95 % band
  double time_to_1mm = std::nan(""); // s, stays below converge_rms from then on (NaN: never)
  double worst_after = std::nan(""); // m, the largest model RMS from `early_time` on
  PoseVector pose_error = PoseVector::Constant(std::nan(""));        // primary, mean |e|
  PoseVector ideal_pose_error = PoseVector::Constant(std::nan(""));  // ideal-model filter
  double seconds_per_frame = 0.0;    // the primary's ProcessFrame
  double mean_nis_per_dof = std::nan("");  // of the primary's model updates
  // Consistency diagnostics against the bundle adjustment's own covariance C (pixel_std^2
  // (J^T J)^-1): its NEES e_BA^T C^-1 e_BA / dof (about 1 if the data are what the noise
  // model says), the primary's P against C (the geometric mean of the generalised
  // eigenvalues of (P, C): 1 when P is as large as the bound), and the primary's error
  // under C (e^T C^-1 e / dof: its error against the bound, whatever its P says).
  double ba_nees_per_dof = std::nan("");
  // m, the bundle adjustment over the views of the first early_time s: whether "below 1 mm
  // within early_time" is possible at all with what the scene shows by then.
  double ba_early_rmse = std::nan("");
  // The scenario's feature loss (FeatureLoss): the model error judge_after s after the
  // features are back over the one before the loss, and the times to LOST from the loss's
  // start and to TRACKING from the features' return (s; NaN: never, or no loss).
  double loss_ratio = std::nan("");
  double loss_lost_after = std::nan("");
  double loss_reacquired_after = std::nan("");
  double covariance_to_ba = std::nan("");
  double error_under_ba_per_dof = std::nan("");
  bool diverged = false;
  std::string divergence_reason;
};

struct SceneStudyResults {
  std::string scenario;
  std::string description;
  std::string primary;  // the estimator the figures are of
  double pixel_noise_std = 0.0;
  double duration = 0.0;
  double early_time = 5.0;      // s: "below 1 mm within" and "worst after" use it
  double converge_rms = 0.001;  // m
  FeatureLoss loss;             // the scenario's (inactive: none)
  double lost_timeout = 0.5;    // s, the primary's: LOST is due within it
  double camera_rate = 30.0;    // Hz
  uint64_t seed = 0;
  std::vector<SceneRecord> scenes;
  double wall_seconds = 0.0;
};

// progress(done, total, the scene just run).
using SceneProgress = std::function<void(int, int, const SceneRecord&)>;

// scenario.trials scenes from seeds seed, seed + 1, ...; every estimator's pixel_std set to
// the scenes' pixel noise (when it is > 0). Throws std::invalid_argument if the
// scenario has no scene_distribution, no dekf estimator or no ideal_model estimator.
SceneStudyResults RunSceneStudy(const Scenario& scenario, const SceneProgress& progress = {});

void WriteSceneStudyMarkdown(const SceneStudyResults& results, std::ostream& out);
// One row per scene.
void WriteSceneStudyCsv(const SceneStudyResults& results, std::ostream& out);
// The summary figures and every scene's row.
void WriteSceneStudyJson(const SceneStudyResults& results, std::ostream& out);

}  // namespace pbvs
