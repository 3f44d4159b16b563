#include "evaluation/pose_error_stats.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace pbvs {

PoseErrorStats EvaluatePoseErrors(const BusLog& log, double after_s) {
  PoseErrorStats stats;
  if (log.target_pose.empty()) return stats;
  const int64_t start =
      log.images.empty() ? log.target_pose.front().utime : log.images.front().utime;
  const int64_t from = start + static_cast<int64_t>(std::llround(after_s * 1e6));
  std::unordered_map<int64_t, const SimTruth*> truth_by_utime;
  for (const SimTruth& t : log.sim_truth) truth_by_utime[t.utime] = &t;
  double translation_squares = 0.0, rotation_squares = 0.0;
  for (const PoseEstimate& pose : log.target_pose) {
    if (pose.utime < from) continue;
    if (pose.status == PoseEstimateStatus::kInitialising) ++stats.initialising;
    if (pose.status == PoseEstimateStatus::kLost) ++stats.lost;
    if (pose.status != PoseEstimateStatus::kTracking) continue;
    ++stats.tracking;
    const auto it = truth_by_utime.find(pose.utime);
    if (it == truth_by_utime.end()) continue;
    const Pose& truth = it->second->X_EO;
    const double translation = (pose.X_EO.translation() - truth.translation()).norm();
    const Eigen::AngleAxisd rotation(pose.X_EO.linear().transpose() * truth.linear());
    ++stats.compared;
    translation_squares += translation * translation;
    rotation_squares += rotation.angle() * rotation.angle();
    stats.translation_max_m = std::max(stats.translation_max_m, translation);
    stats.rotation_max_rad = std::max(stats.rotation_max_rad, std::abs(rotation.angle()));
  }
  if (stats.compared > 0) {
    stats.translation_rms_m = std::sqrt(translation_squares / stats.compared);
    stats.rotation_rms_rad = std::sqrt(rotation_squares / stats.compared);
  }
  return stats;
}

}  // namespace pbvs
