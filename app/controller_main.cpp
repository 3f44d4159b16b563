// pbvs_controller: the PBVS controller on the bus (lib/control/pbvs_controller.h holds the
// logic). Subscribes TARGET_POSE, TARGET_MODEL and ROBOT_STATUS; publishes ROBOT_COMMAND
// (on every pose while servoing, at command_rate_hz while exciting or holding) and
// PBVS_STATUS (on every pose and at least at status_rate_hz).

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "control/controller_config.h"
#include "control/pbvs_controller.h"
#include "lcm_bridge/robot_translators.h"
#include "lcm_bridge/servo_translators.h"
#include "lcm_bridge/target_translators.h"
#include "pbvs/robot_command_t.hpp"
#include "pbvs/robot_status_t.hpp"
#include "pbvs/servo_status_t.hpp"
#include "pbvs/target_model_t.hpp"
#include "pbvs/target_pose_t.hpp"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_controller";
constexpr const char* kUsage = R"(usage: pbvs_controller [--config FILE] [--lcm-url URL]

Position-based visual servoing of the arm towards the target (default config
config/controller.yaml). Waits for ROBOT_STATUS and a TRACKING TARGET_POSE, excites the arm
on the paper's periodic motion until TARGET_MODEL has converged, then servos the estimated
X_EO to the desired X_EO* and holds once within tolerance. Holds whenever the pose is stale
or lost. Stops cleanly on SIGINT/SIGTERM.

  subscribes: TARGET_POSE, TARGET_MODEL, ROBOT_STATUS
  publishes:  ROBOT_COMMAND, PBVS_STATUS
  LCM URL:    --lcm-url, else $LCM_DEFAULT_URL, else LCM's default
)";

// Publishes what the controller produced and logs its events; rate-limits repeated
// complaints about rejected messages so a flood of bad input cannot flood the log.
class Bus {
 public:
  Bus(lcm::LCM* lcm, pbvs::PbvsController* controller)
      : lcm_(lcm), controller_(controller) {}

  void Publish(const pbvs::ControllerOutput& out) {
    for (const std::string& event : out.events) std::cerr << kName << ": " << event << "\n";
    if (out.command) {
      pbvs::RobotCommand command = *out.command;
      command.utime = pbvs::NowUtime();
      pbvs::robot_command_t message = pbvs::ToLcm(command);
      lcm_->publish("ROBOT_COMMAND", &message);
    }
    pbvs::ServoStatus status = out.status;
    status.publish_utime = pbvs::NowUtime();
    pbvs::servo_status_t message = pbvs::ToLcm(status);
    lcm_->publish("PBVS_STATUS", &message);
    last_status_utime_ = pbvs::MonotonicUtime();
  }

  void Complain(const std::string& what) {
    const int64_t now = pbvs::MonotonicUtime();
    if (now - last_complaint_utime_ < 1000000) return;
    last_complaint_utime_ = now;
    std::cerr << kName << ": " << what << "\n";
  }

  void OnRobotStatus(const lcm::ReceiveBuffer*, const std::string&,
                     const pbvs::robot_status_t* msg) {
    try {
      controller_->OnRobotStatus(pbvs::FromLcm(*msg, controller_->arm().num_joints()));
    } catch (const std::exception& e) {
      controller_->RejectRobotStatus(std::string("ROBOT_STATUS rejected: ") + e.what());
      Complain(std::string("ignoring ROBOT_STATUS: ") + e.what());
    }
  }

  void OnModel(const lcm::ReceiveBuffer*, const std::string&, const pbvs::target_model_t* msg) {
    try {
      controller_->OnModel(pbvs::FromLcm(*msg));
    } catch (const std::exception& e) {
      Complain(std::string("ignoring TARGET_MODEL: ") + e.what());
    }
  }

