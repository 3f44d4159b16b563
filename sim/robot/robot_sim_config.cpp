#include "sim/robot/robot_sim_config.h"

#include "config/yaml_fields.h"
#include "robot_driver/arm_driver_config.h"

#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

// Bus rates: at least 1 Hz so a subscriber can tell a live driver from a dead one, at most
// 1 kHz (the default servo rate; faster would repeat samples and only flood the bus).
constexpr double kMinBusRate = 1.0;     // Hz
constexpr double kMaxBusRate = 1000.0;  // Hz

std::string Format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A bus rate the servo can feed: [1, 1000] Hz and not above servo_rate_hz.
void CheckBusRate(const YamlReader& reader, const std::string& key, double rate,
                  double servo_rate_hz) {
  if (rate < kMinBusRate || rate > kMaxBusRate) {
    reader.Fail(key, "a rate in [1, 1000] Hz", Format(rate));
  }
  if (rate > servo_rate_hz) {
    reader.Fail(key, "a rate <= servo_rate_hz (" + Format(servo_rate_hz) + " Hz)", Format(rate));
  }
}

std::string FormatVector(const Eigen::VectorXd& values) {
  std::ostringstream out;
  out << "[";
  for (int i = 0; i < values.size(); ++i) out << (i == 0 ? "" : ", ") << values[i];
  out << "]";
  return out.str();
}

}  // namespace

RobotSimConfig LoadRobotSimConfig(const std::string& path) {
  return LoadRobotSimConfig(YamlReader::FromFile(path));
}

// The sim's own keys, once (config/yaml_fields.h); bus and robot are files, start and
// max_step have two forms, so the loader reads those four.
template <typename Archive>
void Serialize(Archive* a, RobotSimConfig* c) {
  RobotSimOptions* o = &c->options;
  // Real time at more than 10 kHz would only burn a core: the servo is exact at any rate.
  a->VisitChecked("servo_rate_hz", &o->servo_rate_hz, "a rate in [1000, 10000] Hz",
                  [](double rate) { return rate >= 1000.0 && rate <= 10000.0; });
  a->Visit("status_rate_hz", &c->status_rate_hz);  // CheckBusRate
  a->Visit("truth_rate_hz", &c->truth_rate_hz);    // CheckBusRate; default status_rate_hz
  a->VisitChecked("max_acceleration", &o->max_acceleration, "an acceleration > 0 rad/s^2",
                  [](double value) { return value > 0.0; });
  a->VisitChecked("command_expiry_s", &o->command_expiry_s, "a time > 0 s",
                  [](double value) { return value > 0.0; });
  a->VisitChecked("limit_margin", &o->limit_margin, "a margin >= 0 rad",
                  [](double value) { return value >= 0.0; });
  a->VisitChecked("encoder_noise_std", &o->encoder_noise_std, "a std >= 0 rad",
                  [](double value) { return value >= 0.0; });
  a->Visit("seed", &o->seed);
  a->VisitChecked("velocity_filter_s", &o->velocity_filter_s, "a time constant >= 0 s",
                  [](double value) { return value >= 0.0; });
}

RobotSimConfig LoadRobotSimConfig(const YamlReader& reader) {
  RobotSimConfig config;
  config.file = reader.file();
  ReadYamlFields(reader, &config, {"bus", "robot", "start", "max_step"});
  if (!reader.Has("truth_rate_hz")) config.truth_rate_hz = config.status_rate_hz;
  RobotSimOptions& o = config.options;
  CheckBusRate(reader, "status_rate_hz", config.status_rate_hz, o.servo_rate_hz);
  CheckBusRate(reader, "truth_rate_hz", config.truth_rate_hz, o.servo_rate_hz);
  config.bus = BusConfigOf(reader);
  config.robot_file = reader.GetPath("robot");
  o.robot = LoadRobotConfig(config.robot_file);

  // start: home, or a list of joint angles (rad). A scalar reads as a string; a list does
  // not, which is how the two forms are told apart.
  if (reader.Has("start")) {
    const int n = static_cast<int>(o.robot.arm.joints.size());
    bool is_text = true;
    std::string text;
    try {
      text = reader.GetString("start");
    } catch (const ConfigError&) {
      is_text = false;
    }
    if (is_text && text != "home") {
      reader.Fail("start", "'home' or a list of " + std::to_string(n) + " joint angles (rad)",
                  "'" + text + "'");
    }
    if (!is_text) {
      o.start_position = reader.GetVector("start", n);
      config.start_at_home = false;
    }
  }

  // max_step: derived (v T + v^2 / 2a per joint, robot_driver/driver_contract.h) or a list.
  o.max_step = ReadMaxStep(reader, static_cast<int>(o.robot.arm.joints.size()));

  // What needs the robot config: the margin against each joint's range, start in the limits.
  for (size_t i = 0; i < o.robot.arm.joints.size(); ++i) {
    const DhJoint& joint = o.robot.arm.joints[i];
    const double half_range = 0.5 * (joint.max_position - joint.min_position);
    if (o.limit_margin >= half_range) {
      reader.Fail("limit_margin",
                  "a margin below half of joint '" + joint.name + "''s range (" +
                      Format(half_range) + " rad in " + config.robot_file + ")",
                  Format(o.limit_margin));
    }
    if (!config.start_at_home &&
        (o.start_position[i] < joint.min_position || o.start_position[i] > joint.max_position)) {
      reader.Fail("start",
                  "joint '" + joint.name + "' within [" + Format(joint.min_position) + ", " +
                      Format(joint.max_position) + "] rad",
                  Format(o.start_position[i]));
    }
  }
  // The options' own checks as a ConfigError naming the file (nothing should reach here).
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    reader.Fail("", "valid robot sim options", e.what());
  }
  return config;
}

std::string DescribeRobotSimConfig(const RobotSimConfig& config) {
  const RobotSimOptions& o = config.options;
  std::ostringstream out;
  out << "config " << config.file << " (robot " << config.robot_file << ": "
      << o.robot.arm.joints.size() << " joints), servo " << o.servo_rate_hz << " Hz, status "
      << config.status_rate_hz << " Hz, truth " << config.truth_rate_hz << " Hz, max_acceleration "
      << o.max_acceleration << " rad/s^2, command_expiry " << o.command_expiry_s
      << " s, limit_margin " << o.limit_margin << " rad, max_step "
      << FormatVector(MakeContractOptions(o, 0).MaxStep()) << " rad"
      << (o.max_step.size() == 0 ? " (derived)" : "") << ", encoder step "
      << o.robot.encoder_resolution << " rad, noise " << o.encoder_noise_std << " rad (seed "
      << o.seed << "), velocity_filter " << o.velocity_filter_s << " s, start "
      << (config.start_at_home ? "home " : "") << FormatVector(o.StartPosition()) << " rad";
  return out.str();
}

}  // namespace pbvs
