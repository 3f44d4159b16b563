#pragma once
// What the baseline estimators share around their filter, so that only the filter differs
// between them: the frame checks (view_checks.h), the start (EstimatorStart with the
// decoupled EKF's options, so that every estimator starts from the same estimate), the time
// step and the encoders' end-effector motion since the last frame, the reset when the state
// stops being finite (or the ego-motion transition meets gimbal lock), and the TRACKING /
// LOST status.

#include <cstdint>
#include <string>

#include "camera/pinhole_camera.h"
#include "estimation/estimator_options.h"
#include "estimation/init/estimator_start.h"
#include "estimation/target_estimator.h"
#include "estimation/tracking_status.h"
#include "target/target_layout.h"

namespace pbvs {

class FilterEstimator : public TargetEstimator {
 public:
  EstimatorFrameReport ProcessFrame(const View& view) final;
  void StartFrom(const StartEstimate& start, const View& view) final;
  // Forgets the estimate; frames must still come after last_utime().
  void Reset() final;
  EstimatorStatus status() const final { return tracking_.status(); }
  int64_t last_utime() const { return last_utime_; }

 protected:
  // `who` starts every error message. Reads the start options (StartOptionsOf) and
  // lost_timeout; validates `options`.
  FilterEstimator(std::string who, const PinholeCamera& camera, const TargetLayout& layout,
                  const Pose& X_EC, const EstimatorOptions& options);

  // The filter starts from `start` (validated).
  virtual void InitializeFilter(const StartEstimate& start) = 0;
  // One frame after the start: the prediction over dt s, during which the encoders measured
  // the end-effector motion X_EkEkm1 = X_{E_k E_(k-1)}, then the update on `view`. May throw
  // std::domain_error (gimbal lock in the ego-motion transition): the estimator then resets.
  virtual PoseUpdateResult StepFilter(double dt, const Pose& X_EkEkm1, const View& view) = 0;
  virtual bool FilterFinite() const = 0;
  // Back to the state before InitializeFilter.
  virtual void ResetFilter() = 0;

  // What every filter is built from.
  const PinholeCamera camera_;
  const TargetLayout layout_;
  const Pose X_EC_;
  const EstimatorOptions options_;

 private:
  std::string who_;
  EstimatorStart start_;
  TrackingStatus tracking_;
  bool has_frame_ = false;
  int64_t last_utime_ = 0;
  Pose previous_X_BE_ = Pose::Identity();  // the encoders at the last processed frame
};

}  // namespace pbvs
