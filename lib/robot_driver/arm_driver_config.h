#pragma once
// Loads config/arm_driver.yaml, the settings of pbvs_arm_driver (the driver template for a
// real arm): the arm's link, the robot config, the bus contract and the driver contract's
// expiry, margin and step. Every problem is a ConfigError naming the file and key.

#include <Eigen/Core>
#include <string>

#include "config/bus_config.h"
#include "config/yaml_reader.h"
#include "robot_driver/arm_driver.h"

namespace pbvs {

struct ArmDriverConfig {
  std::string file;
  std::string robot_file;
  BusConfig bus;
  std::string arm;                 // transport spec, e.g. tcp:192.168.0.10:7700
  double status_rate_hz = 100.0;   // Hz, READ polls and ROBOT_STATUS, in [1, 1000]
  double connect_timeout_s = 5.0;  // s the arm's controller may take to accept the link
  ArmDriverOptions options;
};

ArmDriverConfig LoadArmDriverConfig(const std::string& path);

// `max_step`: 'derived' (empty: DriverContractOptions derives it) or a list of num_joints
// distances > 0 (rad). Absent: derived.
Eigen::VectorXd ReadMaxStep(const YamlReader& reader, int num_joints);

std::string DescribeArmDriverConfig(const ArmDriverConfig& config);

}  // namespace pbvs
