#include "config/robot_config.h"

#include <sstream>
#include <stdexcept>

namespace pbvs {

RobotConfig LoadRobotConfig(const std::string& path) {
  return LoadRobotConfig(YamlReader::FromFile(path));
}

RobotConfig LoadRobotConfig(const YamlReader& reader) {
  reader.RejectUnknownKeys({"joints", "X_B0", "X_NE", "home_position", "encoder_resolution"});
  RobotConfig config;
  for (const YamlReader& joint : reader.Sequence("joints")) {
    joint.RejectUnknownKeys({"name", "a", "alpha", "d", "theta_offset", "min_position",
                             "max_position", "max_velocity"});
    DhJoint dh;
    dh.name = joint.GetString("name");
    for (const DhJoint& earlier : config.arm.joints) {
      if (earlier.name == dh.name) {
        joint.Fail("name", "a name no other joint has", "'" + dh.name + "' a second time");
      }
    }
    dh.a = joint.GetDouble("a");
    dh.alpha = joint.GetDouble("alpha");
    dh.d = joint.GetDouble("d");
    dh.theta_offset = joint.GetDouble("theta_offset", 0.0);
    dh.min_position = joint.GetDouble("min_position");
    dh.max_position = joint.GetDouble("max_position");
    dh.max_velocity = joint.GetDouble("max_velocity");
    if (dh.min_position >= dh.max_position) {
      std::ostringstream received;
      received << "min " << dh.min_position << " >= max " << dh.max_position;
      joint.Fail("min_position", "min_position < max_position", received.str());
    }
    if (dh.max_velocity <= 0.0) {
      joint.Fail("max_velocity", "a speed > 0 rad/s", std::to_string(dh.max_velocity));
    }
    config.arm.joints.push_back(dh);
  }
  if (config.arm.joints.empty()) reader.Fail("joints", "at least one joint", "an empty list");
  if (reader.Has("X_B0")) config.arm.X_B0 = reader.GetPose("X_B0");
  if (reader.Has("X_NE")) config.arm.X_NE = reader.GetPose("X_NE");
  const int n = static_cast<int>(config.arm.joints.size());
  config.home_position = reader.GetVector("home_position", n);
  for (int i = 0; i < n; ++i) {
    const DhJoint& joint = config.arm.joints[i];
    if (config.home_position[i] < joint.min_position ||
        config.home_position[i] > joint.max_position) {
      std::ostringstream expected, received;
      expected << "joint '" << joint.name << "' within [" << joint.min_position << ", "
               << joint.max_position << "] rad";
      received << config.home_position[i];
      reader.Fail("home_position", expected.str(), received.str());
    }
  }
  config.encoder_resolution = reader.GetDouble("encoder_resolution", 0.0);
  if (config.encoder_resolution < 0.0) {
    reader.Fail("encoder_resolution", "a step >= 0 rad", std::to_string(config.encoder_resolution));
  }
  // The arm's own checks (unique joint names, finite poses) as a ConfigError naming the file.
  reader.Check("joints", "a valid arm", [&] { config.arm.Validate(); });
  return config;
}

}  // namespace pbvs
