#include "estimation/augmented_state_ekf.h"

#include <stdexcept>

#include "estimation/view_checks.h"

namespace pbvs {
namespace {

const char kWho[] = "augmented-state estimator";

}  // namespace

AugmentedStateEkf::AugmentedStateEkf(const PinholeCamera& camera, const TargetLayout& layout,
                                     const Pose& X_EC, const DecoupledEstimatorOptions& options)
    : camera_(camera),
      layout_(layout),
      X_EC_(X_EC),
      options_(options),
      filter_(camera, layout, X_EC, options.pose_ekf),
      start_(camera, layout, X_EC, StartOptionsOf(options)) {
  options_.Validate();
}

bool AugmentedStateEkf::model_converged() const {
  if (!initialized_) return false;
  return filter_.model_covariance().diagonal().maxCoeff() <
         options_.model_converged_std * options_.model_converged_std;
}

EstimatorFrameReport AugmentedStateEkf::ProcessFrame(const View& view) {
  CheckView(kWho, layout_, view, has_frame_, last_utime_);
  EstimatorFrameReport report;
  has_frame_ = true;
  if (!initialized_) {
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
      filter_.PredictWithEgoMotion(dt, view.X_BE.inverse() * previous_X_BE_);
    } else {
      filter_.Predict(dt);
    }
    update = filter_.Update(view.uv_px, view.found);
  } catch (const std::domain_error&) {
    numeric_failure = true;  // gimbal lock in the ego-motion transition
  }
  previous_X_BE_ = view.X_BE;
  if (numeric_failure || !filter_.finite()) {
    Reset();
    report.reset_non_finite = true;
    return report;
  }
  ReportPoseUpdate(update, &report);
  tracking_.Frame(view.utime, update.updated, options_.lost_timeout);
  return report;
}

void AugmentedStateEkf::StartFrom(const StartEstimate& start, const View& view) {
  ValidateStart(layout_, start);
  CheckStartView(kWho, view, has_frame_, last_utime_);
  Reset();
  has_frame_ = true;
  last_utime_ = view.utime;
  InitializeFrom(start, view);
}

void AugmentedStateEkf::Reset() {
  filter_ = AugmentedStateFilter(camera_, layout_, X_EC_, options_.pose_ekf);
  start_.Reset();
  initialized_ = false;
  tracking_.Reset();
}

void AugmentedStateEkf::InitializeFrom(const StartEstimate& start, const View& view) {
  filter_.Initialize(PoseVectorFromPose(start.X_EO), layout_.ModelVectorFromPoints(start.points_O),
                     start.model_std);
  initialized_ = true;
  tracking_.Start(view.utime);
  previous_X_BE_ = view.X_BE;
}

}  // namespace pbvs
