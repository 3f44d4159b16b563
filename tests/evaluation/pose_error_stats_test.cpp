#include "evaluation/pose_error_stats.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace pbvs {
namespace {

TEST(PoseErrorStatsTest, RmsAndMaxOfTrackingPosesInTheWindow) {
  BusLog log;
  ImageHeader image;
  image.utime = 1000000;
  log.images.push_back(image);
  const double errors_m[] = {0.003, 0.004, 0.0, 0.1};
  const PoseEstimateStatus statuses[] = {PoseEstimateStatus::kTracking,
                                         PoseEstimateStatus::kTracking, PoseEstimateStatus::kLost,
                                         PoseEstimateStatus::kTracking};
  const int64_t utimes[] = {3000000, 4000000, 5000000, 1500000};  // the last is too early
  for (int k = 0; k < 4; ++k) {
    SimTruth truth;
    truth.utime = utimes[k];
    log.sim_truth.push_back(truth);
    PoseEstimate pose;
    pose.utime = utimes[k];
    pose.status = statuses[k];
    pose.X_EO = Pose::Identity();
    pose.X_EO.translation() = Vector3(errors_m[k], 0.0, 0.0);
    pose.X_EO.linear() = Eigen::AngleAxisd(0.01 * (k + 1), Vector3::UnitZ()).toRotationMatrix();
    log.target_pose.push_back(pose);
  }
  const PoseErrorStats stats = EvaluatePoseErrors(log, 1.0);
  EXPECT_EQ(stats.tracking, 2);
  EXPECT_EQ(stats.compared, 2);
  EXPECT_EQ(stats.lost, 1);
  EXPECT_NEAR(stats.translation_rms_m, std::sqrt((9e-6 + 16e-6) / 2), 1e-12);
  EXPECT_NEAR(stats.translation_max_m, 0.004, 1e-12);
  EXPECT_NEAR(stats.rotation_rms_rad, std::sqrt((1e-4 + 4e-4) / 2), 1e-9);
  EXPECT_NEAR(stats.rotation_max_rad, 0.02, 1e-9);
}

}  // namespace
}  // namespace pbvs
