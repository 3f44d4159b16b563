// pbvs_calibrate_hand_eye: the camera's pose on the flange, X_EC, from the bus. It listens
// to ROBOT_STATUS and CAMERA_IMAGE (it never commands the arm), takes a sample each time the
// arm comes to rest with the calibration board in view (lib/calibration/hand_eye_collector.h),
// and once it has --samples of them solves X_EC (lib/calibration/hand_eye.h) and writes it.

#include <unistd.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <lcm/lcm-cpp.hpp>

#include "bus/bus_endpoint.h"
#include "calibration/calibration_board.h"
#include "calibration/hand_eye.h"
#include "calibration/hand_eye_collector.h"
#include "config/bus_config.h"
#include "config/camera_config.h"
#include "config/robot_config.h"
#include "evaluation/bus_log.h"
#include "evaluation/refined_hand_eye.h"
#include "lcm_bridge/image_translators.h"
#include "lcm_bridge/robot_translators.h"
#include "runtime/lcm_url.h"
#include "runtime/process.h"
#include "runtime/rate_limited_log.h"
#include "lcm_bridge/channels.h"

namespace {

constexpr const char* kName = "pbvs_calibrate_hand_eye";

constexpr const char* kUsage = R"(usage: pbvs_calibrate_hand_eye --board SPEC [options]
       pbvs_calibrate_hand_eye --from-target LOG [--camera FILE] [--out FILE] [--emc FILE]

Eye-in-hand calibration of X_EC (the camera in the flange frame). Listens to ROBOT_STATUS
and CAMERA_IMAGE; each time the arm comes to rest (every joint still for 0.5 s) with the
whole calibration board in view, it takes a sample: the flange pose from the joints, the
board's pose in the camera from its image (solvePnP with camera.yaml's intrinsics). It never
commands the arm: move it yourself, or through the views pbvs_calibration_poses plans with
pbvs_send_robot_command, with the controller stopped. The board must not move. With
--samples samples it solves X_EC: AX = XB (ViSP's vpHandEyeCalibration, or --solver), then
the maximum-likelihood refinement on the board points' reprojection in every sample. It
prints X_EC and its std (1 sigma, mm and deg: how good the calibration is), its change from
camera.yaml's, the reprojection RMS, the board's residuals in B and the spread of the
rotation axes, and writes camera.yaml with the new X_EC (--out) and ViSP's eMc file (--emc).

--from-target LOG reads a recorded run instead (lcm-logger's run.lcmlog): the X_EC the
estimator refined from the servo target (the last TARGET_MODEL with hand_eye_state REFINED,
docs/decoupled_ekf.md "Hand-eye refined online"), with its std, for the next run's
camera.yaml. It exits 1, saying what the log holds instead, if no refinement was trusted.

options:
  --from-target LOG  take X_EC from a run's log (see above; no bus, no board)
  --board SPEC     chessboard:COLSxROWS:SPACING or circles:COLSxROWS:SPACING (required)
  --samples N      samples to take (default 12)
  --camera FILE    camera config: intrinsics and the X_EC to compare with (default
                   config/camera.yaml)
  --robot FILE     robot config (default config/robot.yaml)
  --bus FILE       bus config (default config/bus.yaml)
  --out FILE       write the camera config with the new X_EC there (may be --camera's)
  --emc FILE       write ViSP's eMc pose vector there
  --report FILE    write the report there
  --timeout S      give up after S without a new sample (default 60)
  --solver NAME    the AX = XB start: visp (default), tsai, park, horaud, andreff,
                   daniilidis, shah, li (OpenCV's)
  --no-refine      AX = XB alone, without the refinement (not recommended: several times
                   less accurate, docs/hardware.md)
  --lcm-url URL    LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)
  --help           this text
)";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class Listener {
 public:
  Listener(pbvs::HandEyeCollector* collector, pbvs::BusGate* gate, pbvs::RateLimitedLog* log,
           int num_joints)
      : collector_(collector), gate_(gate), log_(log), num_joints_(num_joints) {
    gate_->Watch(pbvs::kRobotStatusChannel);
    gate_->Watch(pbvs::kCameraImageChannel);
  }
  void OnStatus(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const auto admission = gate_->Admit<pbvs::robot_status_t>(
        channel, buffer->data, static_cast<std::size_t>(buffer->data_size), pbvs::NowUtime());
    if (!admission) return Refused(channel, admission.reason);
    try {
      collector_->OnRobotStatus(pbvs::FromLcm(*admission.message, num_joints_));
    } catch (const std::invalid_argument& e) {
      gate_->CountInvalid(channel, e.what());
      Refused(channel, e.what());
    }
  }
  void OnImage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const auto admission = gate_->Admit<pbvs::image_t>(
        channel, buffer->data, static_cast<std::size_t>(buffer->data_size), pbvs::NowUtime());
    if (!admission) return Refused(channel, admission.reason);
    try {
      if (collector_->OnImage(pbvs::FromLcm(*admission.message))) {
        std::cerr << kName << ": " << collector_->status() << std::endl;
        last_sample_us_ = pbvs::MonotonicUtime();
      }
    } catch (const std::invalid_argument& e) {
      gate_->CountInvalid(channel, e.what());
      Refused(channel, e.what());
    }
  }
  int64_t last_sample_us() const { return last_sample_us_; }

 private:
  void Refused(const std::string& channel, const std::string& why) {
    log_->Log(channel, "refused a " + channel + " message: " + why, pbvs::MonotonicUtime());
  }
  pbvs::HandEyeCollector* collector_;
  pbvs::BusGate* gate_;
  pbvs::RateLimitedLog* log_;
  int num_joints_;
  int64_t last_sample_us_ = pbvs::MonotonicUtime();
};

