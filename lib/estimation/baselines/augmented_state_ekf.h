#pragma once
// The augmented-state EKF baseline behind TargetEstimator (name "augmented"): the filter of
// augmented_state_filter.h (pose and model in one state, updated on the image coordinates
// only), started exactly like the decoupled EKF (EstimatorStart with the same options) so
// that the two are compared from the same initial estimate. Read the observability note in
// augmented_state_filter.h: without options.pose_ekf.ego_motion the model's scale stays
// where the start put it.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "camera/pinhole_camera.h"
#include "estimation/baselines/augmented_state_filter.h"
#include "estimation/estimator_options.h"
#include "estimation/init/estimator_start.h"
#include "estimation/baselines/filter_estimator.h"
#include "estimation/target_estimator.h"
#include "target/target_layout.h"

namespace pbvs {

class AugmentedStateEkf final : public FilterEstimator {
 public:
  // Reads options.pose_ekf (noise, initial stds, min_features, ego_motion, gate_chi2), the
  // start options (StartOptionsOf), lost_timeout and model_converged_std; the model EKF's and
  // the model update schedule's options do not apply.
  AugmentedStateEkf(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC,
                    const EstimatorOptions& options);

  std::string name() const override { return "augmented"; }

  bool initialized() const override { return initialized_; }
  PoseVector pose() const override { return filter_.pose(); }
  PoseVector pose_std() const override { return filter_.pose_std(); }
  Eigen::Matrix3Xd points_O() const override { return filter_.points_O(); }
  Eigen::VectorXd beta_O() const override { return filter_.beta_O(); }
  Eigen::MatrixXd model_covariance() const override { return filter_.model_covariance(); }
  bool model_converged() const override;
  const AugmentedStateFilter& filter() const { return filter_; }

 private:
  void InitializeFilter(const StartEstimate& start) override;
  PoseUpdateResult StepFilter(double dt, const Pose& X_EkEkm1, const View& view) override;
  bool FilterFinite() const override;
  void ResetFilter() override;

  AugmentedStateFilter filter_;
  bool initialized_ = false;
};

}  // namespace pbvs
