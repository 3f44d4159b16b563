#include "robot_driver/driver_check_config.h"

#include "config/robot_config.h"
#include "config/yaml_fields.h"

namespace pbvs {

// The check's keys, once (config/yaml_fields.h); the joints come from the robot config.
template <typename Archive>
void Serialize(Archive* a, DriverCheckOptions* o) {
  a->Visit("command_expiry_s", &o->command_expiry_s);
  a->Visit("command_rate_hz", &o->command_rate_hz);
  a->Visit("min_status_rate_hz", &o->min_status_rate_hz);
  a->Visit("max_stamp_age_s", &o->max_stamp_age_s);
  a->Visit("max_stamp_error_s", &o->max_stamp_error_s);
  a->Visit("hold_allowance_s", &o->hold_allowance_s);
  a->Visit("joint", &o->joint);
  a->Visit("move_rad", &o->move_rad);
  a->Visit("startup_timeout_s", &o->startup_timeout_s);
  a->Visit("sigint_timeout_s", &o->sigint_timeout_s);
  a->Visit("stale_age_s", &o->stale_age_s);
}

DriverCheckConfig LoadDriverCheckConfig(const std::string& path) {
  const YamlReader reader = YamlReader::FromFile(path);
  DriverCheckConfig config;
  DriverCheckOptions& o = config.options;
  ReadYamlFields(reader, &o, {"bus", "robot"});
  config.file = path;
  config.robot_file = reader.GetPath("robot");
  config.bus = BusConfigOf(reader);
  o.joints = LoadRobotConfig(config.robot_file).arm.joints;
  o.health_period_s = config.bus.health_period_s;
  reader.Check("", "valid driver check options", [&] { o.Validate(); });
  return config;
}

}  // namespace pbvs