  void OnPose(const lcm::ReceiveBuffer*, const std::string&, const pbvs::target_pose_t* msg) {
    pbvs::PoseEstimate pose;
    try {
      pose = pbvs::FromLcm(*msg);
    } catch (const std::exception& e) {
      // A malformed pose (NaN, bad status) must stop the arm, not be skipped silently.
      controller_->RejectPose(std::string("TARGET_POSE rejected: ") + e.what());
      Complain(std::string("holding on a rejected TARGET_POSE: ") + e.what());
      Publish(controller_->Tick(pbvs::NowUtime()));
      return;
    }
    Publish(controller_->OnPose(pose, pbvs::NowUtime()));
  }

  int64_t last_status_utime() const { return last_status_utime_; }

 private:
  lcm::LCM* lcm_;
  pbvs::PbvsController* controller_;
  int64_t last_status_utime_ = 0;    // monotonic
  int64_t last_complaint_utime_ = -1000000000;
};

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{kName, kUsage, {}, {}, "controller.yaml"};
  return pbvs::RunProcess(spec, argc, argv, [](const pbvs::CommandLine& cli,
                                                const std::string& config_path) {
    const pbvs::ControllerConfig config = pbvs::LoadControllerConfig(config_path);
    pbvs::PbvsController controller(config.robot.arm, config.camera.X_EC,
                                    config.robot.home_position, config.controller);
    const std::string url = pbvs::ResolveLcmUrl(cli);
    lcm::LCM lcm(url);
    if (!lcm.good()) throw std::runtime_error("cannot open LCM (url '" + url + "')");

    std::cerr << kName << ": " << config_path << " (LCM url '" << url << "'):\n"
              << pbvs::ControllerConfigToYaml(config) << kName << ": X_EC "
              << config.camera.X_EC.translation().transpose() << " m; "
              << config.controller.X_EO_desired.translation().norm()
              << " m flange to target at the goal\n";
    if (controller.startup_check().reachable) {
      std::cerr << kName << ": " << controller.startup_check().message
                << "; waiting for ROBOT_STATUS and a TRACKING TARGET_POSE\n";
    } else {
      std::cerr << kName << ": REFUSING TO SERVO: " << controller.startup_check().message
                << " (fix desired.X_EO in " << config_path
                << "); staying in WAIT, no commands\n";
    }

    Bus bus(&lcm, &controller);
    lcm.subscribe("ROBOT_STATUS", &Bus::OnRobotStatus, &bus);
    lcm.subscribe("TARGET_MODEL", &Bus::OnModel, &bus);
    lcm.subscribe("TARGET_POSE", &Bus::OnPose, &bus);

    const int64_t tick_utime = static_cast<int64_t>(1e6 / config.command_rate_hz);
    const int64_t status_utime = static_cast<int64_t>(1e6 / config.status_rate_hz);
    int64_t next_tick = pbvs::MonotonicUtime();
    while (!pbvs::ShutdownRequested()) {
      const int64_t wait = next_tick - pbvs::MonotonicUtime();
      if (wait > 0) {
        // Returns early on each message. A negative result is an LCM error, or a signal
        // interrupting the wait (then ShutdownRequested() ends the loop).
        if (lcm.handleTimeout(std::max<int>(1, static_cast<int>(wait / 1000))) < 0 &&
            !pbvs::ShutdownRequested()) {
          throw std::runtime_error("LCM receive failed (url '" + url + "')");
        }
        continue;
      }
      next_tick += tick_utime;
      // Do not try to catch up after a stall: one tick, then the regular rate again.
      if (pbvs::MonotonicUtime() - next_tick > tick_utime) {
        next_tick = pbvs::MonotonicUtime() + tick_utime;
      }
      pbvs::ControllerOutput out = controller.Tick(pbvs::NowUtime());
      const bool status_due = pbvs::MonotonicUtime() - bus.last_status_utime() >= status_utime;
      if (out.command || status_due || !out.events.empty()) bus.Publish(out);
    }
    std::cerr << kName << ": stopped in mode " << pbvs::ToString(controller.mode()) << "\n";
    return 0;
  });
}
