#include "robot_driver/arm_driver_config.h"

#include <sstream>

#include "config/robot_config.h"
#include "config/yaml_fields.h"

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

// The driver's keys, once (config/yaml_fields.h); robot and bus are files, max_step has two
// forms and max_acceleration is one value for every joint.
template <typename Archive>
void Serialize(Archive* a, ArmDriverConfig* c) {
  a->Visit("arm", &c->arm);
  a->Visit("status_rate_hz", &c->status_rate_hz);
  a->Visit("connect_timeout_s", &c->connect_timeout_s);
  a->Visit("command_expiry_s", &c->options.contract.command_expiry_s);
  a->Visit("limit_margin", &c->options.contract.limit_margin);
  a->Visit("reply_timeout_s", &c->options.reply_timeout_s);
  a->Visit("max_missed_replies", &c->options.max_missed_replies);
  a->Visit("velocity_filter_s", &c->options.velocity_filter_s);
}

ArmDriverConfig LoadArmDriverConfig(const std::string& path) {
  const YamlReader reader = YamlReader::FromFile(path);
  ArmDriverConfig config;
  ReadYamlFields(reader, &config, {"bus", "robot", "max_step", "max_acceleration"});
  config.file = path;
  config.robot_file = reader.GetPath("robot");
  config.bus = BusConfigOf(reader);
  if (!(config.status_rate_hz >= 1.0 && config.status_rate_hz <= 1000.0)) {
    reader.Fail("status_rate_hz", "a rate in [1, 1000] Hz", std::to_string(config.status_rate_hz));
  }
  if (!(config.connect_timeout_s >= 0.0)) {
    reader.Fail("connect_timeout_s", "a time >= 0 s", std::to_string(config.connect_timeout_s));
  }
  ArmDriverOptions& o = config.options;
  const RobotConfig robot = LoadRobotConfig(config.robot_file);
  const int n = static_cast<int>(robot.arm.joints.size());
  o.contract.joints = robot.arm.joints;
  o.contract.max_step = ReadMaxStep(reader, n);
  o.contract.max_acceleration =
      Eigen::VectorXd::Constant(n, reader.GetDouble("max_acceleration", 5.0));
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
