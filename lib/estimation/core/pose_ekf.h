#pragma once
// The pose EKF of the paper's section IV: 12 states (pose_state.h), constant-velocity
// propagation (pose_process_model.h), update on the 2p image coordinates through the pinhole
// output equation (pose_measurement_model.h) with the current target model.

#include <vector>

#include <Eigen/Core>

#include "estimation/core/pose_measurement_model.h"
#include "estimation/core/pose_process_model.h"
#include "estimation/core/pose_state.h"

namespace pbvs {

struct PoseEkfOptions {
  double pixel_std = 0.5;          // px, the measurement noise R_k = pixel_std^2 I
  PoseProcessNoise process_noise;
  double initial_position_std = 0.02;   // m
  double initial_angle_std = 0.35;      // rad
  double initial_linear_rate_std = 0.05;   // m/s
  double initial_angular_rate_std = 0.3;   // rad/s
  int min_features = 3;            // fewer: predict only
  // Predict with the encoders' end-effector motion (PredictWithEgoMotion) instead of the
  // paper's pure constant-velocity model, wherever the caller has that motion.
  bool ego_motion = false;
  // The still arm (docs/decoupled_ekf.md, "A precise finish"): while the flange moved less
  // than still_translation (m) and still_rotation (rad) since the previous frame by the
  // encoders, the target being static, the relative pose changes only by that measured
  // motion. The prediction then moves the pose by it (PredictStill), holds the rates at zero
  // and adds no process noise, so the estimate integrates every frame of the still phase and
  // its std falls as 1 / sqrt(frames) instead of settling where the random-walk process noise
  // meets the pixel noise. Any larger motion returns to the constant-velocity model, the
  // rates free again. 0 for either disables it.
  double still_translation = 0.0;  // m per frame, >= 0
  double still_rotation = 0.0;     // rad per frame, >= 0
  bool still_enabled() const { return still_translation > 0.0 && still_rotation > 0.0; }
  // Per-feature chi-square gate on the normalised innovation (2 dof); 0 disables it.
  double gate_chi2 = 0.0;
  void Validate() const;
};

struct PoseUpdateResult {
  bool updated = false;       // false: too few usable features, predict only
  int num_used = 0;           // features that entered the update
  int num_gated = 0;          // features rejected by the innovation gate
  std::vector<int> gated;     // their model indices
  bool gate_overridden = false;  // the gate rejected most features and was ignored
  double innovation_rms_px = 0.0;
};

class PoseEkf {
 public:
  PoseEkf(const PinholeCamera& camera, const Pose& X_EC, const PoseEkfOptions& options);

  void Initialize(const PoseVector& W_EO, const PoseVector& W_EO_dot = PoseVector::Zero());
  void Initialize(const PoseState& x, const PoseCovariance& P);
  bool initialized() const { return initialized_; }

  // x_{k,k-1} = A2 x_{k-1,k-1}, P_{k,k-1} = A2 P A2^T + Q_{k-1}. Predict and Update throw
  // std::logic_error before Initialize.
  void Predict(double dt);
  // The ego-motion-aided prediction (pose_process_model.h): the relative pose moved by the
  // end-effector motion X_{E_k E_{k-1}} measured by the encoders, P = F P F^T + Q. Throws
  // std::logic_error before Initialize.
  void PredictWithEgoMotion(double dt, const Pose& X_EkEkm1);
  // The still arm's prediction (still_translation above): the pose moved by the measured
  // flange motion, the rates and their covariance set to zero, no process noise.
  void PredictStill(const Pose& X_EkEkm1);
  // Leaves the still phase: the rates, zero, get their initial covariance back
  // (initial_*_rate_std), so the constant-velocity model can follow motion again.
  void ReleaseRates();
  // The measurement update with the features flagged in `found` (uv_px: 2 x p, layout
  // order) and the model points_O (3 x p). `point_covariances` (empty, or one 3 x 3 per
  // point, in O) is the model's own uncertainty: the gate adds J_j Sigma_j J_j^T
  // (J_j = d(u, v)/d(p_O)) to feature j's innovation covariance, so that the errors of an
  // uncertain model (the rough start) are not taken for outliers. The update itself treats
  // the model as exact, as the paper's pose EKF does. apply_gate = false skips the gate
  // for this update (gate_chi2 = 0 always does).
  PoseUpdateResult Update(const Eigen::Matrix2Xd& uv_px, const std::vector<bool>& found,
                          const Eigen::Matrix3Xd& points_O,
                          const std::vector<Matrix3>& point_covariances = {},
                          bool apply_gate = true);

  const PoseState& state() const { return x_; }
  const PoseCovariance& covariance() const { return P_; }
  PoseVector pose() const { return PoseVectorOf(x_); }
  Pose X_EO() const { return PoseFromVector(pose()); }
  // Per-axis std of [X Y Z phi theta psi].
  PoseVector pose_std() const;
  const PoseMeasurementModel& measurement_model() const { return measurement_model_; }
  const PoseEkfOptions& options() const { return options_; }

 private:
  PoseMeasurementModel measurement_model_;
  PoseEkfOptions options_;
  PoseState x_ = PoseState::Zero();
  PoseCovariance P_ = PoseCovariance::Identity();
  bool initialized_ = false;
};

}  // namespace pbvs
