#include "sim/robot/robot_sim_config.h"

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

double GetBusRate(const YamlReader& reader, const std::string& key, double default_value,
                  double servo_rate_hz) {
  const double rate = reader.GetDouble(key, default_value);
  if (rate < kMinBusRate || rate > kMaxBusRate) {
    reader.Fail(key, "a rate in [1, 1000] Hz", Format(rate));
  }
  if (rate > servo_rate_hz) {
    reader.Fail(key, "a rate <= servo_rate_hz (" + Format(servo_rate_hz) + " Hz)", Format(rate));
  }
  return rate;
}

void RequirePositive(const YamlReader& reader, const std::string& key, double value,
                     const std::string& expected) {
  if (value <= 0.0) reader.Fail(key, expected, Format(value));
}

void RequireNonNegative(const YamlReader& reader, const std::string& key, double value,
                        const std::string& expected) {
  if (value < 0.0) reader.Fail(key, expected, Format(value));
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

RobotSimConfig LoadRobotSimConfig(const YamlReader& reader) {
  reader.RejectUnknownKeys({"bus", "robot", "servo_rate_hz", "status_rate_hz", "truth_rate_hz",
                            "max_acceleration", "command_expiry_s", "limit_margin",
                            "encoder_noise_std", "seed", "velocity_filter_s", "start",
                            "max_step"});
  RobotSimConfig config;
  config.file = reader.file();
  config.bus = BusConfigOf(reader);
  config.robot_file = reader.GetPath("robot");
  RobotSimOptions& o = config.options;
  o.robot = LoadRobotConfig(config.robot_file);

  o.servo_rate_hz = reader.GetDouble("servo_rate_hz", o.servo_rate_hz);
  // Real time at more than 10 kHz would only burn a core: the servo is exact at any rate.
  if (o.servo_rate_hz < 1000.0 || o.servo_rate_hz > 10000.0) {
    reader.Fail("servo_rate_hz", "a rate in [1000, 10000] Hz", Format(o.servo_rate_hz));
  }
  config.status_rate_hz =
      GetBusRate(reader, "status_rate_hz", config.status_rate_hz, o.servo_rate_hz);
  config.truth_rate_hz =
      GetBusRate(reader, "truth_rate_hz", config.status_rate_hz, o.servo_rate_hz);
  o.max_acceleration = reader.GetDouble("max_acceleration", o.max_acceleration);
  RequirePositive(reader, "max_acceleration", o.max_acceleration, "an acceleration > 0 rad/s^2");
  o.command_expiry_s = reader.GetDouble("command_expiry_s", o.command_expiry_s);
  RequirePositive(reader, "command_expiry_s", o.command_expiry_s, "a time > 0 s");
  o.limit_margin = reader.GetDouble("limit_margin", o.limit_margin);
  RequireNonNegative(reader, "limit_margin", o.limit_margin, "a margin >= 0 rad");
  o.encoder_noise_std = reader.GetDouble("encoder_noise_std", o.encoder_noise_std);
  RequireNonNegative(reader, "encoder_noise_std", o.encoder_noise_std, "a std >= 0 rad");
  const int seed = reader.GetInt("seed", 0);
  if (seed < 0) reader.Fail("seed", "an integer >= 0", std::to_string(seed));
  o.seed = static_cast<uint64_t>(seed);
  o.velocity_filter_s = reader.GetDouble("velocity_filter_s", o.velocity_filter_s);
  RequireNonNegative(reader, "velocity_filter_s", o.velocity_filter_s, "a time constant >= 0 s");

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
