#pragma once
// The body of pbvs_robot_sim: the sim's servo loop in real time on LCM (ROBOT_COMMAND in,
// ROBOT_STATUS, SIM_ROBOT_TRUTH and PBVS_HEALTH out). Behaviour is in robot_sim.h and the
// driver kit; this ties it to LCM and the clock. The hooks exist for the deliberately broken
// drivers of the driver-check tests (tests/robot_driver/broken_driver_main.cpp), which must
// differ from the sim in exactly one rule; pbvs_robot_sim passes none.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "bus/bus_endpoint.h"
#include "sim/robot/robot_sim.h"
#include "sim/robot/robot_sim_bus.h"
#include "sim/robot/robot_sim_config.h"
#include "runtime/process.h"

namespace pbvs {

struct RobotSimProcessHooks {
  // Edits the options before the sim is built.
  std::function<void(RobotSimOptions* options)> edit_options;
  // Handles one ROBOT_COMMAND instead of RobotSimBus::OnMessage.
  std::function<void(RobotSimBus& bus, RobotSim& sim, BusEndpoint& endpoint, const void* data,
                     std::size_t size, int64_t now_utime)>
      on_command;
  // Builds the ROBOT_STATUS to publish at read_utime instead of RobotSimBus::Status.
  std::function<BusEvent(RobotSimBus& bus, RobotSim& sim, int64_t read_utime)> status;
};

// Runs until SIGINT / SIGTERM; returns the exit code. name: the process name in logs.
int RunRobotSimProcess(const std::string& name, const CommandLine& cli,
                       const std::string& config_path, const RobotSimProcessHooks& hooks = {});

}  // namespace pbvs
