#pragma once
// The augmented-state EKF the paper names as the first classic way to estimate the model
// and the pose together (section IV, citing [6] for its convergence problems): one filter
// whose state is the pose EKF's 12 states followed by the model beta_O (3p-6), updated on
// the image coordinates through the output equation (2) alone.
//
//   x = [x_pose (pose_state.h order); beta_O],
//   propagation  x_pose as the pose EKF (A2 and Q, or the ego-motion transition), beta_O
//                constant with no process noise (A1 = I), cross-covariances carried along;
//   update       s = G(W_EO, beta_O) (eq. 2), H = [dG/dx_pose, dG/dbeta_O], R = sigma^2 I.
//
// Observability: with the pure constant-velocity model and no encoder information, scaling
// the model and the translation (and its rate) together by any s > 0 leaves every image and
// the process model unchanged, so the images alone cannot fix the model's scale; only the
// prior (the start's model std) pins it, and the scale error of the start stays. With the
// ego-motion transition the encoders' metric end-effector motion enters the prediction, and
// moving the camera by a known distance makes the scale observable.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "camera/pinhole_camera.h"
#include "estimation/core/pose_ekf.h"
#include "estimation/core/pose_measurement_model.h"
#include "estimation/core/pose_state.h"
#include "target/target_layout.h"

namespace pbvs {

// Index of beta_O's first entry in the augmented state.
constexpr int kAugmentedModelOffset = kPoseStateSize;

// The augmented transition x_k = f(x_{k-1}) and its Jacobian F = df/dx (written to *F):
// the constant-velocity model A2 when X_EkEkm1 is empty, else EgoMotionTransition with the
// encoders' X_{E_k E_{k-1}}; beta_O unchanged. Throws std::invalid_argument for a state
// shorter than the pose part or dt < 0, std::domain_error at gimbal lock (ego motion).
Eigen::VectorXd AugmentedTransition(const Eigen::VectorXd& x, double dt,
                                    const std::optional<Pose>& X_EkEkm1, Eigen::MatrixXd* F);

class AugmentedStateFilter {
 public:
  AugmentedStateFilter(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC,
                       const PoseEkfOptions& options);

  // Pose with the pose EKF's initial stds (options.initial_*), rates W_EO_dot, beta_O with
  // model_std^2 I, no initial correlation. Throws std::invalid_argument for a beta_O of the
  // wrong size or non-finite input.
  void Initialize(const PoseVector& W_EO, const Eigen::VectorXd& beta_O, double model_std,
                  const PoseVector& W_EO_dot = PoseVector::Zero());
  bool initialized() const { return initialized_; }

  // P = F P F^T + Q with Q = the pose EKF's process noise on the pose block only. Throw
  // std::logic_error before Initialize.
  void Predict(double dt);
  void PredictWithEgoMotion(double dt, const Pose& X_EkEkm1);
  // The measurement update on the flagged features (uv_px: 2 x p, layout order) with
  // R = pixel_std^2 I. With options.gate_chi2 > 0 each feature is gated on its 2 x 2 block
  // of the full innovation covariance H P H^T + R (pose and model uncertainty and their
  // correlation), and the gate is ignored when it would reject most features, as in
  // PoseEkf::Update. Fewer than options.min_features usable features: no update.
  PoseUpdateResult Update(const Eigen::Matrix2Xd& uv_px, const std::vector<bool>& found);

  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  PoseState pose_state() const { return x_.head<kPoseStateSize>(); }
  PoseVector pose() const { return PoseVectorOf(pose_state()); }
  PoseVector pose_std() const;
  Eigen::VectorXd beta_O() const { return x_.tail(layout_.num_free()); }
  Eigen::MatrixXd model_covariance() const;
  Eigen::Matrix3Xd points_O() const { return layout_.PointsFromModelVector(beta_O()); }
  bool finite() const { return x_.allFinite() && P_.allFinite(); }

 private:
  void Propagate(double dt, const std::optional<Pose>& X_EkEkm1);

  PoseMeasurementModel measurement_model_;
  TargetLayout layout_;
  PoseEkfOptions options_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  bool initialized_ = false;
};

}  // namespace pbvs
