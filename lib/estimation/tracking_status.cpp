#include "estimation/tracking_status.h"

namespace pbvs {

void TrackingStatus::Start(int64_t utime) {
  status_ = EstimatorStatus::kTracking;
  last_update_utime_ = utime;
}

void TrackingStatus::Frame(int64_t utime, bool pose_updated, double lost_timeout) {
  if (pose_updated) {
    Start(utime);
  } else if (1e-6 * static_cast<double>(utime - last_update_utime_) > lost_timeout) {
    status_ = EstimatorStatus::kLost;
  }
}

void TrackingStatus::Reset() {
  status_ = EstimatorStatus::kInitialising;
  last_update_utime_ = 0;
}

void ReportPoseUpdate(const PoseUpdateResult& update, EstimatorFrameReport* report) {
  report->pose_updated = update.updated;
  report->num_features_used = update.num_used;
  report->num_features_gated = update.num_gated;
  report->gate_overridden = update.gate_overridden;
}

}  // namespace pbvs
