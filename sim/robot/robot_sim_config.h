#pragma once
// Loads config/robot_sim.yaml, the robot sim's own settings, and the robot config it names
// (config/robot.yaml: DH table, limits, max_velocity, home, encoder_resolution). Every
// problem is a ConfigError naming the file and key ("file: key 'k': expected X, received Y").

#include <string>

#include "config/yaml_reader.h"
#include "sim/robot/robot_sim.h"
#include "config/bus_config.h"

namespace pbvs {

struct RobotSimConfig {
  BusConfig bus;  // `bus:` (config/bus.yaml), the defaults if not named
  std::string file;           // the sim config it was loaded from
  std::string robot_file;     // the robot config, resolved against file's directory
  bool start_at_home = true;  // false: options.start_position came from the file
  RobotSimOptions options;
  double status_rate_hz = 100.0;  // ROBOT_STATUS, in [1, 1000] Hz and <= servo_rate_hz
  double truth_rate_hz = 100.0;   // SIM_ROBOT_TRUTH, same range; defaults to status_rate_hz
};

RobotSimConfig LoadRobotSimConfig(const std::string& path);
RobotSimConfig LoadRobotSimConfig(const YamlReader& reader);

// One line with everything loaded, for the process's start-up echo.
std::string DescribeRobotSimConfig(const RobotSimConfig& config);

}  // namespace pbvs