void WriteOutputs(const pbvs::CommandLine& cli, const std::string& camera_file,
                  const pbvs::Pose& X_EC, const std::string& note) {
  if (cli.Has("out")) {
    const std::string updated = pbvs::ReplaceCameraYamlXec(ReadFile(camera_file), X_EC, note);
    const std::string out = cli.Get("out", "");
    std::ofstream file(out);
    if (!(file << updated)) throw std::runtime_error("cannot write '" + out + "'");
    std::cerr << kName << ": wrote " << out << std::endl;
  }
  if (cli.Has("emc")) pbvs::WriteVispEmc(X_EC, cli.Get("emc", ""));
}

// --from-target: the estimator's refinement, read back from a recorded run.
int FromTarget(const pbvs::CommandLine& cli) {
  if (cli.Has("board")) {
    throw pbvs::CommandLineError("--from-target: expected no --board (the log is the source), "
                                 "received --board " + cli.Get("board", ""));
  }
  const std::string log_file = cli.Get("from-target", "");
  const std::string camera_file = cli.Get("camera", pbvs::DefaultConfigPath("camera.yaml"));
  const pbvs::CameraConfig camera = pbvs::LoadCameraConfig(camera_file);
  const pbvs::BusLog log = pbvs::ReadBusLog(log_file);
  std::string why_not;
  const std::optional<pbvs::RefinedHandEye> refined = pbvs::LatestRefinedHandEye(log, &why_not);
  if (!refined) {
    std::cerr << kName << ": " << log_file << ": no refined X_EC: " << why_not << std::endl;
    return 1;
  }
  const pbvs::Pose& X_EC = refined->model.X_EC;
  std::cout << pbvs::DescribeRefinedHandEye(*refined) << "\n"
            << "change from " << camera_file << "'s X_EC: " << std::fixed << std::setprecision(3)
            << 1e3 * (X_EC.translation() - camera.X_EC.translation()).norm() << " mm, "
            << Eigen::AngleAxisd(camera.X_EC.linear().transpose() * X_EC.linear()).angle() * 180.0 /
                   M_PI
            << " deg\n";
  std::ostringstream note;
  note << "refined from the servo target by the estimator (" << log_file << "), std "
       << std::setprecision(3) << 1e3 * refined->model.std_p_EC.norm() << " mm / "
       << refined->model.std_theta_EC.norm() * 180.0 / M_PI << " deg";
  WriteOutputs(cli, camera_file, X_EC, note.str());
  return 0;
}

