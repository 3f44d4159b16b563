#include "estimation/baselines/ideal_model_estimator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>


namespace pbvs {
namespace {

const char kWho[] = "ideal-model estimator";
constexpr double kFrameTolerance = 1e-9;  // m

}  // namespace

void ValidateTrueModel(const TargetLayout& layout, const Eigen::Matrix3Xd& points_O) {
  if (points_O.cols() != layout.num_points() || !points_O.allFinite()) {
    std::ostringstream msg;
    msg << kWho << ": expected the true model as 3 x " << layout.num_points()
        << " finite points, received 3 x " << points_O.cols()
        << (points_O.allFinite() ? "" : " with NaN or infinity");
    throw std::invalid_argument(msg.str());
  }
  // The model must be in the frame the start and the other estimators use (Fig. 2), or the
  // pose it is compared by means something else.
  const double residual =
      (points_O - layout.PointsFromModelVector(layout.ModelVectorFromPoints(points_O)))
          .cwiseAbs()
          .maxCoeff();
  if (residual > kFrameTolerance) {
    std::ostringstream msg;
    msg << kWho << ": expected the true model in the target frame (origin, axis and plane "
        << "features with their fixed coordinates zero), received a fixed coordinate of "
        << residual << " m";
    throw std::invalid_argument(msg.str());
  }
}

IdealModelEstimator::IdealModelEstimator(const PinholeCamera& camera, const TargetLayout& layout,
                                         const Pose& X_EC, const EstimatorOptions& options,
                                         const Eigen::Matrix3Xd& true_points_O)
    : FilterEstimator(kWho, camera, layout, X_EC, options),
      points_O_(true_points_O),
      pose_ekf_(camera, X_EC, options.pose_ekf) {
  ValidateTrueModel(layout_, points_O_);
}

Eigen::MatrixXd IdealModelEstimator::model_covariance() const {
  return Eigen::MatrixXd::Zero(layout_.num_free(), layout_.num_free());
}

void IdealModelEstimator::InitializeFilter(const StartEstimate& start) {
  pose_ekf_.Initialize(PoseVectorFromPose(start.X_EO));
}

PoseUpdateResult IdealModelEstimator::StepFilter(double dt, const Pose& X_EkEkm1,
                                                 const View& view) {
  if (options_.pose_ekf.ego_motion) {
    pose_ekf_.PredictWithEgoMotion(dt, X_EkEkm1);
  } else {
    pose_ekf_.Predict(dt);
  }
  // The model is exact: the gate (if any) needs no allowance for its uncertainty.
  return pose_ekf_.Update(view.uv_px, view.found, points_O_);
}

bool IdealModelEstimator::FilterFinite() const {
  return pose_ekf_.state().allFinite() && pose_ekf_.covariance().allFinite();
}

void IdealModelEstimator::ResetFilter() { pose_ekf_ = PoseEkf(camera_, X_EC_, options_.pose_ekf); }

}  // namespace pbvs
