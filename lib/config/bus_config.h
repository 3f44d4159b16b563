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
// The echo: "bus:  # FILE" and the fields indented under it.
std::string BusConfigToYaml(const BusConfig& config);

// The bus file's keys, once (config/yaml_fields.h). max_image is the camera's own size
// (ForCamera), echoed and not read.
template <typename Archive>
void Serialize(Archive* a, BusConfig* o) {
  BusGateOptions* g = &o->gate;
  a->VisitSection("time_window", [g](auto* s) {
    s->Visit("max_future_s", &g->window.max_future_s);
    s->Visit("max_age_s", &g->window.max_age_s);
  });
  a->Visit("require_authentication", &g->require_authentication);
  a->Visit("stream_takeover_s", &g->stream_takeover_s);
  a->VisitSection("limits", [g](auto* s) {
    s->Visit("max_joints", &g->limits.max_joints);
    s->Visit("max_features", &g->limits.max_features);
    s->Visit("max_string_bytes", &g->limits.max_string_bytes);
    s->Note("max_image", std::to_string(g->limits.max_image_width) + "x" +
                             std::to_string(g->limits.max_image_height));
  });
  a->Visit("health_period_s", &o->health_period_s);
}

// Narrowed limits: the receiver's own joint count, and its camera's image size (GRAY8).
BusGateOptions ForJoints(BusGateOptions options, int num_joints);
BusGateOptions ForCamera(BusGateOptions options, int width, int height);

}  // namespace pbvs
