#include "estimation/ideal_model_estimator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "estimation/view_checks.h"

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
                                         const Pose& X_EC, const DecoupledEstimatorOptions& options,
                                         const Eigen::Matrix3Xd& true_points_O)
    : camera_(camera),
      layout_(layout),
      X_EC_(X_EC),
      options_(options),
      points_O_(true_points_O),
      pose_ekf_(camera, X_EC, options.pose_ekf),
      start_(camera, layout, X_EC, StartOptionsOf(options)) {
  options_.Validate();
  ValidateTrueModel(layout_, points_O_);
}

Eigen::MatrixXd IdealModelEstimator::model_covariance() const {
  return Eigen::MatrixXd::Zero(layout_.num_free(), layout_.num_free());
}

EstimatorFrameReport IdealModelEstimator::ProcessFrame(const View& view) {
  CheckView(kWho, layout_, view, has_frame_, last_utime_);
  EstimatorFrameReport report;
  has_frame_ = true;
  if (!initialized()) {
    last_utime_ = view.utime;
    if (const std::optional<StartEstimate> start = start_.Offer(view)) {
      InitializeFrom(*start, view);
      report.initialized_now = true;
    }
    return report;
  }
  const double dt = 1e-6 * static_cast<double>(view.utime - last_utime_);
  last_utime_ = view.utime;
  PoseUpdateResult update;
  bool numeric_failure = false;
  try {
    if (options_.pose_ekf.ego_motion) {
      pose_ekf_.PredictWithEgoMotion(dt, view.X_BE.inverse() * previous_X_BE_);
    } else {
      pose_ekf_.Predict(dt);
    }
    // The model is exact: the gate (if any) needs no allowance for its uncertainty.
    update = pose_ekf_.Update(view.uv_px, view.found, points_O_);
  } catch (const std::domain_error&) {
    numeric_failure = true;  // gimbal lock in the ego-motion transition
  }
  previous_X_BE_ = view.X_BE;
  if (numeric_failure || !pose_ekf_.state().allFinite() || !pose_ekf_.covariance().allFinite()) {
    Reset();
    report.reset_non_finite = true;
    return report;
  }
  ReportPoseUpdate(update, &report);
  tracking_.Frame(view.utime, update.updated, options_.lost_timeout);
  return report;
}

void IdealModelEstimator::StartFrom(const StartEstimate& start, const View& view) {
  ValidateStart(layout_, start);
  CheckStartView(kWho, view, has_frame_, last_utime_);
  Reset();
  has_frame_ = true;
  last_utime_ = view.utime;
  InitializeFrom(start, view);
}

void IdealModelEstimator::Reset() {
  pose_ekf_ = PoseEkf(camera_, X_EC_, options_.pose_ekf);
  start_.Reset();
  tracking_.Reset();
}

void IdealModelEstimator::InitializeFrom(const StartEstimate& start, const View& view) {
  pose_ekf_.Initialize(PoseVectorFromPose(start.X_EO));
  tracking_.Start(view.utime);
  previous_X_BE_ = view.X_BE;
}

}  // namespace pbvs
