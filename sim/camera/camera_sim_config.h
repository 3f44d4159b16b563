#pragma once
// config/camera_sim.yaml: what the simulated wrist camera sees and how it behaves. The
// camera, robot and target files are named relative to it; the world (X_BO, table_height)
// should match the scenario being run (config/scenarios/paper_dekf.yaml for the paper).

#include <string>

#include "sim/camera/offscreen_renderer.h"
#include "sim/camera/scene.h"
#include "sim/camera/sensor_model.h"
#include "config/camera_config.h"
#include "config/robot_config.h"
#include "config/bus_config.h"

namespace pbvs {

struct CameraSimConfig {
  BusConfig bus;  // `bus:` (config/bus.yaml), the defaults if not named
  std::string file;         // the YAML file it came from ("" if built in code)
  std::string camera_file;  // resolved paths of the files it names
  std::string robot_file;
  std::string target_file;
  CameraConfig camera;
  RobotConfig robot;
  // The target, its pose X_BO, the table, the marker mode and the appearance.
  TargetSceneOptions scene;
  OffscreenRendererOptions renderer;  // supersampling (near/far clip keep their defaults)
  SensorOptions sensor;
  double frame_rate = 30.0;      // Hz, in (0, 1000]
  // Exposure time = wall clock at the frame tick minus this (s, >= 0): far enough in the past
  // that the robot truth bracketing it has normally arrived.
  double exposure_delay = 0.02;
  // How long a frame may wait for that truth before it is skipped (s, >= 0, < 1/frame_rate).
  double truth_timeout = 0.02;
  // Widest gap between two truth samples that still brackets an exposure (s, > 0).
  double max_truth_gap = 0.05;
};

// Loads and validates the file (and the camera, robot and target files it names), including
// BuildTargetScene's checks (overlapping plates, plates in the table). Throws ConfigError
// naming the file, key, expected and received value.
CameraSimConfig LoadCameraSimConfig(const std::string& path);
CameraSimConfig LoadCameraSimConfig(const YamlReader& reader);

// Throws ConfigError for out-of-range timing values (for configs built in code).
void ValidateCameraSimTiming(const CameraSimConfig& config);

// The values in use, as YAML, for the start-up echo.
std::string CameraSimConfigToYaml(const CameraSimConfig& config);

}  // namespace pbvs
