#include "config/bus_config.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "config/yaml_fields.h"
#include "config/yaml_format.h"

namespace pbvs {
namespace {

// Validates the defaults with only `field` taken from `loaded`: that key's own check, so an
// error names the key holding the bad value (the options' Validate() checks every field).
template <typename Options, typename T>
void CheckKey(const YamlReader& reader, const std::string& key, const std::string& expected,
              T Options::*field, const Options& loaded) {
  Options options;
  options.*field = loaded.*field;
  reader.Check(key, expected, [&] { options.Validate(); });
}

}  // namespace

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
  BusConfig config;
  ReadYamlFields(reader, &config);
  // Each key's own range, so an error names the key that holds the bad value.
  BusGateOptions& g = config.gate;
  if (reader.Has("time_window")) {
    const YamlReader window = reader.Child("time_window");
    CheckKey(window, "max_future_s", "a valid time window", &StampWindow::max_future_s, g.window);
    CheckKey(window, "max_age_s", "a valid time window", &StampWindow::max_age_s, g.window);
  }
  CheckKey(reader, "stream_takeover_s", "a valid takeover time",
           &BusGateOptions::stream_takeover_s, g);
  if (reader.Has("limits")) {
    const YamlReader limits = reader.Child("limits");
    CheckKey(limits, "max_joints", "a positive limit", &WireLimits::max_joints, g.limits);
    CheckKey(limits, "max_features", "a positive limit", &WireLimits::max_features, g.limits);
    CheckKey(limits, "max_string_bytes", "a positive limit", &WireLimits::max_string_bytes,
             g.limits);
  }
  CheckKey(reader, "health_period_s", "a valid health period", &BusConfig::health_period_s,
           config);
  reader.Check("", "a valid bus config", [&] { config.Validate(); });
  return config;
}

BusConfig BusConfigOf(const YamlReader& process_config) {
  if (!process_config.Has("bus")) return BusConfig();
  return LoadBusConfig(process_config.GetPath("bus"));
}

std::string BusConfigToYaml(const BusConfig& config) {
  return "bus:  # " + (config.path.empty() ? std::string("built-in defaults") : config.path) +
         "\n" + WriteYamlFields(config, /*indent=*/2);
}

BusGateOptions ForJoints(BusGateOptions options, int num_joints) {
  options.limits.max_joints = std::max(1, std::min(options.limits.max_joints, num_joints));
  return options;
}

BusGateOptions ForCamera(BusGateOptions options, int width, int height) {
  options.limits.max_image_width = std::max(1, width);
  options.limits.max_image_height = std::max(1, height);
  // GRAY8; in 64 bits, so an absurd camera size cannot overflow the limit.
  options.limits.max_image_bytes = static_cast<int>(std::min<int64_t>(
      static_cast<int64_t>(std::max(1, width)) * std::max(1, height), INT32_MAX));
  return options;
}

}  // namespace pbvs
