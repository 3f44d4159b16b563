#pragma once
// What every online estimator reports the same way around its pose update: the TRACKING /
// LOST status (LOST once lost_timeout s have passed without a pose update) and the part of
// the frame report that describes the update.

#include <cstdint>

#include "estimation/core/pose_ekf.h"
#include "estimation/target_estimator.h"

namespace pbvs {

class TrackingStatus {
 public:
  // Initialised (or re-initialised) at `utime`: TRACKING.
  void Start(int64_t utime);
  // A later frame: TRACKING if its pose was updated, LOST once more than lost_timeout s have
  // passed since the last update.
  void Frame(int64_t utime, bool pose_updated, double lost_timeout);
  // Not initialised: INITIALISING.
  void Reset();
  EstimatorStatus status() const { return status_; }

 private:
  EstimatorStatus status_ = EstimatorStatus::kInitialising;
  int64_t last_update_utime_ = 0;
};

// Copies what the pose update did into the frame report.
void ReportPoseUpdate(const PoseUpdateResult& update, EstimatorFrameReport* report);

}  // namespace pbvs
