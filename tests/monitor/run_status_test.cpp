#include "monitor/run_status.h"

#include <string>

#include <gtest/gtest.h>

#include "test_support/json_parser.h"

namespace pbvs {
namespace {

constexpr int64_t kStart = 1000000000;  // utime
constexpr int64_t kSecond = 1000000;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

test::JsonValue ParsedJson(const RunStatusSnapshot& s) {
  test::JsonValue value;
  std::string error;
  EXPECT_TRUE(test::JsonParser(StatusJson(s)).Parse(&value, &error)) << error << "\n"
                                                                     << StatusJson(s);
  return value;
}

TEST(RunStatusTest, BeforeAnyMessageItSaysWhatItHasNotHeard) {
  RunStatus status({}, kStart, 60.0);
  const RunStatusSnapshot s = status.Take(kStart + 2500000);
  EXPECT_DOUBLE_EQ(s.elapsed_s, 2.5);
  const std::string line = FormatStatusLine(s);
  EXPECT_TRUE(Contains(line, "t 2.5/60 s")) << line;
  EXPECT_TRUE(Contains(line, "no PBVS_STATUS")) << line;
  EXPECT_TRUE(Contains(line, "no TARGET_POSE")) << line;
  EXPECT_TRUE(Contains(line, "model none yet")) << line;
  const test::JsonValue json = ParsedJson(s);
  EXPECT_TRUE(json["controller"]["mode"].is_null());
  EXPECT_TRUE(json["estimator"]["pose_age_s"].is_null());
  EXPECT_TRUE(json["image_to_command_s"].is_null());
  EXPECT_DOUBLE_EQ(json["duration_s"].number, 60.0);
}

TEST(RunStatusTest, ShowsTheLatestOfEveryChannel) {
  RunStatus status({}, kStart, std::nullopt);
  const int64_t now = kStart + 10 * kSecond;
  ServoStatus servo;
  servo.mode = ServoMode::kExcite;
  servo.reason = ServoReason::kModel;
  servo.message = "model std 0.8 mm > 0.5 mm";
  status.OnServoStatus(servo, now);
  PoseEstimate pose;
  pose.utime = now - 35000;  // exposed 35 ms ago
  pose.status = PoseEstimateStatus::kTracking;
  pose.num_features_used = 5;
  status.OnPose(pose, now);
  ModelEstimate model;
  model.std_O = Eigen::Matrix3Xd::Zero(3, 5);
  model.std_O(1, 3) = 0.0008;
  model.update_count = 42;
  model.skips_low_parallax = 2;
  model.skips_degenerate = 1;
  status.OnModel(model, now);
  RobotCommand command;
  command.utime = now;
  command.source_utime = now - 50000;
  status.OnCommand(command, now);
  command.source_utime = now - 30000;
  status.OnCommand(command, now);

  const RunStatusSnapshot s = status.Take(now);
  EXPECT_EQ(*s.mode, ServoMode::kExcite);
  EXPECT_EQ(*s.estimator, PoseEstimateStatus::kTracking);
  EXPECT_NEAR(*s.pose_age_s, 0.035, 1e-12);
  EXPECT_DOUBLE_EQ(*s.model_std_max_m, 0.0008);
  EXPECT_EQ(s.model_updates, 42);
  EXPECT_EQ(s.model_skips, 3);
  EXPECT_NEAR(*s.latency_s, 0.050, 1e-12);  // the window's largest
  const std::string line = FormatStatusLine(s);
  EXPECT_TRUE(Contains(line, "t 10.0 s | EXCITE")) << line;
  EXPECT_TRUE(Contains(line, "est TRACKING 5 feat, pose age 35 ms")) << line;
  EXPECT_TRUE(Contains(line, "model std 0.80 mm (42 updates, 3 skips)")) << line;
  EXPECT_TRUE(Contains(line, "img->cmd 50 ms")) << line;
  EXPECT_TRUE(Contains(line, "MODEL: model std 0.8 mm > 0.5 mm")) << line;
  const test::JsonValue json = ParsedJson(s);
  EXPECT_EQ(json["controller"]["mode"].text, "EXCITE");
  EXPECT_EQ(json["controller"]["reason"].text, "MODEL");
  EXPECT_DOUBLE_EQ(json["model"]["updates"].number, 42);
  EXPECT_NEAR(json["image_to_command_s"].number, 0.05, 1e-9);

  // A window with no command shows the last one's delay; the pose ages with the clock.
  const RunStatusSnapshot later = status.Take(now + kSecond);
  EXPECT_NEAR(*later.latency_s, 0.030, 1e-12);
  EXPECT_NEAR(*later.pose_age_s, 1.035, 1e-12);
}

TEST(RunStatusTest, SumsWhatEveryProcessRefusedAndNeverReceived) {
  RunStatus status({}, kStart, 60.0);
  const int64_t now = kStart + kSecond;
  ProcessHealth tracker;
  tracker.process = "pbvs_tracker";
  tracker.pid = 10;
  tracker.note = "5/5 features found in the last image; " + MissedImagesNote(3);
  BusInputCounters image;
  image.malformed = 2;
  image.unauthenticated = 1;
  tracker.inputs = {{"CAMERA_IMAGE", image}};
  status.OnHealth(tracker, now);
  ProcessHealth estimator;
  estimator.process = "pbvs_estimator";
  estimator.pid = 11;
  BusInputCounters features;
  features.replayed = 4;
  estimator.inputs = {{"IMAGE_FEATURES", features}};
  status.OnHealth(estimator, now);
  tracker.note = "5/5 features found in the last image; " + MissedImagesNote(4);
  status.OnHealth(tracker, now);  // the latest report replaces the process's earlier one
  ProcessHealth watchdog;
  watchdog.process = "pbvs_watchdog";
  watchdog.pid = 12;
  watchdog.note = "FAULT: estimator stopped producing TARGET_POSE";
  status.OnHealth(watchdog, now);

  const RunStatusSnapshot s = status.Take(now);
  EXPECT_EQ(s.refused, 7);
  EXPECT_EQ(s.missed_images, 4);
  EXPECT_EQ(s.alert, "pbvs_watchdog: FAULT: estimator stopped producing TARGET_POSE");
  const std::string line = FormatStatusLine(s);
  EXPECT_TRUE(Contains(line, "refused 7, images missed 4")) << line;
  EXPECT_TRUE(Contains(line, "FAULT: estimator stopped")) << line;
}

TEST(RunStatusTest, AChannelOnceHeardAndThenSilentIsNamed) {
  RunStatus status({}, kStart, 60.0);
  ServoStatus servo;
  servo.mode = ServoMode::kServo;
  status.OnServoStatus(servo, kStart);
  EXPECT_TRUE(status.Take(kStart + 2 * kSecond).silent.empty());  // at the limit: not yet
  const RunStatusSnapshot s = status.Take(kStart + 2 * kSecond + 1);
  ASSERT_EQ(s.silent.size(), 1u);
  EXPECT_EQ(s.silent[0], "PBVS_STATUS");
  EXPECT_TRUE(Contains(FormatStatusLine(s), "silent: PBVS_STATUS"));
}

TEST(RunStatusTest, MissedImagesAreReadBackFromTheNoteOnly) {
  EXPECT_EQ(MissedImagesFromNote(MissedImagesNote(17)), 17);
  EXPECT_EQ(MissedImagesFromNote("a; " + MissedImagesNote(0) + "; b"), 0);
  EXPECT_EQ(MissedImagesFromNote("no images lost"), 0);
  EXPECT_EQ(MissedImagesFromNote(" images published and never received"), 0);
  EXPECT_EQ(MissedImagesFromNote("99999999999999999999 images published and never received"), 0);
}

TEST(RunStatusTest, OptionsAreChecked) {
  RunStatusOptions options;
  options.silent_after_s = 0.0;
  EXPECT_THROW(RunStatus(options, kStart, 60.0), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
