#pragma once
// Loads config/robot.yaml: the arm's DH table and limits, its home pose and encoders.

#include <string>

#include "config/yaml_reader.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct RobotConfig {
  SerialArmOptions arm;
  JointVector home_position;       // rad
  double encoder_resolution = 0.0; // rad, 0 = ideal encoders
};

RobotConfig LoadRobotConfig(const std::string& path);
RobotConfig LoadRobotConfig(const YamlReader& reader);

}  // namespace pbvs
