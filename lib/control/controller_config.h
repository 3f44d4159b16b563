#pragma once
// Loads config/controller.yaml (pbvs_controller): the arm and camera it drives, the desired
// pose X_EO* = X_E*O, the gain, tolerances, timeouts, limits, the excitation and the
// reachability check. Every key but robot, camera and desired.X_EO is optional (defaults
// of PbvsControllerOptions); SI units except keys ending in _deg.

#include <string>

#include "config/camera_config.h"
#include "config/robot_config.h"
#include "config/target_config.h"
#include "config/yaml_reader.h"
#include "control/pbvs_controller.h"
#include "config/bus_config.h"

namespace pbvs {

struct ControllerConfig {
  BusConfig bus;  // `bus:` (config/bus.yaml), the defaults if not named
  std::string robot_path;   // as resolved relative to the controller file
  std::string camera_path;
  std::string target_path;  // "" if the config names no target (no dot sizes known)
  RobotConfig robot;
  CameraConfig camera;      // only X_EC (and the intrinsics, for the start-up echo) are used
  double command_rate_hz = 50.0;  // Hz, Tick rate: excitation and hold commands, [10, 1000]
  double status_rate_hz = 10.0;   // Hz, PBVS_STATUS at least this often, [10, 1000]
  PbvsControllerOptions controller;
};

// Throws ConfigError naming the file, key, what was expected and what was received.
ControllerConfig LoadControllerConfig(const std::string& path);
ControllerConfig LoadControllerConfig(const YamlReader& reader);

// The values in use, as YAML in the layout LoadControllerConfig reads (for the start-up echo).
std::string ControllerConfigToYaml(const ControllerConfig& config);

}  // namespace pbvs
