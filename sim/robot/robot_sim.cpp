#include "sim/robot/robot_sim.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace pbvs {
namespace {

std::string Format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void Check(bool ok, const std::string& where, const std::string& expected, double received) {
  if (!ok) {
    throw std::invalid_argument(where + ": expected " + expected + ", received " +
                                Format(received));
  }
}

// Validates before the members built from the options see them.
const RobotSimOptions& Validated(const RobotSimOptions& options) {
  options.Validate();
  return options;
}

}  // namespace

JointServoOptions MakeServoOptions(const RobotSimOptions& options) {
  const int n = static_cast<int>(options.robot.arm.joints.size());
  JointServoOptions servo;
  servo.max_velocity.resize(n);
  for (int i = 0; i < n; ++i) servo.max_velocity[i] = options.robot.arm.joints[i].max_velocity;
  servo.max_acceleration = Eigen::VectorXd::Constant(n, options.max_acceleration);
  servo.rate_hz = options.servo_rate_hz;
  return servo;
}

EncoderModelOptions MakeEncoderOptions(const RobotSimOptions& options) {
  EncoderModelOptions encoder;
  encoder.resolution = options.robot.encoder_resolution;
  encoder.noise_std = options.encoder_noise_std;
  encoder.seed = options.seed;
  encoder.velocity_filter_time_constant = options.velocity_filter_s;
  return encoder;
}

DriverContractOptions MakeContractOptions(const RobotSimOptions& options, int64_t start_utime) {
  DriverContractOptions contract;
  contract.joints = options.robot.arm.joints;
  contract.command_expiry_s = options.command_expiry_s;
  contract.limit_margin = options.limit_margin;
  contract.max_step = options.max_step;
  contract.max_acceleration =
      Eigen::VectorXd::Constant(static_cast<int>(contract.joints.size()), options.max_acceleration);
  contract.start_utime = start_utime;
  return contract;
}

const Eigen::VectorXd& RobotSimOptions::StartPosition() const {
  return start_position.size() == 0 ? robot.home_position : start_position;
}

void RobotSimOptions::Validate() const {
  robot.arm.Validate();
  const int n = static_cast<int>(robot.arm.joints.size());
  if (n < 1) {
    throw std::invalid_argument("RobotSimOptions.robot: expected at least 1 joint, received 0");
  }
  Check(std::isfinite(servo_rate_hz) && servo_rate_hz >= 1000.0, "RobotSimOptions.servo_rate_hz",
        "a rate >= 1000 Hz", servo_rate_hz);
  Check(std::isfinite(max_acceleration) && max_acceleration > 0.0,
        "RobotSimOptions.max_acceleration", "an acceleration > 0 rad/s^2", max_acceleration);
  Check(std::isfinite(command_expiry_s) && command_expiry_s > 0.0,
        "RobotSimOptions.command_expiry_s", "a time > 0 s", command_expiry_s);
  Check(std::isfinite(encoder_noise_std) && encoder_noise_std >= 0.0,
        "RobotSimOptions.encoder_noise_std", "a std >= 0 rad", encoder_noise_std);
  Check(std::isfinite(velocity_filter_s) && velocity_filter_s >= 0.0,
        "RobotSimOptions.velocity_filter_s", "a time constant >= 0 s", velocity_filter_s);
  Check(std::isfinite(robot.encoder_resolution) && robot.encoder_resolution >= 0.0,
        "RobotSimOptions.robot.encoder_resolution", "a step >= 0 rad", robot.encoder_resolution);
  Check(std::isfinite(limit_margin) && limit_margin >= 0.0, "RobotSimOptions.limit_margin",
        "a margin >= 0 rad", limit_margin);
  // A margin that closes a joint's range leaves nothing to command: say so now.
  for (const DhJoint& joint : robot.arm.joints) {
    const double half_range = 0.5 * (joint.max_position - joint.min_position);
    Check(limit_margin < half_range, "RobotSimOptions.limit_margin",
          "a margin below half of joint '" + joint.name + "''s range (" + Format(half_range) +
              " rad)",
          limit_margin);
  }
  // The driver contract checks the rest (max_step) in its own words.
  MakeContractOptions(*this, 0).Validate();
  const Eigen::VectorXd& start = StartPosition();
  if (start.size() != n) {
    throw std::invalid_argument("RobotSimOptions start position: expected " + std::to_string(n) +
                                " joint angles, received " + std::to_string(start.size()));
  }
  for (int i = 0; i < n; ++i) {
    const DhJoint& joint = robot.arm.joints[i];
    Check(
        std::isfinite(start[i]) && start[i] >= joint.min_position && start[i] <= joint.max_position,
        "RobotSimOptions start position[" + std::to_string(i) + "]",
        "joint '" + joint.name + "' within [" + Format(joint.min_position) + ", " +
            Format(joint.max_position) + "] rad",
        start[i]);
  }
}

RobotSim::RobotSim(const RobotSimOptions& options, RateLimitedLog::Sink log, int64_t start_utime)
    : options_(Validated(options)),
      arm_(options_.robot.arm),
      servo_(MakeServoOptions(options_), options_.StartPosition()),
      encoder_(MakeEncoderOptions(options_), arm_.num_joints()),
      contract_(MakeContractOptions(options_, start_utime), std::move(log)) {}

CommandResult RobotSim::RefuseCommand(CommandRefusal kind, const std::string& reason,
                                      int64_t now_utime) {
  return contract_.RefuseCommand(kind, reason, now_utime);
}

CommandResult RobotSim::HandleCommand(const RobotCommand& command, int64_t now_utime) {
  // The step limit is judged from where the arm is, as its encoders say.
  const CommandResult result =
      contract_.HandleCommand(command, encoder_.Quantise(servo_.position()), now_utime);
  if (result.move) servo_.SetSetpoint(result.setpoint);
  if (result.stop) servo_.Stop();
  return result;
}

void RobotSim::Step(double dt, int64_t now_utime) {
  servo_.Advance(dt);
  if (contract_.CheckTimeout(now_utime)) servo_.Stop();
}

RobotStatus RobotSim::Status(int64_t now_utime) {
  const EncoderReading reading = encoder_.Read(servo_.position(), now_utime);
  JointState joints;
  joints.utime = reading.utime;
  joints.position = reading.position;
  joints.velocity = reading.velocity;
  return contract_.Status(joints, servo_.setpoint());
}

SimRobotTruth RobotSim::Truth(int64_t now_utime) const {
  SimRobotTruth truth;
  truth.utime = now_utime;
  truth.position = servo_.position();
  return truth;
}

}  // namespace pbvs
