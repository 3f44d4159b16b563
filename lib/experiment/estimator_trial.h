#pragma once
// One Monte Carlo trial of a decoupled-EKF scenario: the same simulated frames (true model
// projected with pixel noise, quantised encoders) fed to every estimator of the scenario,
// and what each of them did, measured against the truth.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "estimation/core/model_measurement.h"
#include "experiment/scenario.h"
#include "experiment/view_simulator.h"

namespace pbvs {

struct EstimatorTrialRecord {
  std::string name;
  bool initialized = false;
  int start_frame = -1;                // the frame it initialised at
  Eigen::VectorXd start_model_errors;  // |error| per coordinate at initialisation (m)
  PoseVector start_pose_errors = PoseVector::Zero();
  std::vector<double> history_rms;  // model RMS at each history sample (NaN: not started)
  std::vector<Eigen::VectorXd> update_errors;  // |error| per coordinate every N frames
  Eigen::VectorXd final_model_errors;          // |error| per coordinate at the end (m)
  double final_nees = std::nan("");            // e^T P^-1 e of beta_O at the end (NaN: no P)
  Eigen::VectorXd final_model_error;           // m, beta_O - truth at the end (signed)
  Eigen::MatrixXd final_model_covariance;      // m^2, P of beta_O at the end (empty: none)
  PoseVector pose_errors = PoseVector::Constant(std::nan(""));  // mean |error| over the window
  double time_to_converge = std::nan("");
  bool converged = false;
  bool diverged = false;
  std::string divergence_reason;     // empty unless diverged
  // The frames its model updates used: the view pairs' (decoupled EKF), every frame from
  // its start (augmented-state and dual EKF), none (ideal model).
  std::vector<int> consumed_frames;
  int model_updates = 0;
  double mean_nis_per_dof = std::nan("");  // of its model updates
  double seconds_per_frame = 0.0;          // wall time of ProcessFrame
  // scenario.loss: the model RMS error on the last frame before the loss and judge_after s
  // after the features are back, the time from the loss's start to the first LOST status,
  // and from the features' return to the first TRACKING one (NaN: never).
  double loss_rms_before = std::nan("");
  double loss_rms_after = std::nan("");
  double loss_lost_after = std::nan("");
  double loss_reacquired_after = std::nan("");
};

struct TrialRecord {
  std::vector<EstimatorTrialRecord> estimators;  // in the scenario's order
  std::vector<View> views;                       // every frame as the estimators saw it
  std::vector<Pose> X_BC_true;                   // the true camera pose of every frame
  // The primary (first dekf) estimator's start, for the bundle adjustment's start.
  bool has_start = false;
  Eigen::Matrix3Xd start_points_O;
  Pose start_X_BO = Pose::Identity();
};

// Frame i is at t = i / camera_rate; history samples every evaluation.history_interval s,
// update_errors every estimator's model_update_interval frames from frame 0.
// encoder: the encoder reading of each frame (null: the true joints quantised).
TrialRecord RunEstimatorTrial(const Scenario& scenario, const ViewSimulator& simulator,
                              const std::vector<JointVector>& trajectory, uint64_t seed,
                              const std::vector<JointVector>* encoder = nullptr);

// Index of the scenario's primary estimator (the first of method dekf), or -1.
int PrimaryEstimatorIndex(const Scenario& scenario);

}  // namespace pbvs
