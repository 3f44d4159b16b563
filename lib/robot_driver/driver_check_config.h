#pragma once
// Loads config/driver_check.yaml, what pbvs_driver_check holds a driver to: the robot config
// (joint count, limits, speeds), the bus contract, the expiry and the rule thresholds. Every
// problem is a ConfigError naming the file and key.

#include <string>

#include "config/bus_config.h"
#include "config/yaml_reader.h"
#include "robot_driver/driver_check_plan.h"

namespace pbvs {

struct DriverCheckConfig {
  std::string file;        // the config it was loaded from
  std::string robot_file;  // resolved against file's directory
  BusConfig bus;           // `bus:`, the defaults if not named
  DriverCheckOptions options;
};

DriverCheckConfig LoadDriverCheckConfig(const std::string& path);

}  // namespace pbvs
