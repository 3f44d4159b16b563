#include "estimation/baselines/dual_ekf.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <stdexcept>

#include "estimation/core/kalman_update.h"
#include "estimation/core/model_projection.h"

namespace pbvs {
namespace {

const char kWho[] = "dual EKF";

}  // namespace

DualEkf::DualEkf(const PinholeCamera& camera, const TargetLayout& layout, const Pose& X_EC,
                 const EstimatorOptions& options)
    : FilterEstimator(kWho, camera, layout, X_EC, options),
      pose_ekf_(camera, X_EC, options.pose_ekf),
      beta_(Eigen::VectorXd::Zero(layout.num_free())),
      P_beta_(Eigen::MatrixXd::Zero(layout.num_free(), layout.num_free())) {}

bool DualEkf::model_converged() const {
  if (!initialized()) return false;
  return P_beta_.diagonal().maxCoeff() <
         options_.model_converged_std * options_.model_converged_std;
}

PoseUpdateResult DualEkf::StepFilter(double dt, const Pose& X_EkEkm1, const View& view) {
  if (options_.pose_ekf.ego_motion) {
    pose_ekf_.PredictWithEgoMotion(dt, X_EkEkm1);
  } else {
    pose_ekf_.Predict(dt);
  }
  const PoseState x_prior = pose_ekf_.state();
  const Eigen::Matrix3Xd points_O = this->points_O();
  const bool gate = options_.pose_ekf.gate_chi2 > 0.0;
  const PoseUpdateResult update = pose_ekf_.Update(
      view.uv_px, view.found, points_O,
      gate ? PointCovariancesOf(layout_, P_beta_) : std::vector<Matrix3>(), gate);
  if (update.updated) {
    // The features the pose filter used: PoseEkf::Update's selection at the same a
    // priori pose, less those its gate rejected.
    const Pose X_CO =
        pose_ekf_.measurement_model().X_CE() * PoseFromVector(PoseVectorOf(x_prior));
    std::vector<int> used;
    for (const int j : UsableFeatures(view.uv_px, view.found, X_CO, points_O)) {
      if (std::find(update.gated.begin(), update.gated.end(), j) == update.gated.end()) {
        used.push_back(j);
      }
    }
    UpdateModel(view, x_prior, used);
  }
  return update;
}

bool DualEkf::FilterFinite() const {
  return pose_ekf_.state().allFinite() && pose_ekf_.covariance().allFinite() &&
         beta_.allFinite() && P_beta_.allFinite();
}

void DualEkf::UpdateModel(const View& view, const PoseState& x_prior,
                          const std::vector<int>& used) {
  const PoseMeasurementModel& measurement_model = pose_ekf_.measurement_model();
  const Eigen::Matrix3Xd points_O = this->points_O();
  const Pose X_CO = measurement_model.X_CE() * PoseFromVector(PoseVectorOf(x_prior));
  Eigen::VectorXd predicted;
  Eigen::MatrixXd H_pose;
  measurement_model.PredictWithJacobian(x_prior, points_O, used, &predicted, &H_pose);
  const Eigen::MatrixXd H =
      ModelProjectionJacobian(measurement_model.camera(), layout_, X_CO, points_O, used);
  const int m = static_cast<int>(used.size());
  Eigen::VectorXd z(2 * m);
  for (int k = 0; k < m; ++k) z.segment<2>(2 * k) = view.uv_px.col(used[k]);
  const Eigen::VectorXd innovation = z - predicted;
  // The model EKF of section IV with the image output equation: A1 = I, so the prediction
  // leaves beta and P unchanged; K = P H^T (R + H P H^T)^-1 with R = sigma^2 I.
  const double r = options_.pose_ekf.pixel_std * options_.pose_ekf.pixel_std;
  KalmanUpdate(H, innovation, r, &beta_, &P_beta_);
}

void DualEkf::ResetFilter() {
  pose_ekf_ = PoseEkf(camera_, X_EC_, options_.pose_ekf);
  beta_.setZero();
  P_beta_.setZero();
}

void DualEkf::InitializeFilter(const StartEstimate& start) {
  const int n = layout_.num_free();
  beta_ = layout_.ModelVectorFromPoints(start.points_O);
  P_beta_ = start.model_std * start.model_std * Eigen::MatrixXd::Identity(n, n);
  pose_ekf_.Initialize(PoseVectorFromPose(start.X_EO));
}

}  // namespace pbvs
