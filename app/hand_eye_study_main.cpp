// pbvs_hand_eye_study: the error of the hand-eye solution at a pixel noise, over Monte Carlo
// trials of pbvs_calibration_poses' planned chessboard views (lib/calibration/hand_eye_study.h).

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "calibration/hand_eye_study.h"
#include "config/camera_config.h"
#include "config/robot_config.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_hand_eye_study";
constexpr const char* kUsage = R"(usage: pbvs_hand_eye_study [options]

The error of X_EC from pbvs_calibrate_hand_eye's solver over Monte Carlo trials: the arm at
up to --views planned views of a chessboard, corners with Gaussian pixel noise, the board's
pose by solvePnP, vpHandEyeCalibration. Prints the median, 95th percentile and largest
position (mm) and angle (deg) errors.

options:
  --noise PX       pixel noise std of each corner coordinate (default 0.5)
  --trials N       Monte Carlo trials (default 100)
  --views N        views per trial, spread over the plan (default 15)
  --board SPEC     chessboard:COLSxROWS:SPACING (default chessboard:9x6:0.009)
  --robot FILE     robot config (default config/robot.yaml)
  --camera FILE    camera config: intrinsics and the true X_EC (default config/camera.yaml)
  --tilts LIST     view tilts from the vertical, deg (default 0,15,28: pbvs_calibration_poses')
  --rolls LIST     flange rolls added to each view, deg (default 0,-45,45)
  --seed N         (default 1)
  --help           this text
)";

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

int Run(const pbvs::CommandLine& cli, const std::string&) {
  const pbvs::RobotConfig robot =
      pbvs::LoadRobotConfig(cli.Get("robot", pbvs::DefaultConfigPath("robot.yaml")));
  const pbvs::CameraConfig camera =
      pbvs::LoadCameraConfig(cli.Get("camera", pbvs::DefaultConfigPath("camera.yaml")));
  pbvs::HandEyeStudyOptions options;
  options.pixel_noise_px = cli.GetDouble("noise", options.pixel_noise_px);
  options.trials = cli.GetInt("trials", options.trials, 1);
  options.max_views = cli.GetInt("views", options.max_views, 3);
  options.seed = static_cast<uint64_t>(cli.GetInt("seed", 1, 0));
  options.board = pbvs::ParseBoardSpec(cli.Get("board", "chessboard:9x6:0.009"));
  if (cli.Has("tilts")) options.plan.tilts_deg = pbvs::ParseNumberList("tilts", cli.Get("tilts", ""));
  if (cli.Has("rolls")) options.plan.rolls_deg = pbvs::ParseNumberList("rolls", cli.Get("rolls", ""));
  const pbvs::SerialArm arm(robot.arm);
  std::cerr << kName << ": " << options.trials << " trials at " << options.pixel_noise_px
            << " px ..." << std::endl;
  const pbvs::HandEyeStudyResult r =
      pbvs::RunHandEyeStudy(arm, camera.intrinsics, camera.X_EC, robot.home_position, options);
  std::cout << std::fixed << std::setprecision(3) << kName << ": " << r.views << " views, "
            << options.pixel_noise_px << " px noise, " << r.position_error_mm.size() << " of "
            << options.trials << " trials solved (" << r.failures << " refused)\n"
            << "  position error mm: median " << Percentile(r.position_error_mm, 0.5) << ", p95 "
            << Percentile(r.position_error_mm, 0.95) << ", max " << Percentile(r.position_error_mm, 1.0)
            << "\n  angle error deg:   median " << Percentile(r.angle_error_deg, 0.5) << ", p95 "
            << Percentile(r.angle_error_deg, 0.95) << ", max " << Percentile(r.angle_error_deg, 1.0)
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage, {"noise", "trials", "views", "board", "robot", "camera", "seed", "tilts", "rolls"}, {}}, argc, argv, Run);
}
