#include "config/bus_config.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "config/yaml_format.h"

namespace pbvs {

void BusConfig::Validate() const {
  gate.Validate();
  if (!(health_period_s > 0.0 && health_period_s <= 60.0)) {
    throw std::invalid_argument("health_period_s: expected (0, 60] s, received " +
                                FormatYamlNumber(health_period_s));
  }
}

BusConfig LoadBusConfig(const std::string& path) {
  BusConfig config = LoadBusConfig(YamlReader::FromFile(path));
  config.path = path;
  return config;
}

BusConfig LoadBusConfig(const YamlReader& reader) {
  reader.RejectUnknownKeys({"time_window", "require_authentication", "stream_takeover_s",
                            "limits", "health_period_s"});
  BusConfig config;
  BusGateOptions& g = config.gate;
  if (reader.Has("time_window")) {
    const YamlReader window = reader.Child("time_window");
    window.RejectUnknownKeys({"max_future_s", "max_age_s"});
    g.window.max_future_s = window.GetDouble("max_future_s", g.window.max_future_s);
    g.window.max_age_s = window.GetDouble("max_age_s", g.window.max_age_s);
    window.Check("max_future_s", "a valid time window", [&] { g.window.Validate(); });
  }
  g.require_authentication = reader.GetBool("require_authentication", g.require_authentication);
  g.stream_takeover_s = reader.GetDouble("stream_takeover_s", g.stream_takeover_s);
  if (reader.Has("limits")) {
    const YamlReader limits = reader.Child("limits");
    limits.RejectUnknownKeys({"max_joints", "max_features", "max_string_bytes"});
    g.limits.max_joints = limits.GetInt("max_joints", g.limits.max_joints);
    g.limits.max_features = limits.GetInt("max_features", g.limits.max_features);
    g.limits.max_string_bytes = limits.GetInt("max_string_bytes", g.limits.max_string_bytes);
    limits.Check("max_joints", "positive limits", [&] { g.limits.Validate(); });
  }
  config.health_period_s = reader.GetDouble("health_period_s", config.health_period_s);
  reader.Check("stream_takeover_s", "a valid bus config", [&] { config.Validate(); });
  return config;
}

BusConfig BusConfigOf(const YamlReader& process_config) {
  if (!process_config.Has("bus")) return BusConfig();
  return LoadBusConfig(process_config.GetPath("bus"));
}

std::string BusConfigToYaml(const BusConfig& config) {
  const BusGateOptions& g = config.gate;
  std::ostringstream out;
  out << "bus:  # " << (config.path.empty() ? std::string("built-in defaults") : config.path)
      << "\n"
      << "  time_window: {max_future_s: " << FormatYamlNumber(g.window.max_future_s)
      << ", max_age_s: " << FormatYamlNumber(g.window.max_age_s) << "}\n"
      << "  require_authentication: " << (g.require_authentication ? "true" : "false") << "\n"
      << "  stream_takeover_s: " << FormatYamlNumber(g.stream_takeover_s) << "\n"
      << "  limits: {max_joints: " << g.limits.max_joints
      << ", max_features: " << g.limits.max_features
      << ", max_string_bytes: " << g.limits.max_string_bytes
      << ", max_image: " << g.limits.max_image_width << "x" << g.limits.max_image_height << "}\n"
      << "  health_period_s: " << FormatYamlNumber(config.health_period_s) << "\n";
  return out.str();
}

BusGateOptions ForJoints(BusGateOptions options, int num_joints) {
  options.limits.max_joints = std::max(1, std::min(options.limits.max_joints, num_joints));
  return options;
}

BusGateOptions ForCamera(BusGateOptions options, int width, int height) {
  options.limits.max_image_width = std::max(1, width);
  options.limits.max_image_height = std::max(1, height);
  options.limits.max_image_bytes = std::max(1, width) * std::max(1, height);  // GRAY8
  return options;
}

}  // namespace pbvs
