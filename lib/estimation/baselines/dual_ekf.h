#pragma once
// The dual EKF baseline behind TargetEstimator (name "dual"): the alternative the paper
// tried before the decoupled EKF (section IV, citing Wan and Nelson [12]), two Kalman
// filters for state and parameters that share the image output equation (2):
//   - the pose EKF (pose_ekf.h) with the model filter's current model as if it were exact;
//   - a model EKF with state beta_O (3p-6), A1 = I and no process noise, updated every
//     frame on the same image coordinates with H = dG/dbeta_O (model_projection.h).
// The paper says no more than that. Where it is silent this follows the classic dual EKF
// of Wan and Nelson: each filter treats the other's estimate as known, so
//   - both updates use the a priori pose x_{k,k-1} and the a priori model, and so the same
//     innovation s_k - G(x_{k,k-1}, beta_{k-1}): the model filter's H is evaluated at the
//     pose filter's prediction, not at its update (which has already absorbed the
//     innovation);
//   - the model filter's R is the pixel noise alone, sigma^2 I, without the pose filter's
//     uncertainty H_x P_x H_x^T (and the pose filter's R leaves out the model's).
// This coupling through one output equation, with neither filter aware of the other's
// errors, is what the paper blames for the dual EKF's inconsistent model estimates, and it
// shows even on exact data: the truth is a fixed point, but from a start a few mm (pose) or
// 0.1 mm (model) off, the pose filter absorbs the model's errors and the model filter the
// pose's, and the pair settles away from the truth (the model-filter-at-the-updated-pose
// variant does the same).
// Started exactly like the decoupled EKF (EstimatorStart), from the same options.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "camera/pinhole_camera.h"
#include "estimation/estimator_options.h"
#include "estimation/init/estimator_start.h"
#include "estimation/baselines/filter_estimator.h"
#include "estimation/core/pose_ekf.h"
#include "estimation/target_estimator.h"
#include "target/target_layout.h"

namespace pbvs {

class DualEkf final : public FilterEstimator {
 public:
  // Reads options.pose_ekf, the start options (StartOptionsOf), lost_timeout and
  // model_converged_std. With pose_ekf.gate_chi2 > 0 the pose filter gates as in the
  // decoupled EKF, allowing for the model filter's per-point covariance, and the model
  // filter leaves out the features the pose filter gated.
  DualEkf(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC,
          const EstimatorOptions& options);

  std::string name() const override { return "dual"; }

  bool initialized() const override { return pose_ekf_.initialized(); }
  PoseVector pose() const override { return pose_ekf_.pose(); }
  PoseVector pose_std() const override { return pose_ekf_.pose_std(); }
  Eigen::Matrix3Xd points_O() const override { return layout_.PointsFromModelVector(beta_); }
  Eigen::VectorXd beta_O() const override { return beta_; }
  Eigen::MatrixXd model_covariance() const override { return P_beta_; }
  bool model_converged() const override;
  const PoseEkf& pose_ekf() const { return pose_ekf_; }

 private:
  void InitializeFilter(const StartEstimate& start) override;
  PoseUpdateResult StepFilter(double dt, const Pose& X_EkEkm1, const View& view) override;
  bool FilterFinite() const override;
  void ResetFilter() override;
  // The model filter's update on the features `used` with the a priori pose x_prior and the
  // a priori model (the one the pose filter used).
  void UpdateModel(const View& view, const PoseState& x_prior, const std::vector<int>& used);

  PoseEkf pose_ekf_;
  Eigen::VectorXd beta_;
  Eigen::MatrixXd P_beta_;
};

}  // namespace pbvs
