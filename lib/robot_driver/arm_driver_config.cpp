#include "robot_driver/arm_driver_config.h"

#include <sstream>

#include "config/robot_config.h"

namespace pbvs {

Eigen::VectorXd ReadMaxStep(const YamlReader& reader, int num_joints) {
  if (!reader.Has("max_step")) return {};
  std::string text;
  bool is_text = true;
  try {
    text = reader.GetString("max_step");
  } catch (const ConfigError&) {
    is_text = false;  // a list does not read as a string: the two forms told apart
  }
  const std::string expected =
      "'derived' or a list of " + std::to_string(num_joints) + " distances > 0 rad";
  if (is_text) {
    if (text != "derived") reader.Fail("max_step", expected, "'" + text + "'");
    return {};
  }
  const Eigen::VectorXd step = reader.GetVector("max_step", num_joints);
  for (int i = 0; i < num_joints; ++i) {
    if (!(step[i] > 0.0)) {
      std::ostringstream value;
      value << step[i];
      reader.Fail("max_step", expected, value.str());
    }
  }
  return step;
}

ArmDriverConfig LoadArmDriverConfig(const std::string& path) {
  const YamlReader reader = YamlReader::FromFile(path);
  reader.RejectUnknownKeys({"bus", "robot", "arm", "status_rate_hz", "connect_timeout_s",
                            "command_expiry_s", "limit_margin", "max_step", "max_acceleration",
                            "reply_timeout_s", "max_missed_replies", "velocity_filter_s"});
  ArmDriverConfig config;
  config.file = path;
  config.robot_file = reader.GetPath("robot");
  config.bus = BusConfigOf(reader);
  config.arm = reader.GetString("arm", "");
  config.status_rate_hz = reader.GetDouble("status_rate_hz", config.status_rate_hz);
  if (!(config.status_rate_hz >= 1.0 && config.status_rate_hz <= 1000.0)) {
    reader.Fail("status_rate_hz", "a rate in [1, 1000] Hz", std::to_string(config.status_rate_hz));
  }
  config.connect_timeout_s = reader.GetDouble("connect_timeout_s", config.connect_timeout_s);
  if (!(config.connect_timeout_s >= 0.0)) {
    reader.Fail("connect_timeout_s", "a time >= 0 s", std::to_string(config.connect_timeout_s));
  }
  ArmDriverOptions& o = config.options;
  const RobotConfig robot = LoadRobotConfig(config.robot_file);
  const int n = static_cast<int>(robot.arm.joints.size());
  o.contract.joints = robot.arm.joints;
  o.contract.command_expiry_s = reader.GetDouble("command_expiry_s", o.contract.command_expiry_s);
  o.contract.limit_margin = reader.GetDouble("limit_margin", o.contract.limit_margin);
  o.contract.max_step = ReadMaxStep(reader, n);
  o.contract.max_acceleration =
      Eigen::VectorXd::Constant(n, reader.GetDouble("max_acceleration", 5.0));
  o.reply_timeout_s = reader.GetDouble("reply_timeout_s", o.reply_timeout_s);
  o.max_missed_replies = reader.GetInt("max_missed_replies", o.max_missed_replies);
  o.velocity_filter_s = reader.GetDouble("velocity_filter_s", o.velocity_filter_s);
  reader.Check("", "valid arm driver options", [&] { o.Validate(); });
  return config;
}

std::string DescribeArmDriverConfig(const ArmDriverConfig& config) {
  const ArmDriverOptions& o = config.options;
  std::ostringstream out;
  out << "config " << config.file << " (robot " << config.robot_file << ": "
      << o.contract.joints.size() << " joints), arm " << config.arm << ", status "
      << config.status_rate_hz << " Hz, command_expiry " << o.contract.command_expiry_s
      << " s, limit_margin " << o.contract.limit_margin << " rad, max_step ["
      << o.contract.MaxStep().transpose() << "] rad"
      << (o.contract.max_step.size() == 0 ? " (derived)" : "") << ", reply_timeout "
      << o.reply_timeout_s << " s";
  return out.str();
}

}  // namespace pbvs
