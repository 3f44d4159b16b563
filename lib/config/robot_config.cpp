#include "config/robot_config.h"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "config/yaml_fields.h"

namespace pbvs {

RobotConfig LoadRobotConfig(const std::string& path) {
  return LoadRobotConfig(YamlReader::FromFile(path));
}

// A joint's keys, once (config/yaml_fields.h); theta_offset may be left out.
template <typename Archive>
void Serialize(Archive* a, DhJoint* j) {
  a->Visit("name", &j->name, Presence::kRequired);
  a->Visit("a", &j->a, Presence::kRequired);
  a->Visit("alpha", &j->alpha, Presence::kRequired);
  a->Visit("d", &j->d, Presence::kRequired);
  a->Visit("theta_offset", &j->theta_offset);
  a->Visit("min_position", &j->min_position, Presence::kRequired);
  a->Visit("max_position", &j->max_position, Presence::kRequired);
  a->Visit("max_velocity", &j->max_velocity, Presence::kRequired);
}

// The robot file's keys. home_position has one angle per joint, so the loader reads it.
template <typename Archive>
void Serialize(Archive* a, RobotConfig* c) {
  a->VisitSequence("joints", &c->arm.joints, Presence::kRequired);
  a->VisitPose("X_B0", &c->arm.X_B0, Presence::kOptional);
  a->VisitPose("X_NE", &c->arm.X_NE, Presence::kOptional);
  a->VisitChecked("encoder_resolution", &c->encoder_resolution, "a step >= 0 rad",
                  [](double value) { return value >= 0.0; });
}

RobotConfig LoadRobotConfig(const YamlReader& reader) {
  RobotConfig config;
  ReadYamlFields(reader, &config, {"home_position"});
  const std::vector<YamlReader> joints = reader.Sequence("joints");
  for (size_t i = 0; i < joints.size(); ++i) {
    const DhJoint& dh = config.arm.joints[i];
    for (size_t k = 0; k < i; ++k) {
      if (config.arm.joints[k].name == dh.name) {
        joints[i].Fail("name", "a name no other joint has", "'" + dh.name + "' a second time");
      }
    }
    if (dh.min_position >= dh.max_position) {
      std::ostringstream received;
      received << "min " << dh.min_position << " >= max " << dh.max_position;
      joints[i].Fail("min_position", "min_position < max_position", received.str());
    }
    if (dh.max_velocity <= 0.0) {
      joints[i].Fail("max_velocity", "a speed > 0 rad/s", std::to_string(dh.max_velocity));
    }
  }
  if (config.arm.joints.empty()) reader.Fail("joints", "at least one joint", "an empty list");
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
  // The arm's own checks (unique joint names, finite poses) as a ConfigError naming the file.
  reader.Check("joints", "a valid arm", [&] { config.arm.Validate(); });
  return config;
}

}  // namespace pbvs
