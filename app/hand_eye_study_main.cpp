// pbvs_hand_eye_study: the error of the hand-eye solution at a pixel noise, over Monte Carlo
// trials of pbvs_calibration_poses' planned chessboard views (lib/calibration/hand_eye_study.h).

#include <iomanip>
#include <iostream>
#include <sstream>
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
pose by solvePnP, the AX = XB solution (each of --solvers on the same samples), then the
refinement on the corners' reprojection. Prints, per solver, the median and 95th percentile
of the position (mm) and angle (deg) errors against the true X_EC, before and after the
refinement, and the refinement's reported 1-sigma std beside the RMS error it made.

options:
  --noise PX       pixel noise std of each corner coordinate (default 0.5)
  --trials N       Monte Carlo trials (default 100)
  --views N        views per trial, spread over the plan (default 15)
  --board SPEC     chessboard:COLSxROWS:SPACING (default chessboard:9x6:0.009)
  --outline SQ     a view counts if the board's outline, SQ squares beyond the inner
                   corners, is in the image (default 0.25, where the camera sim's renders
                   are found; 0 is the study before issue 22: the corners alone)
  --board-yaw DEG  the board turned about the base's z (default 20: the camera sim's; the
                   study before issue 22 had 0)
  --robot FILE     robot config (default config/robot.yaml)
  --camera FILE    camera config: intrinsics and the true X_EC (default config/camera.yaml)
  --tilts LIST     view tilts from the vertical, deg (default 0,15,28: pbvs_calibration_poses')
  --azimuths N     views per non-zero tilt (default 6)
  --rolls LIST     flange rolls added to each view, deg (default 0,-45,45)
  --distance M     camera to the board's centre (default 0.26)
  --centre-rolls   aim every rolled view at the board's centre again
                   (pbvs_calibration_poses --centre-rolls)
  --solvers LIST   AX = XB solvers, comma-separated, or all: visp, tsai, park, horaud,
                   andreff, daniilidis, shah, li (default visp, pbvs_calibrate_hand_eye's)
  --no-refine      AX = XB alone (the calibration before issue 22)
  --seed N         (default 1)
  --help           this text
)";

std::vector<pbvs::HandEyeSolver> ParseSolvers(const std::string& text) {
  if (text == "all") return pbvs::AllHandEyeSolvers();
  std::vector<pbvs::HandEyeSolver> solvers;
  std::stringstream in(text);
  std::string name;
  try {
    while (std::getline(in, name, ',')) solvers.push_back(pbvs::ParseHandEyeSolver(name));
  } catch (const std::invalid_argument& e) {
    throw pbvs::CommandLineError(std::string(e.what()).replace(0, 8, "--solvers"));
  }
  if (solvers.empty()) throw pbvs::CommandLineError("--solvers: expected a solver or all, received none");
  return solvers;
}

// "median / p95" of one error.
std::string Spread(const std::vector<double>& v) {
  if (v.empty()) return "- | -";
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << pbvs::StudyPercentile(v, 0.5) << " | "
      << pbvs::StudyPercentile(v, 0.95);
  return out.str();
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
  if (cli.Has("board")) options.board = pbvs::ParseBoardSpec(cli.Get("board", ""));
  options.board_yaw_deg = cli.GetDouble("board-yaw", options.board_yaw_deg);
  options.outline_squares = cli.GetDouble("outline", options.outline_squares, 0.0);
  if (cli.Has("tilts")) options.plan.tilts_deg = pbvs::ParseNumberList("tilts", cli.Get("tilts", ""));
  if (cli.Has("rolls")) options.plan.rolls_deg = pbvs::ParseNumberList("rolls", cli.Get("rolls", ""));
  options.plan.azimuths = cli.GetInt("azimuths", options.plan.azimuths, 1);
  options.plan.distance = cli.GetDouble("distance", options.plan.distance);
  options.plan.centre_rolled_views = cli.Has("centre-rolls");
  if (cli.Has("solvers")) options.solvers = ParseSolvers(cli.Get("solvers", ""));
  options.refine = !cli.Has("no-refine");
  const pbvs::SerialArm arm(robot.arm);
  std::cerr << kName << ": " << options.trials << " trials at " << options.pixel_noise_px
            << " px ..." << std::endl;
  const pbvs::HandEyeStudyResult r =
      pbvs::RunHandEyeStudy(arm, camera.intrinsics, camera.X_EC, robot.home_position, options);
  std::cout << std::fixed << std::setprecision(3) << kName << ": " << r.views << " views ("
            << r.min_samples << "-" << r.max_samples << " with the whole board in the image), "
            << pbvs::Describe(options.board) << ", " << options.pixel_noise_px << " px noise, "
            << options.trials << " trials, the flange's rotation axes spread "
            << std::setprecision(1) << r.axis_spread_deg << " deg\n"
            << "| solver | solved | AX = XB mm median | p95 | AX = XB deg median | p95 | "
               "refined mm median | p95 | refined deg median | p95 | reported std mm median | "
               "RMS error mm | reported std deg median | RMS error deg |\n"
            << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const pbvs::HandEyeSolverStudy& s : r.solvers) {
    std::cout << std::setprecision(3) << "| " << pbvs::HandEyeSolverName(s.solver) << " | "
              << s.initial.position_mm.size() << " of " << options.trials << " | "
              << Spread(s.initial.position_mm) << " | " << Spread(s.initial.angle_deg) << " | "
              << Spread(s.refined.position_mm) << " | " << Spread(s.refined.angle_deg) << " | ";
    if (s.refined.position_mm.empty()) {
      std::cout << "- | - | - | - |\n";
    } else {
      std::cout << pbvs::StudyPercentile(s.position_std_mm, 0.5) << " | "
                << pbvs::StudyRms(s.refined.position_mm) << " | "
                << pbvs::StudyPercentile(s.angle_std_deg, 0.5) << " | "
                << pbvs::StudyRms(s.refined.angle_deg) << " |\n";
    }
    if (s.failures > 0) {
      std::cout << "  " << pbvs::HandEyeSolverName(s.solver) << ": " << s.failures
                << " trials failed, the first: " << s.first_failure << "\n";
    }
  }
  std::cout << std::flush;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess({kName,
                           kUsage,
                           {"noise", "trials", "views", "board", "board-yaw", "outline", "robot", "camera", "seed", "tilts",
                            "rolls", "azimuths", "distance", "solvers"},
                           {"no-refine", "centre-rolls"}},
                          argc, argv, Run);
}
