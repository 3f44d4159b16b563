#pragma once
// The ideal-model baseline behind TargetEstimator (name "ideal_model"): the pose EKF given
// the true target model, as in the paper's experiments, where "a separate pose estimation
// EKF using the constant 'ideal' target model operates simultaneously" (section V.B) to
// compare the decoupled EKF's pose with. Simulation only: the true model comes from the
// scenario. It starts at the pose of the same start as the other estimators (EstimatorStart
// with the same options) and discards that start's model.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "camera/pinhole_camera.h"
#include "estimation/estimator_options.h"
#include "estimation/init/estimator_start.h"
#include "estimation/baselines/filter_estimator.h"
#include "estimation/core/pose_ekf.h"
#include "estimation/target_estimator.h"
#include "target/target_layout.h"

namespace pbvs {

class IdealModelEstimator final : public FilterEstimator {
 public:
  // true_points_O: 3 x p, finite, in the layout's target frame (Fig. 2: the coordinates
  // the frame fixes are zero); throws std::invalid_argument otherwise. Reads
  // options.pose_ekf, the start options (StartOptionsOf) and lost_timeout.
  IdealModelEstimator(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC,
                      const EstimatorOptions& options,
                      const Eigen::Matrix3Xd& true_points_O);

  // It starts at the start's X_EO; the start's points_O must still be valid (ValidateStart)
  // but are unused. Reset forgets the pose, never the true model.
  std::string name() const override { return "ideal_model"; }

  bool initialized() const override { return pose_ekf_.initialized(); }
  PoseVector pose() const override { return pose_ekf_.pose(); }
  PoseVector pose_std() const override { return pose_ekf_.pose_std(); }
  Eigen::Matrix3Xd points_O() const override { return points_O_; }
  Eigen::VectorXd beta_O() const override { return layout_.ModelVectorFromPoints(points_O_); }
  Eigen::MatrixXd model_covariance() const override;
  bool model_converged() const override { return true; }
  const PoseEkf& pose_ekf() const { return pose_ekf_; }

 private:
  void InitializeFilter(const StartEstimate& start) override;
  PoseUpdateResult StepFilter(double dt, const Pose& X_EkEkm1, const View& view) override;
  bool FilterFinite() const override;
  void ResetFilter() override;

  Eigen::Matrix3Xd points_O_;
  PoseEkf pose_ekf_;
};

// Throws std::invalid_argument unless points_O is 3 x p, finite, and zero in the
// coordinates the layout's target frame fixes (to within 1e-9 m).
void ValidateTrueModel(const TargetLayout& layout, const Eigen::Matrix3Xd& points_O);

}  // namespace pbvs
