#pragma once
// Loads config/estimator_node.yaml: the camera, robot, target and estimator files the
// estimator process uses (paths relative to this file) and the node's own options
// (EstimatorNodeOptions). Every node key is optional; the file keys default to the shipped
// camera.yaml, robot.yaml, target.yaml and estimator.yaml beside it.

#include <string>

#include "config/camera_config.h"
#include "config/robot_config.h"
#include "config/target_config.h"
#include "config/yaml_reader.h"
#include "estimation/decoupled_estimator.h"
#include "estimator_node/estimator_node.h"
#include "config/bus_config.h"

namespace pbvs {

struct EstimatorNodeConfig {
  BusConfig bus;  // `bus:` (config/bus.yaml), the defaults if not named
  std::string camera_file, robot_file, target_file, estimator_file;  // as resolved
  CameraConfig camera;
  RobotConfig robot;
  TargetConfig target;
  EstimatorOptions estimator;
  EstimatorNodeOptions node;
};

// Throws ConfigError naming the file, key, what was expected and what was received.
EstimatorNodeConfig LoadEstimatorNodeConfig(const std::string& path);
EstimatorNodeConfig LoadEstimatorNodeConfig(const YamlReader& reader);

// The node options as YAML that LoadEstimatorNodeConfig reads back (without the file keys),
// for the start-up echo.
std::string EstimatorNodeOptionsToYaml(const EstimatorNodeOptions& options);

// The node the config describes.
EstimatorNode MakeEstimatorNode(const EstimatorNodeConfig& config);

}  // namespace pbvs
