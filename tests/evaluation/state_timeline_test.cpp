#include "evaluation/state_timeline.h"

#include <gtest/gtest.h>

namespace pbvs {
namespace {

constexpr double kStart = 1e9;  // utime of t = 0

ServoStatus At(double t_s, ServoMode mode, ServoReason reason = ServoReason::kNone,
               const std::string& message = "") {
  ServoStatus status;
  status.publish_utime = static_cast<int64_t>(kStart + t_s * 1e6);
  status.utime = status.publish_utime - 30000;
  status.mode = mode;
  status.reason = reason;
  status.message = message;
  return status;
}

TEST(StateTimelineTest, SpansHoldsAndTheFirstConverged) {
  const std::vector<ServoStatus> statuses = {
      At(0.0, ServoMode::kWait, ServoReason::kPose, "no TARGET_POSE yet"),
      At(0.5, ServoMode::kWait, ServoReason::kPose),
      At(1.0, ServoMode::kExcite, ServoReason::kModel, "model std 2 mm"),
      At(4.0, ServoMode::kServo),
      At(5.0, ServoMode::kHold, ServoReason::kNotTracking, "TARGET_POSE LOST"),
      At(5.5, ServoMode::kHold, ServoReason::kNotTracking),
      At(6.5, ServoMode::kServo),
      At(9.0, ServoMode::kConverged),
      At(9.5, ServoMode::kHold, ServoReason::kPose, "stale TARGET_POSE"),
      At(9.75, ServoMode::kConverged),
      At(12.0, ServoMode::kConverged)};
  const StateTimeline timeline = BuildStateTimeline(statuses, {}, kStart);
  ASSERT_EQ(timeline.spans.size(), 8u);
  EXPECT_EQ(timeline.spans[0].mode, "WAIT");
  EXPECT_EQ(timeline.spans[0].reason, "POSE");
  EXPECT_EQ(timeline.spans[0].message, "no TARGET_POSE yet");
  EXPECT_EQ(timeline.spans[0].statuses, 2);
  EXPECT_DOUBLE_EQ(timeline.spans[0].duration_s(), 1.0);  // until EXCITE began
  EXPECT_EQ(timeline.spans[1].mode, "EXCITE");
  EXPECT_DOUBLE_EQ(timeline.spans[1].start_s, 1.0);
  EXPECT_DOUBLE_EQ(timeline.spans[1].end_s, 4.0);
  EXPECT_DOUBLE_EQ(timeline.time_to_converged_s, 9.0);
  ASSERT_EQ(timeline.holds.size(), 2u);
  EXPECT_EQ(timeline.holds[0].reason, "NOT_TRACKING");
  EXPECT_DOUBLE_EQ(timeline.holds[0].duration_s(), 1.5);
  EXPECT_DOUBLE_EQ(timeline.holds[1].duration_s(), 0.25);
  EXPECT_DOUBLE_EQ(timeline.hold_total_s, 1.75);
  EXPECT_DOUBLE_EQ(timeline.spans.back().end_s, 12.0);  // the last span ends at its last status
}

TEST(StateTimelineTest, NoStatusesNoSpansAndNeverConverged) {
  const StateTimeline timeline = BuildStateTimeline({}, {}, kStart);
  EXPECT_TRUE(timeline.spans.empty());
  EXPECT_TRUE(timeline.holds.empty());
  EXPECT_DOUBLE_EQ(timeline.time_to_converged_s, -1.0);
  EXPECT_EQ(timeline.model.updates, 0);
}

TEST(StateTimelineTest, TheModelsActivityIsTheLastModelsCountsAndItsVersions) {
  std::vector<ModelEstimate> models(4);
  models[0].model_version = 1;
  models[1].model_version = 1;
  models[2].model_version = 2;
  models[3].model_version = 3;
  models[3].update_count = 17;
  models[3].skips_feature_missing = 1;
  models[3].skips_low_parallax = 4;
  models[3].skips_degenerate = 2;
  models[3].last_skip_reason = "views 3 mm apart";
  const StateTimeline timeline = BuildStateTimeline({}, models, kStart);
  EXPECT_EQ(timeline.model.updates, 17);
  EXPECT_EQ(timeline.model.skips(), 7);
  EXPECT_EQ(timeline.model.versions, 3);
  EXPECT_EQ(timeline.model.last_skip_reason, "views 3 mm apart");
}

}  // namespace
}  // namespace pbvs
