#pragma once
// Per-trial results of the offline experiments, per method.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose.h"

namespace pbvs {

// The names of the bundle adjustment's rows: over the views the primary estimator consumed,
// and over every image.
inline constexpr const char* kBundleAdjustmentConsumedViews = "ba_consumed_views";
inline constexpr const char* kBundleAdjustmentAllImages = "ba_all_images";

struct MethodTrials {
  explicit MethodTrials(std::string method_name) : name(std::move(method_name)) {}
  std::string name;                          // "midpoint", "rough", "dekf", "ideal_model"
  bool has_model = true;                     // ideal_model is given the true model
  std::vector<Eigen::VectorXd> model_errors; // per trial: |error| per free coordinate (m)
  std::vector<PoseVector> pose_errors;       // per trial: |error| per pose axis (m, rad)
  int failures = 0;                          // trials where the method gave no estimate
  // The online estimators of a decoupled-EKF scenario.
  std::vector<double> time_to_converge;      // s, NaN if it never converged
  std::vector<bool> converged;               // met the scenario's convergence criteria
  std::vector<bool> diverged;                // see ScenarioEvaluation::divergence_rms
  std::vector<std::string> divergence_reasons;  // one per diverged trial
  std::vector<double> nees;                  // per trial: final e^T P^-1 e of beta_O
  std::vector<double> mean_nis_per_dof;      // per trial, over its model updates
  std::vector<double> seconds_per_frame;     // per trial: wall time of one frame
  // RMS over trials of the model RMS error against time (m), at history_times.
  std::vector<double> history_times;
  std::vector<double> history_rmse;
  // The views its model updates consumed (in trial 1) and the Cramér-Rao bound over them
  // (sqrt of the diagonal, m); empty for estimators without view-pair updates.
  std::vector<int> consumed_frames;
  Eigen::VectorXd crlb_std_consumed;
  bool offline = false;                      // a batch method (bundle adjustment)
};

// The mean over trials of each coordinate's model error, model RMS against time.
struct ModelErrorHistory {
  std::vector<double> times;                 // s
  std::vector<Eigen::VectorXd> mean_errors;  // mean |error| per coordinate (m)
  std::vector<double> mean_rms;              // m
  std::vector<double> p95_rms;               // m
};

struct ExperimentResults {
  std::string scenario;
  std::string primary;                       // the estimator crlb_std_consumed_views is for
  std::string description;
  int trials = 0;
  uint64_t seed = 0;
  std::vector<std::string> coordinate_names;
  std::vector<MethodTrials> methods;
  ModelErrorHistory history;                 // decoupled EKF runs only
  // Decoupled EKF runs: sqrt of the Cramér-Rao bound of each model coordinate (m) over
  // every image of the trajectory and over the views the primary estimator's model EKF
  // consumed (the paper's schedule: frames 0, N, 2N, ...). Empty if not computed.
  Eigen::VectorXd crlb_std_all_images;
  Eigen::VectorXd crlb_std_consumed_views;
  double converge_rms = 0.0, converge_within = 0.0, final_rms = 0.0, pose_error_after = 0.0;
  int num_frames = 0;                        // per trial
  double simulated_seconds = 0.0;
  double wall_seconds = 0.0;
};

struct Scenario;
class TargetLayout;
// The results of `scenario` before any trial: its name, description, trials, seed and the
// names of `layout`'s model coordinates.
ExperimentResults ResultsFor(const Scenario& scenario, const TargetLayout& layout);

}  // namespace pbvs
