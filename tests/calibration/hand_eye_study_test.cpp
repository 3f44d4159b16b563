#include "calibration/hand_eye_study.h"

#include <gtest/gtest.h>

#include "calibration/board_pose.h"
#include "config/camera_config.h"
#include "config/robot_config.h"
#include "sim/camera/camera_sim.h"
#include "sim/camera/camera_sim_config.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

// The camera sim's chessboard scene without sensor noise (its 9 x 6 board, 9 mm, turned
// 20 deg), and the board spec that finds it.
struct ChessboardScene {
  ChessboardScene() : config(Config()), sim(config) {}
  static CameraSimConfig Config() {
    CameraSimConfig c = LoadCameraSimConfig(test::SourceConfigDir() + "/camera_sim.yaml");
    c.scene.mode = MarkerMode::kChessboard;
    c.sensor.noise_std = 0.0;
    return c;
  }
  CameraSimConfig config;
  CameraSim sim;
  CalibrationBoard board = ParseBoardSpec("chessboard:9x6:0.009");
};

// The study counts a view only if BoardOutlineInView says findChessboardCorners finds the
// board in it. On the camera sim's renders of pbvs_calibration_poses' views with every roll
// (several of them cut the board at the image's edge): found wherever the outline 0.25
// squares out is in the image, and nowhere it is not at 0.125 (between the two, either).
TEST(HandEyeStudyTest, TheOutlineRuleAgreesWithDetectionOnRenderedViews) {
  ChessboardScene scene;
  const CameraSimConfig& config = scene.config;
  CameraSim& sim = scene.sim;
  const CalibrationBoard& board = scene.board;
  ASSERT_EQ(config.scene.board_cols, board.cols);
  const PinholeCamera camera(config.camera.intrinsics);
  // The board frame of board.Points() on the sim's corners: origin at its first corner, x
  // along its row, y along its column (any extreme corner gives the same outline).
  const Eigen::Matrix3Xd corners = config.scene.X_BO * ChessboardCorners_O(config.scene);
  const Vector3 origin = corners.col(0);
  const Vector3 x = (Vector3(corners.col(board.cols - 1)) - origin).normalized();
  Vector3 y = Vector3(corners.col(board.cols)) - origin;
  y = (y - y.dot(x) * x).normalized();
  Matrix3 R_BO;
  R_BO << x, y, x.cross(y);
  const Pose X_BO = MakePose(R_BO, origin);
  ViewPlanOptions plan;
  plan.tilts_deg = {0, 10, 20, 28};
  plan.rolls_deg = {0, -45, 45, -90, 90};
  const std::vector<PlannedView> views = PlanCalibrationViews(
      sim.arm(), config.camera.X_EC, Vector3(0.35, -0.07, 0.015), config.robot.home_position, plan);
  int found = 0, missed = 0, seq = 0;
  for (const PlannedView& view : views) {
    const Pose X_CO = (sim.arm().ForwardKinematics(view.q) * config.camera.X_EC).inverse() * X_BO;
    const GrayImage image = sim.Capture(view.q, 1000000, ++seq).image;
    const bool detected = DetectBoard(image.pixels, image.width, image.height, board).has_value();
    const std::string which = "tilt " + std::to_string(view.tilt_deg) + " azimuth " +
                              std::to_string(view.azimuth_deg) + " roll " + std::to_string(view.roll_deg);
    if (BoardOutlineInView(camera, board, X_CO, 0.25)) {
      EXPECT_TRUE(detected) << which;
      ++found;
    } else if (!BoardOutlineInView(camera, board, X_CO, 0.125)) {
      EXPECT_FALSE(detected) << which;
      ++missed;
    }
  }
  EXPECT_GE(found, 10);
  EXPECT_GE(missed, 5);
}

