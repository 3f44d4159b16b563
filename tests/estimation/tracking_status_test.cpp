#include "estimation/tracking_status.h"

#include <gtest/gtest.h>

namespace pbvs {
namespace {

TEST(TrackingStatusTest, TrackingUntilTheTimeoutPassesWithoutAnUpdate) {
  TrackingStatus tracking;
  EXPECT_EQ(tracking.status(), EstimatorStatus::kInitialising);
  tracking.Start(1'000'000);
  EXPECT_EQ(tracking.status(), EstimatorStatus::kTracking);
  tracking.Frame(1'400'000, false, 0.5);  // 0.4 s without an update
  EXPECT_EQ(tracking.status(), EstimatorStatus::kTracking);
  tracking.Frame(1'500'000, false, 0.5);  // exactly the timeout: not yet
  EXPECT_EQ(tracking.status(), EstimatorStatus::kTracking);
  tracking.Frame(1'500'001, false, 0.5);
  EXPECT_EQ(tracking.status(), EstimatorStatus::kLost);
  tracking.Frame(1'600'000, true, 0.5);  // an update: tracking again, timed from here
  EXPECT_EQ(tracking.status(), EstimatorStatus::kTracking);
  tracking.Frame(2'000'000, false, 0.5);
  EXPECT_EQ(tracking.status(), EstimatorStatus::kTracking);
  tracking.Reset();
  EXPECT_EQ(tracking.status(), EstimatorStatus::kInitialising);
}

TEST(TrackingStatusTest, ReportCopiesThePoseUpdate) {
  PoseUpdateResult update;
  update.updated = true;
  update.num_used = 4;
  update.num_gated = 1;
  update.gate_overridden = true;
  EstimatorFrameReport report;
  ReportPoseUpdate(update, &report);
  EXPECT_TRUE(report.pose_updated);
  EXPECT_EQ(report.num_features_used, 4);
  EXPECT_EQ(report.num_features_gated, 1);
  EXPECT_TRUE(report.gate_overridden);
}

}  // namespace
}  // namespace pbvs
