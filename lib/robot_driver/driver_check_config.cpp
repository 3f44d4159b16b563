#include "robot_driver/driver_check_config.h"

#include "config/robot_config.h"

namespace pbvs {

DriverCheckConfig LoadDriverCheckConfig(const std::string& path) {
  const YamlReader reader = YamlReader::FromFile(path);
  reader.RejectUnknownKeys({"bus", "robot", "command_expiry_s", "command_rate_hz",
                            "min_status_rate_hz", "max_stamp_age_s", "max_stamp_error_s",
                            "hold_allowance_s", "joint", "move_rad", "startup_timeout_s",
                            "sigint_timeout_s", "stale_age_s"});
  DriverCheckConfig config;
  config.file = path;
  config.robot_file = reader.GetPath("robot");
  config.bus = BusConfigOf(reader);
  DriverCheckOptions& o = config.options;
  o.joints = LoadRobotConfig(config.robot_file).arm.joints;
  o.health_period_s = config.bus.health_period_s;
  o.command_expiry_s = reader.GetDouble("command_expiry_s", o.command_expiry_s);
  o.command_rate_hz = reader.GetDouble("command_rate_hz", o.command_rate_hz);
  o.min_status_rate_hz = reader.GetDouble("min_status_rate_hz", o.min_status_rate_hz);
  o.max_stamp_age_s = reader.GetDouble("max_stamp_age_s", o.max_stamp_age_s);
  o.max_stamp_error_s = reader.GetDouble("max_stamp_error_s", o.max_stamp_error_s);
  o.hold_allowance_s = reader.GetDouble("hold_allowance_s", o.hold_allowance_s);
  o.joint = reader.GetInt("joint", o.joint);
  o.move_rad = reader.GetDouble("move_rad", o.move_rad);
  o.startup_timeout_s = reader.GetDouble("startup_timeout_s", o.startup_timeout_s);
  o.sigint_timeout_s = reader.GetDouble("sigint_timeout_s", o.sigint_timeout_s);
  o.stale_age_s = reader.GetDouble("stale_age_s", o.stale_age_s);
  reader.Check("", "valid driver check options", [&] { o.Validate(); });
  return config;
}

}  // namespace pbvs
