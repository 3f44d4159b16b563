#pragma once
// Per-trial results of the offline experiments, per method.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose.h"

namespace pbvs {

struct MethodTrials {
  explicit MethodTrials(std::string method_name) : name(std::move(method_name)) {}
  std::string name;                          // "midpoint", "rough", "dekf", "ideal_model"
  bool has_model = true;                     // ideal_model is given the true model
  std::vector<Eigen::VectorXd> model_errors; // per trial: |error| per free coordinate (m)
  std::vector<PoseVector> pose_errors;       // per trial: |error| per pose axis (m, rad)
  int failures = 0;                          // trials where the method gave no estimate
  // Decoupled EKF only.
  std::vector<double> time_to_converge;      // s, NaN if it never converged
  std::vector<bool> converged;               // met the scenario's convergence criteria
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
  std::string description;
  int trials = 0;
  uint64_t seed = 0;
  std::vector<std::string> coordinate_names;
  std::vector<MethodTrials> methods;
  ModelErrorHistory history;                 // decoupled EKF runs only
  // Decoupled EKF runs: sqrt of the Cramér-Rao bound of each model coordinate (m) over
  // every image of the trajectory and over the views the model EKF consumed (frames 0, N,
  // 2N, ...). Empty if not computed.
  Eigen::VectorXd crlb_std_all_images;
  Eigen::VectorXd crlb_std_consumed_views;
  double converge_rms = 0.0, converge_within = 0.0, final_rms = 0.0, pose_error_after = 0.0;
  double simulated_seconds = 0.0;
  double wall_seconds = 0.0;
};

}  // namespace pbvs
