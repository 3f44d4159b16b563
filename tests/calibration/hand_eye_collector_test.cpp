#include "calibration/hand_eye_collector.h"

#include <gtest/gtest.h>

#include "sim/camera/camera_sim.h"
#include "sim/camera/camera_sim_config.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

RobotStatus StatusAt(int64_t utime, const JointVector& q) {
  RobotStatus status;
  status.joints.utime = utime;
  status.joints.position = q;
  status.joints.velocity = JointVector::Zero(q.size());
  return status;
}

// The camera sim's chessboard from the home pose: the collector waits for ROBOT_STATUS, then
// for 0.5 s of rest, takes one sample at rest with the board's pose, and waits for the arm
// to move before another.
TEST(HandEyeCollectorTest, TakesOneSampleAtEachRestAndSaysWhatItWaitsFor) {
  CameraSimConfig config = LoadCameraSimConfig(test::SourceConfigDir() + "/camera_sim.yaml");
  config.scene.mode = MarkerMode::kChessboard;
  config.sensor.noise_std = 0.0;
  CameraSim sim(config);
  HandEyeCollector collector(sim.arm(), PinholeCamera(config.camera.intrinsics),
                             ParseBoardSpec("chessboard:9x6:0.009"), HandEyeCollectorOptions{});
  const JointVector home = config.robot.home_position;
  GrayImage image = sim.Capture(home, 1000000, 1).image;
  EXPECT_FALSE(collector.OnImage(image));
  EXPECT_EQ(collector.status(), "waiting for ROBOT_STATUS");
  // 0.3 s of rest only.
  for (int64_t t = 700000; t <= 1010000; t += 10000) collector.OnRobotStatus(StatusAt(t, home));
  EXPECT_FALSE(collector.OnImage(image));
  EXPECT_NE(collector.status().find("waiting for the arm to rest"), std::string::npos);
  // 0.6 s of rest before the exposure, and a status after it.
  image = sim.Capture(home, 1400000, 2).image;
  for (int64_t t = 1020000; t <= 1410000; t += 10000) collector.OnRobotStatus(StatusAt(t, home));
  ASSERT_TRUE(collector.OnImage(image)) << collector.status();
  ASSERT_EQ(collector.samples().size(), 1u);
  // The board's pose: the detected board frame has its origin on the inner corner OpenCV
  // starts from, one of the four extreme ones (a symmetric chessboard does not say which):
  // X_BE X_EC X_CO must put it on one of the four the sim has.
  const HandEyeSample& sample = collector.samples()[0];
  EXPECT_EQ(sample.points.size(), 54u);  // kept for the refinement
  const Pose X_BO = sample.X_BE * config.camera.X_EC * sample.X_CO;
  EXPECT_LT(collector.pnp_rms_px()[0], 0.2);
  const Eigen::Matrix3Xd corners = ChessboardCorners_O(config.scene);
  const int cols = config.scene.board_cols, last = static_cast<int>(corners.cols()) - 1;
  double nearest = 1e9;
  for (const int k : {0, cols - 1, last - (cols - 1), last}) {
    nearest = std::min(nearest, (X_BO.translation() - config.scene.X_BO * Vector3(corners.col(k))).norm());
  }
  EXPECT_LT(nearest, 1e-3);
  EXPECT_NEAR(std::abs(X_BO.linear().col(2).dot(config.scene.X_BO.linear().col(2))), 1.0, 1e-3);
  // At the same rest: no second sample.
  image = sim.Capture(home, 1450000, 3).image;
  collector.OnRobotStatus(StatusAt(1460000, home));
  EXPECT_FALSE(collector.OnImage(image));
  EXPECT_NE(collector.status().find("waiting for the arm to move"), std::string::npos);
}

TEST(HandEyeCollectorTest, InvalidOptionsThrow) {
  HandEyeCollectorOptions options;
  options.rest_time_s = 0.0;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
