// pbvs_excite: publishes ROBOT_COMMAND joint targets that move the camera on the paper's
// periodic excitation ellipse (config/excite.yaml). It waits for ROBOT_STATUS, moves to the
// ellipse start for approach_time, then follows the ellipse until stopped or --duration.

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <lcm/lcm-cpp.hpp>
#include <optional>
#include <thread>

#include <unistd.h>

#include "bus/bus_endpoint.h"
#include "config/bus_config.h"
#include "config/camera_config.h"
#include "config/motion_config.h"
#include "config/robot_config.h"
#include "lcm_bridge/robot_translators.h"
#include "robot/camera_motion.h"
#include "runtime/process.h"
#include "lcm_bridge/channels.h"

namespace {

constexpr const char* kUsage = R"(usage: pbvs_excite [--config FILE] [--lcm-url URL] [--duration S]

Moves the arm's camera on the excitation ellipse of the config (default config/excite.yaml):
waits for ROBOT_STATUS, goes to the ellipse start for approach_time, then publishes
ROBOT_COMMAND at command_rate_hz until SIGINT/SIGTERM or --duration seconds.
)";

struct StatusReceiver {
  pbvs::BusEndpoint* endpoint;
  int num_joints;
  std::optional<pbvs::RobotStatus> status;

  void OnMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const pbvs::Admission<pbvs::robot_status_t> admission =
        endpoint->gate().Admit<pbvs::robot_status_t>(
            channel, buffer->data, static_cast<std::size_t>(buffer->data_size), pbvs::NowUtime());
    try {
      if (!admission) throw std::invalid_argument(admission.reason);
      status = pbvs::FromLcm(*admission.message, num_joints);
    } catch (const std::exception& e) {
      if (refused_++ % 100 == 0) std::cerr << "pbvs_excite: ignoring ROBOT_STATUS: " << e.what() << "\n";
    }
  }
  int64_t refused_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{"pbvs_excite", kUsage, {"duration"}, {}, "excite.yaml"};
  return pbvs::RunProcess(
      spec, argc, argv, [](const pbvs::CommandLine& cli, const std::string& config_path) {
        const pbvs::YamlReader config = pbvs::YamlReader::FromFile(config_path);
        config.RejectUnknownKeys(
            {"bus", "robot", "camera", "command_rate_hz", "approach_time", "motion"});
        const pbvs::RobotConfig robot = pbvs::LoadRobotConfig(config.GetPath("robot"));
        const pbvs::CameraConfig camera = pbvs::LoadCameraConfig(config.GetPath("camera"));
        const double rate = config.GetDouble("command_rate_hz", 100.0);
        const double approach_time = config.GetDouble("approach_time", 3.0);
        if (!(rate > 0.0 && rate <= 1000.0))
          config.Fail("command_rate_hz", "a rate in (0, 1000] Hz", std::to_string(rate));
        if (!(approach_time >= 0.0))
          config.Fail("approach_time", "a time >= 0 s", std::to_string(approach_time));
        const pbvs::EllipseMotion motion = pbvs::LoadEllipseMotion(config.Child("motion"));
        const double duration = cli.Has("duration") ? cli.GetDouble("duration", 0.0, 0.0)
                                                      : std::numeric_limits<double>::infinity();
        const pbvs::SerialArm arm(robot.arm);
        // Fails here, before moving anything, if the ellipse's start is out of reach.
        pbvs::JointVector q =
            pbvs::SolveCameraView(arm, camera.X_EC, motion.ViewAt(0.0), robot.home_position);

        lcm::LCM lcm(pbvs::ResolveLcmUrl(cli));
        if (!lcm.good())
          throw std::runtime_error("cannot open LCM (url '" + pbvs::ResolveLcmUrl(cli) + "')");
        // Its ROBOT_STATUS passes the bus gate and its commands are signed, as the
        // controller's (it is a controller, the driver follows one at a time).
        pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
            {"pbvs_excite", static_cast<int>(getpid()),
             pbvs::ForJoints(pbvs::BusConfigOf(config).gate, arm.num_joints()), 1.0, 0},
            pbvs::NowUtime());
        std::cerr << "pbvs_excite: " << endpoint.Describe() << "\n";
        StatusReceiver receiver{&endpoint, arm.num_joints(), {}};
        lcm.subscribe(pbvs::kRobotStatusChannel, &StatusReceiver::OnMessage, &receiver);
        std::optional<pbvs::RobotStatus>& status = receiver.status;
        std::cerr << "pbvs_excite: " << config_path << ": ellipse centre ["
                  << motion.center_B.transpose() << "] m, radii [" << motion.radii.transpose()
                  << "] m, period " << motion.period << " s, " << rate
                  << " Hz; waiting for ROBOT_STATUS\n";
        while (!status && !pbvs::ShutdownRequested()) lcm.handleTimeout(100);
        const int64_t start = pbvs::MonotonicUtime();
        const int64_t period_us = static_cast<int64_t>(1e6 / rate);
        int64_t next = start;
        while (!pbvs::ShutdownRequested()) {
          const double t = 1e-6 * static_cast<double>(pbvs::MonotonicUtime() - start);
          if (t > duration) break;
          if (t >= approach_time)
            q = pbvs::SolveCameraView(arm, camera.X_EC, motion.ViewAt(t - approach_time), q);
          pbvs::RobotCommand command;
          command.utime = pbvs::NowUtime();
          command.source_utime = status->joints.utime;
          command.position = q;
          command.velocity = pbvs::JointVector::Zero(q.size());
          const pbvs::BusEvent event = endpoint.Encode(pbvs::kRobotCommandChannel, pbvs::ToLcm(command));
          lcm.publish(event.channel, event.data.data(), static_cast<unsigned>(event.data.size()));
          next += period_us;
          while (pbvs::MonotonicUtime() < next && !pbvs::ShutdownRequested()) {
            lcm.handleTimeout(
                std::max<int>(1, static_cast<int>((next - pbvs::MonotonicUtime()) / 1000)));
          }
        }
        std::cerr << "pbvs_excite: stopped\n";
        return 0;
      });
}
