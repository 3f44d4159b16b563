// pbvs_calibration_poses: arm poses for calibration views, one joint list per line, for
// pbvs_send_robot_command --joints (docs/hardware.md). All behaviour is in
// lib/calibration/view_planner.h.

#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "calibration/view_planner.h"
#include "config/camera_config.h"
#include "config/robot_config.h"
#include "robot/serial_arm.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_calibration_poses";

constexpr const char* kUsage = R"(usage: pbvs_calibration_poses --look-at X,Y,Z [options]

Plans calibration views: the camera on cones about the point X,Y,Z (m, base frame B) at the
given tilts from the vertical and azimuths around it, looking at it from --distance, each
solved with the arm's look-at inverse kinematics from its home pose. Prints one reachable
pose per line as comma-separated joint angles (rad) for pbvs_send_robot_command --joints;
the tilt and azimuth of each go to stderr. Tilted views determine the focal length
(pbvs_calibrate_camera) and spread the rotation axes a hand-eye calibration needs.

options:
  --look-at X,Y,Z   the point to look at, m in B (required; e.g. the board's centre)
  --distance M      camera to point (default 0.26)
  --tilts A,B,...   tilts from the vertical, deg (default 0,15,28)
  --azimuths N      views per non-zero tilt (default 6)
  --rolls A,B,...   each view again with the last joint turned by these, deg
                    (default 0,-45,45)
  --centre-rolls    aim each rolled view at the point again (the camera is off the roll
                    axis, so a roll alone moves the point off the image's centre): for a
                    hand-eye calibration with a board too large to stay in view otherwise
  --robot FILE      robot config (default: config/robot.yaml)
  --camera FILE     camera config with X_EC (default: config/camera.yaml)
  --help            this text
)";

int Run(const pbvs::CommandLine& cli, const std::string&) {
  if (!cli.Has("look-at")) throw pbvs::CommandLineError("--look-at: required, received none");
  const std::vector<double> point = pbvs::ParseNumberList("look-at", cli.Get("look-at", ""));
  if (point.size() != 3) {
    throw pbvs::CommandLineError("--look-at: expected X,Y,Z, received " +
                                 std::to_string(point.size()) + " numbers");
  }
  pbvs::ViewPlanOptions options;
  options.distance = cli.GetDouble("distance", options.distance);
  if (cli.Has("tilts")) options.tilts_deg = pbvs::ParseNumberList("tilts", cli.Get("tilts", ""));
  options.azimuths = cli.GetInt("azimuths", options.azimuths, 1);
  if (cli.Has("rolls")) options.rolls_deg = pbvs::ParseNumberList("rolls", cli.Get("rolls", ""));
  options.centre_rolled_views = cli.Has("centre-rolls");
  const pbvs::RobotConfig robot = pbvs::LoadRobotConfig(
      cli.Get("robot", pbvs::DefaultConfigPath("robot.yaml")));
  const pbvs::CameraConfig camera = pbvs::LoadCameraConfig(
      cli.Get("camera", pbvs::DefaultConfigPath("camera.yaml")));
  const pbvs::SerialArm arm(robot.arm);
  const std::vector<pbvs::PlannedView> views = pbvs::PlanCalibrationViews(
      arm, camera.X_EC, pbvs::Vector3(point[0], point[1], point[2]), robot.home_position, options);
  std::cerr << kName << ": " << views.size() << " reachable views\n";
  std::cout << std::setprecision(6);
  for (const pbvs::PlannedView& view : views) {
    std::cerr << kName << ": tilt " << view.tilt_deg << " deg, azimuth " << view.azimuth_deg
              << " deg, roll " << view.roll_deg << " deg\n";
    for (int j = 0; j < view.q.size(); ++j) std::cout << (j > 0 ? "," : "") << view.q[j];
    std::cout << "\n";
  }
  return views.empty() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage, {"look-at", "distance", "tilts", "azimuths", "rolls", "robot", "camera"}, {"centre-rolls"}}, argc, argv, Run);
}
