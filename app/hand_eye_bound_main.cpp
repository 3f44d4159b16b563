// pbvs_hand_eye_bound: the hand-eye observability study as a table (docs/decoupled_ekf.md,
// "Hand-eye observability"; lib/analysis/hand_eye_observability.h): for each duration, the
// rank of the information on [model, target pose, X_EC] and the Cramér-Rao bound on X_EC under
// a cone, a swing, the rich excitation, and the cone with one known length.

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/hand_eye_observability.h"
#include "config/camera_config.h"
#include "config/command_line.h"
#include "config/target_config.h"
#include "runtime/process.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_hand_eye_bound [options]

Which camera motions about the static servo target observe the camera's pose on the flange
X_EC as well as the model and the target pose, and how well: the rank of the Fisher
information of the 21 unknowns (5 points) and, when full, the Cramer-Rao bound (std) on
X_EC's translation (mm, along x_C, y_C, z_C) and rotation (deg, about them). Cases:
(a) a cone about the line of sight at constant distance, aimed at the target; (b) a swing
about one axis; (c) the cone with a depth change, an aim-point wobble and a roll; (d) the cone
with the length between the origin and axis features known. The unobserved directions of
each rank-deficient case follow the table.

options:
  --pixel-std PX      pixel noise std (default 0.5)
  --frames LIST       durations in frames (default 78,300)
  --camera FILE       intrinsics and X_EC (default config/camera.yaml)
  --target FILE       the target's points (default config/target.yaml)
The excitation (lib/analysis/hand_eye_observability.h; defaults in brackets):
  --rate HZ           frame rate [30]
  --distance M        camera to aim point [0.25]
  --cone DEG,S        cone half-angle and period [18,4]
  --depth M,S         depth change amplitude and period [0.04,1.5]
  --aim M,S           aim-point wobble radius and period [0.02,2.5]
  --roll DEG,S        roll amplitude and period [20,2]
  --help              this text
)";

// "A,P" -> amplitude (times `unit`) and period.
void ReadWave(const pbvs::CommandLine& cli, const std::string& flag, double unit,
              double* amplitude, double* period) {
  if (!cli.Has(flag)) return;
  const std::vector<double> values = pbvs::ParseNumberList(flag, cli.Get(flag, ""));
  if (values.size() != 2) {
    throw pbvs::CommandLineError("--" + flag + ": expected AMPLITUDE,PERIOD, received '" +
                                 cli.Get(flag, "") + "'");
  }
  *amplitude = values[0] * unit;
  *period = values[1];
}

int Run(const pbvs::CommandLine& cli) {
  const pbvs::CameraConfig camera =
      pbvs::LoadCameraConfig(cli.Get("camera", pbvs::DefaultConfigPath("camera.yaml")));
  const pbvs::TargetConfig target =
      pbvs::LoadTargetConfig(cli.Get("target", pbvs::DefaultConfigPath("target.yaml")));
  pbvs::HandEyeObservabilityOptions options;
  options.pixel_std = cli.GetDouble("pixel-std", options.pixel_std);
  if (cli.Has("frames")) {
    options.frames.clear();
    for (const double frames : pbvs::ParseNumberList("frames", cli.Get("frames", ""))) {
      if (!(frames >= 1.0) || frames != static_cast<int>(frames)) {
        throw pbvs::CommandLineError("--frames: expected whole counts >= 1, received '" +
                                     cli.Get("frames", "") + "'");
      }
      options.frames.push_back(static_cast<int>(frames));
    }
  }
  pbvs::HandEyeExcitationOptions& excitation = options.excitation;
  excitation.rate_hz = cli.GetDouble("rate", excitation.rate_hz);
  excitation.distance = cli.GetDouble("distance", excitation.distance);
  constexpr double kDeg = M_PI / 180.0;
  ReadWave(cli, "cone", kDeg, &excitation.cone_half_angle, &excitation.cone_period);
  ReadWave(cli, "depth", 1.0, &excitation.depth_amplitude, &excitation.depth_period);
  ReadWave(cli, "aim", 1.0, &excitation.aim_amplitude, &excitation.aim_period);
  ReadWave(cli, "roll", kDeg, &excitation.roll_amplitude, &excitation.roll_period);
  try {
    excitation.Validate();
  } catch (const std::invalid_argument& e) {
    throw pbvs::CommandLineError(e.what());
  }
  if (!(options.pixel_std > 0.0)) {
    throw pbvs::CommandLineError("--pixel-std: expected a number > 0, received " +
                                 cli.Get("pixel-std", ""));
  }
  const std::vector<pbvs::HandEyeObservabilityRow> rows = pbvs::RunHandEyeObservabilityStudy(
      pbvs::PinholeCamera(camera.intrinsics), target.layout(), target.points_O, camera.X_EC,
      options);
  std::cout << "pbvs_hand_eye_bound: " << options.pixel_std << " px, "
            << options.excitation.rate_hz << " Hz\n\n"
            << pbvs::FormatHandEyeObservability(rows);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ToolSpec spec{"pbvs_hand_eye_bound",
                            kUsage,
                            {"pixel-std", "frames", "camera", "target", "rate", "distance", "cone",
                             "depth", "aim", "roll"},
                            {},
                            0,
                            0,
                            "no arguments"};
  return pbvs::RunTool(spec, argc, argv, Run);
}
