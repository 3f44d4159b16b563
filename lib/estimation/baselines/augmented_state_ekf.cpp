#include "estimation/baselines/augmented_state_ekf.h"


namespace pbvs {
namespace {

const char kWho[] = "augmented-state estimator";

}  // namespace

AugmentedStateEkf::AugmentedStateEkf(const PinholeCamera& camera, const TargetLayout& layout,
                                     const Pose& X_EC, const EstimatorOptions& options)
    : FilterEstimator(kWho, camera, layout, X_EC, options),
      filter_(camera, layout, X_EC, options.pose_ekf) {}

bool AugmentedStateEkf::model_converged() const {
  if (!initialized_) return false;
  return filter_.model_covariance().diagonal().maxCoeff() <
         options_.model_converged_std * options_.model_converged_std;
}

void AugmentedStateEkf::InitializeFilter(const StartEstimate& start) {
  filter_.Initialize(PoseVectorFromPose(start.X_EO), layout_.ModelVectorFromPoints(start.points_O),
                     start.model_std);
  initialized_ = true;
}

PoseUpdateResult AugmentedStateEkf::StepFilter(double dt, const Pose& X_EkEkm1,
                                               const View& view) {
  if (options_.pose_ekf.ego_motion) {
    filter_.PredictWithEgoMotion(dt, X_EkEkm1);
  } else {
    filter_.Predict(dt);
  }
  return filter_.Update(view.uv_px, view.found);
}

bool AugmentedStateEkf::FilterFinite() const { return filter_.finite(); }

void AugmentedStateEkf::ResetFilter() {
  filter_ = AugmentedStateFilter(camera_, layout_, X_EC_, options_.pose_ekf);
  initialized_ = false;
}

}  // namespace pbvs
