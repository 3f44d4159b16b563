#pragma once
// config/bus.yaml: the bus contract of every process (bus/bus_gate.h), loaded once and
// narrowed per process by its robot and camera (ForJoints, ForCamera).

#include <string>

#include "bus/bus_gate.h"
#include "config/yaml_reader.h"

namespace pbvs {

struct BusConfig {
  std::string path;  // the file read, "" for the built-in defaults
  BusGateOptions gate;
  double health_period_s = 1.0;  // s between two PBVS_HEALTH messages, (0, 60]
  void Validate() const;
};

BusConfig LoadBusConfig(const std::string& path);
BusConfig LoadBusConfig(const YamlReader& reader);
// The file a process config names under `bus:`, or the defaults if it names none.
BusConfig BusConfigOf(const YamlReader& process_config);
std::string BusConfigToYaml(const BusConfig& config);

// Narrowed limits: the receiver's own joint count, and its camera's image size (GRAY8).
BusGateOptions ForJoints(BusGateOptions options, int num_joints);
BusGateOptions ForCamera(BusGateOptions options, int width, int height);

}  // namespace pbvs