int Run(const pbvs::CommandLine& cli, const std::string&) {
  if (cli.Has("from-target")) return FromTarget(cli);
  if (!cli.Has("board")) throw pbvs::CommandLineError("--board: required, received none");
  pbvs::CalibrationBoard board;
  try {
    board = pbvs::ParseBoardSpec(cli.Get("board", ""));
  } catch (const std::invalid_argument& e) {
    throw pbvs::CommandLineError(e.what());
  }
  pbvs::HandEyeOptions solve;
  try {
    solve.solver = pbvs::ParseHandEyeSolver(cli.Get("solver", "visp"));
  } catch (const std::invalid_argument& e) {
    throw pbvs::CommandLineError(e.what());
  }
  solve.refine = !cli.Has("no-refine");
  const int wanted = cli.GetInt("samples", 12, 3);
  const double timeout_s = cli.GetDouble("timeout", 60.0);
  const std::string camera_file = cli.Get("camera", pbvs::DefaultConfigPath("camera.yaml"));
  const pbvs::CameraConfig camera = pbvs::LoadCameraConfig(camera_file);
  const pbvs::RobotConfig robot =
      pbvs::LoadRobotConfig(cli.Get("robot", pbvs::DefaultConfigPath("robot.yaml")));
  const pbvs::BusConfig bus = pbvs::LoadBusConfig(cli.Get("bus", pbvs::DefaultConfigPath("bus.yaml")));
  const pbvs::SerialArm arm(robot.arm);
  pbvs::HandEyeCollector collector(arm, pbvs::PinholeCamera(camera.intrinsics), board, {});

  const std::string lcm_url = pbvs::WithReceiveBufferSize(pbvs::ResolveLcmUrl(cli));
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + lcm_url + "'");
  pbvs::BusGateOptions gate = pbvs::ForJoints(bus.gate, arm.num_joints());
  gate = pbvs::ForCamera(gate, camera.intrinsics.width, camera.intrinsics.height);
  pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
      {kName, static_cast<int>(getpid()), gate, bus.health_period_s, 0}, pbvs::NowUtime());
  pbvs::RateLimitedLog log(&std::cerr, std::string(kName) + ": ");
  Listener listener(&collector, &endpoint.gate(), &log, arm.num_joints());
  lcm.subscribe(pbvs::kRobotStatusChannel, &Listener::OnStatus, &listener);
  lcm.subscribe(pbvs::kCameraImageChannel, &Listener::OnImage, &listener);
  std::cerr << kName << ": " << pbvs::Describe(board) << ", " << wanted << " samples; camera "
            << camera_file << "; LCM " << lcm_url << ": ROBOT_STATUS + CAMERA_IMAGE -> "
            << "PBVS_HEALTH (never commands the arm)\n"
            << kName << ": " << endpoint.Describe() << std::endl;

  while (!pbvs::ShutdownRequested() && static_cast<int>(collector.samples().size()) < wanted) {
    if (lcm.handleTimeout(100) < 0 && !pbvs::ShutdownRequested()) {
      throw std::runtime_error("LCM receive failed");
    }
    const int64_t now_us = pbvs::MonotonicUtime();
    log.Log("status", collector.status(), now_us);
    if (auto health = endpoint.HealthIfDue(collector.status(), pbvs::NowUtime())) {
      lcm.publish(health->channel, health->data.data(), static_cast<unsigned>(health->data.size()));
    }
    if (now_us - listener.last_sample_us() > std::llround(1e6 * timeout_s)) {
      throw std::runtime_error("no new sample for " + std::to_string(timeout_s) +
                               " s (--timeout), " + std::to_string(collector.samples().size()) +
                               " of " + std::to_string(wanted) + " taken; last: " + collector.status());
    }
  }
  const std::vector<pbvs::HandEyeSample>& samples = collector.samples();
  std::cerr << kName << ": " << samples.size() << " samples; solving" << std::endl;
  const pbvs::HandEyeResult result =
      pbvs::CalibrateHandEye(samples, board, camera.intrinsics, solve);
  std::ostringstream report;
  report << pbvs::HandEyeReport(result, samples) << std::fixed << std::setprecision(3)
         << "change from " << camera_file << "'s X_EC: "
         << 1e3 * (result.X_EC.translation() - camera.X_EC.translation()).norm() << " mm, "
         << Eigen::AngleAxisd(camera.X_EC.linear().transpose() * result.X_EC.linear()).angle() * 180.0 / M_PI
         << " deg\n";
  std::cout << report.str();
  if (cli.Has("report")) std::ofstream(cli.Get("report", "")) << report.str();
  std::ostringstream note;
  note << "pbvs_calibrate_hand_eye, " << samples.size() << " samples";
  if (result.refinement) {
    note << std::setprecision(2) << ", std " << 1e3 * result.refinement->position_std_norm
         << " mm / " << result.refinement->angle_std_norm * 180.0 / M_PI << " deg";
  }
  WriteOutputs(cli, camera_file, result.X_EC, note.str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage,
       {"board", "samples", "camera", "robot", "bus", "out", "emc", "report", "timeout", "solver",
        "from-target"},
       {"no-refine"}}, argc, argv, Run);
}
