#include "calibration/camera_calibration.h"

#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "calibration/calibration_board.h"
#include "calibration/view_planner.h"
#include "sim/camera/camera_sim.h"
#include "sim/camera/camera_sim_config.h"
#include "config/camera_config.h"
#include "config/yaml_reader.h"
#include "test_support/config_test_support.h"
#include "test_support/look_at.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

CameraIntrinsics TrueCamera() {
  CameraIntrinsics k;
  k.px = 812.0;
  k.py = 806.0;
  k.u0 = 331.0;
  k.v0 = 236.0;
  k.width = 640;
  k.height = 480;
  return k;
}

// The board seen exactly by TrueCamera from `count` cameras around it, tilted up to 35 deg
// and spread over the image.
std::vector<BoardView> ExactViews(const CalibrationBoard& board, int count) {
  const PinholeCamera camera(TrueCamera());
  const Eigen::Matrix3Xd points = board.Points();
  const Vector3 centre(0.5 * (board.cols - 1) * board.spacing, 0.5 * (board.rows - 1) * board.spacing, 0.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-0.6, 0.6), shift(-0.04, 0.04), depth(0.25, 0.4);
  std::vector<BoardView> views;
  while (static_cast<int>(views.size()) < count) {
    const double d = depth(rng), a = angle(rng), b = angle(rng);
    const Vector3 eye = centre + d * Vector3(std::sin(a), std::sin(b), std::cos(a) * std::cos(b));
    const Pose X_BC = test::LookAt(eye, centre + Vector3(shift(rng), shift(rng), 0.0));
    BoardView view;
    view.name = "view " + std::to_string(views.size());
    bool inside = true;
    for (int k = 0; k < points.cols(); ++k) {
      const Vector2 uv = camera.Project(X_BC.inverse() * Vector3(points.col(k)));
      inside = inside && camera.IsInImage(uv, 2.0);
      view.points.push_back(uv);
    }
    if (inside) views.push_back(view);
  }
  return views;
}

TEST(CameraCalibrationTest, ExactViewsGiveTheExactIntrinsics) {
  const CalibrationBoard board = ParseBoardSpec("chessboard:9x6:0.02");
  const CameraCalibrationResult result =
      CalibrateCamera(ExactViews(board, 15), 640, 480, board, CameraCalibrationOptions{});
  const CameraIntrinsics truth = TrueCamera();
  EXPECT_NEAR(result.intrinsics.px, truth.px, 1e-3);
  EXPECT_NEAR(result.intrinsics.py, truth.py, 1e-3);
  EXPECT_NEAR(result.intrinsics.u0, truth.u0, 1e-3);
  EXPECT_NEAR(result.intrinsics.v0, truth.v0, 1e-3);
  EXPECT_LT(result.rms_px, 1e-3);
  EXPECT_LT(std::abs(result.distortion_at_corner_px), 1e-2);
  EXPECT_TRUE(result.pass);
  EXPECT_EQ(result.views.size(), 15u);
  EXPECT_GT(result.tilt_spread_deg, 20.0);
  const std::string report = CalibrationReport(result, board);
  EXPECT_NE(report.find("verdict: PASS"), std::string::npos) << report;
}

TEST(CameraCalibrationTest, TooFewOrClusteredViewsAreRefusedWithTheReason) {
  const CalibrationBoard board = ParseBoardSpec("chessboard:9x6:0.02");
  const std::vector<BoardView> views = ExactViews(board, 12);
  ExpectThrowWithMessage<CalibrationRefused>(
      [&] {
        CalibrateCamera(std::vector<BoardView>(views.begin(), views.begin() + 4), 640, 480,
                        board, CameraCalibrationOptions{});
      },
      {"expected at least 10 views", "received 4"});
  // The same view twelve times: every point in the same place, one orientation.
  const std::vector<BoardView> same(12, views[0]);
  CameraCalibrationOptions no_coverage;
  no_coverage.min_coverage = 0.0;
  ExpectThrowWithMessage<CalibrationRefused>(
      [&] { CalibrateCamera(same, 640, 480, board, no_coverage); },
      {"clustered in orientation", "expected at least 20 deg"});
  CameraCalibrationOptions strict;
  strict.min_coverage = 0.99;
  ExpectThrowWithMessage<CalibrationRefused>(
      [&] { CalibrateCamera(same, 640, 480, board, strict); },
      {"clustered in the image", "expected at least 99 %"});
  std::vector<BoardView> short_view = views;
  short_view[3].points.pop_back();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { CalibrateCamera(short_view, 640, 480, board, CameraCalibrationOptions{}); },
      {"expected 54 board points, received 53"});
}

