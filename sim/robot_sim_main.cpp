// pbvs_robot_sim: the simulated arm and its controller on the bus, in real time. Subscribes
// ROBOT_COMMAND, publishes ROBOT_STATUS and SIM_ROBOT_TRUTH; all behaviour is in
// sim/robot/robot_sim.h and the driver kit (lib/robot_driver/), its loop in
// sim/robot/robot_sim_process.h.

#include "sim/robot/robot_sim_process.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_robot_sim";

constexpr const char* kUsage = R"(usage: pbvs_robot_sim [options]

The simulated arm (the robot config's joints) and its controller, in real time: tracks ROBOT_COMMAND joint
setpoints with velocity and acceleration limits and publishes ROBOT_STATUS (encoders) and
SIM_ROBOT_TRUTH (true joint angles). Stops with SIGINT / SIGTERM.

Every ROBOT_COMMAND must be signed with the run's bus key ($PBVS_BUS_KEY_FILE; sim/launch.sh
creates one per run) and come from one controller at a time: without the key the sim refuses
every command and says so on ROBOT_STATUS.last_refusal.

options:
  --config FILE    robot sim config (default: config/robot_sim.yaml)
  --lcm-url URL    LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)
  --help           this text
)";

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{kName, kUsage, {}, {}, "robot_sim.yaml"};
  return pbvs::RunProcess(spec, argc, argv, [](const pbvs::CommandLine& cli, const std::string& config) {
    return pbvs::RunRobotSimProcess(kName, cli, config);
  });
}