// Views rolled by +-90 deg and aimed back at the board (--centre-rolls) are found, and
// OpenCV starts the corners from the same end in all of them: every view puts the board's
// frame at the same place in B.
TEST(HandEyeStudyTest, CentredRolledViewsOfTheSimsBoardAllStartFromTheSameCorner) {
  ChessboardScene scene;
  const CameraSimConfig& config = scene.config;
  CameraSim& sim = scene.sim;
  const CalibrationBoard& board = scene.board;
  ViewPlanOptions plan;
  plan.tilts_deg = {0, 15, 28};
  plan.rolls_deg = {0, -45, 45, -90, 90};
  plan.centre_rolled_views = true;
  const std::vector<PlannedView> views = PlanCalibrationViews(
      sim.arm(), config.camera.X_EC, Vector3(0.35, -0.07, 0.015), config.robot.home_position, plan);
  ASSERT_GE(views.size(), 10u);
  std::optional<Pose> first;
  int seq = 0;
  for (const PlannedView& view : views) {
    const GrayImage image = sim.Capture(view.q, 1000000, ++seq).image;
    const auto points = DetectBoard(image.pixels, image.width, image.height, board);
    ASSERT_TRUE(points.has_value()) << "roll " << view.roll_deg << " tilt " << view.tilt_deg;
    const Pose X_BO = sim.arm().ForwardKinematics(view.q) * config.camera.X_EC *
                      EstimateBoardPose(*points, board, config.camera.intrinsics).value().X_CO;
    if (!first) first = X_BO;
    EXPECT_LT(test::TranslationError(X_BO, *first), 1e-3) << "roll " << view.roll_deg << " tilt " << view.tilt_deg;
    EXPECT_LT(test::RotationError(X_BO, *first), 1.0 * M_PI / 180.0) << "roll " << view.roll_deg;
  }
}

TEST(HandEyeStudyTest, ExactCornersGiveTheExactXecForEverySolver) {
  const RobotConfig robot = LoadRobotConfig(test::SourceConfigDir() + "/robot.yaml");
  const CameraConfig camera = LoadCameraConfig(test::SourceConfigDir() + "/camera.yaml");
  HandEyeStudyOptions options;
  options.pixel_noise_px = 0.0;
  options.trials = 2;
  options.solvers = AllHandEyeSolvers();
  const HandEyeStudyResult r =
      RunHandEyeStudy(SerialArm(robot.arm), camera.intrinsics, camera.X_EC, robot.home_position, options);
  EXPECT_EQ(r.views, 12);
  EXPECT_EQ(r.min_samples, 11);  // one of pbvs_calibration_poses' 12 views cuts the board
  ASSERT_EQ(r.solvers.size(), 8u);
  for (const HandEyeSolverStudy& s : r.solvers) {
    ASSERT_EQ(s.refined.position_mm.size(), 2u) << HandEyeSolverName(s.solver) << ": " << s.first_failure;
    EXPECT_LT(StudyPercentile(s.initial.position_mm, 1.0), 1e-4) << HandEyeSolverName(s.solver);
    EXPECT_LT(StudyPercentile(s.refined.position_mm, 1.0), 1e-6) << HandEyeSolverName(s.solver);
    EXPECT_LT(StudyPercentile(s.refined.angle_deg, 1.0), 1e-6) << HandEyeSolverName(s.solver);
  }
}

TEST(HandEyeStudyTest, PercentilesAndBadOptions) {
  EXPECT_EQ(StudyPercentile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_EQ(StudyPercentile({3.0, 1.0, 2.0}, 1.0), 3.0);
  EXPECT_EQ(StudyPercentile({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(StudyRms({3.0, 4.0}), std::sqrt(12.5));
  HandEyeStudyOptions options;
  options.solvers.clear();
  ExpectThrowWithMessage<std::invalid_argument>([&] { options.Validate(); },
                                                {"HandEyeStudyOptions.solvers: expected at least one"});
  options = {};
  options.outline_squares = -1.0;
  ExpectThrowWithMessage<std::invalid_argument>([&] { options.Validate(); },
                                                {"outline_squares: expected a finite number >= 0"});
}

}  // namespace
}  // namespace pbvs