TEST(CameraCalibrationTest, TheXmlIsReadBackByTheCameraConfig) {
  const test::TempDir dir;
  const std::string xml = (dir.path() / "calibrated.xml").string();
  WriteVispCameraXml(TrueCamera(), "wrist", xml);
  const std::string yaml = dir.Write("camera.yaml",
                                     "intrinsics: {visp_xml: calibrated.xml, camera_name: wrist}\n"
                                     "X_EC: {translation: [0, 0, 0.05], rpy: [0, 0, 0]}\n");
  const CameraConfig config = LoadCameraConfig(yaml);
  EXPECT_NEAR(config.intrinsics.px, 812.0, 1e-9);
  EXPECT_NEAR(config.intrinsics.v0, 236.0, 1e-9);
  EXPECT_EQ(config.intrinsics.width, 640);
}

TEST(CalibrationBoardTest, SpecsParseAndBadOnesSayWhy) {
  const CalibrationBoard board = ParseBoardSpec("circles:7x5:0.025");
  EXPECT_EQ(board.kind, CalibrationBoard::Kind::kCircleGrid);
  EXPECT_EQ(board.cols, 7);
  EXPECT_EQ(board.rows, 5);
  EXPECT_DOUBLE_EQ(board.spacing, 0.025);
  EXPECT_EQ(board.Points().cols(), 35);
  EXPECT_DOUBLE_EQ(board.Points()(0, 8), 0.025);  // row 1, column 1
  ExpectThrowWithMessage<std::invalid_argument>([] { ParseBoardSpec("chessboard:9x6"); },
                                                {"expected KIND:COLSxROWS:SPACING", "received 'chessboard:9x6'"});
  ExpectThrowWithMessage<std::invalid_argument>([] { ParseBoardSpec("squares:9x6:0.02"); },
                                                {"received the kind 'squares'"});
  ExpectThrowWithMessage<std::invalid_argument>([] { ParseBoardSpec("chessboard:2x6:0.02"); },
                                                {"at least 3x3"});
}

// The camera sim's chessboard scene (pbvs_camera_sim --mode chessboard), rendered with OSMesa
// from the arm's home pose moved about, detected with OpenCV and calibrated: the intrinsics
// come back as camera_sim.yaml's, which are the truth the renderer projects with.
TEST(CameraCalibrationTest, RecoversTheCameraSimsIntrinsicsFromItsChessboard) {
  CameraSimConfig config = LoadCameraSimConfig(test::SourceConfigDir() + "/camera_sim.yaml");
  config.scene.mode = MarkerMode::kChessboard;
  config.scene.board_cols = 9;
  config.scene.board_rows = 6;
  config.scene.board_square = 0.009;
  CameraSim sim(config);
  const CalibrationBoard board = ParseBoardSpec("chessboard:9x6:0.009");
  // Views planned about the board's centre (tilts 0, 15, 28 deg, 6 azimuths), as
  // pbvs_calibration_poses plans them for the real arm.
  const std::vector<PlannedView> plan =
      PlanCalibrationViews(sim.arm(), config.camera.X_EC, config.scene.X_BO.translation(),
                           config.robot.home_position);
  ASSERT_GE(plan.size(), 12u);
  std::vector<BoardView> views;
  int rendered = 0;
  for (const PlannedView& view : plan) {
    const CameraFrame frame = sim.Capture(view.q, rendered, rendered);
    ++rendered;
    const auto points =
        DetectBoard(frame.image.pixels, frame.image.width, frame.image.height, board);
    if (points) views.push_back({"render " + std::to_string(rendered), *points});
  }
  ASSERT_GE(views.size(), 12u) << "of " << rendered << " renders";
  const CameraCalibrationResult result =
      CalibrateCamera(views, 640, 480, board, CameraCalibrationOptions{});
  const CameraIntrinsics& truth = config.camera.intrinsics;
  RecordProperty("px", std::to_string(result.intrinsics.px));
  RecordProperty("rms_px", std::to_string(result.rms_px));
  EXPECT_NEAR(result.intrinsics.px, truth.px, 0.01 * truth.px);
  EXPECT_NEAR(result.intrinsics.py, truth.py, 0.01 * truth.py);
  EXPECT_NEAR(result.intrinsics.u0, truth.u0, 3.0);
  EXPECT_NEAR(result.intrinsics.v0, truth.v0, 3.0);
  EXPECT_LT(result.rms_px, 0.3);
  EXPECT_TRUE(result.pass) << CalibrationReport(result, board);
}

}  // namespace
}  // namespace pbvs
