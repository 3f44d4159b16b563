#include "robot/robot_sim.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace pbvs {
namespace {

constexpr int64_t kLogIntervalUtime = 1000000;  // us: one line per second per reason

std::string Format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A duration in us as "123.4 ms": fine enough to tell 100.4 ms from an expiry of 100 ms.
std::string Milliseconds(int64_t utime) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << static_cast<double>(utime) * 1e-3 << " ms";
  return out.str();
}

void Check(bool ok, const std::string& where, const std::string& expected, double received) {
  if (!ok) {
    throw std::invalid_argument(where + ": expected " + expected + ", received " +
                                Format(received));
  }
}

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

// Validates before the members built from the options see them.
const RobotSimOptions& Validated(const RobotSimOptions& options) {
  options.Validate();
  return options;
}

// Index of the first non-finite entry, or -1.
int FirstNonFinite(const Eigen::VectorXd& values) {
  for (int i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) return i;
  }
  return -1;
}

}  // namespace

const char* ToString(CommandOutcome outcome) {
  switch (outcome) {
    case CommandOutcome::kAccepted:
      return "accepted";
    case CommandOutcome::kClamped:
      return "clamped";
    case CommandOutcome::kRejected:
      return "rejected";
    case CommandOutcome::kStale:
      return "stale";
  }
  return "unknown";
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

RobotSim::RobotSim(const RobotSimOptions& options, RateLimitedLog::Sink log)
    : options_(Validated(options)),
      arm_(options_.robot.arm),
      servo_(MakeServoOptions(options_), options_.StartPosition()),
      encoder_(MakeEncoderOptions(options_), arm_.num_joints()),
      log_(std::move(log), kLogIntervalUtime) {}

CommandResult RobotSim::Reject(const std::string& key, const std::string& reason,
                               int64_t now_utime) {
  ++commands_rejected_;
  fault_flags_ |= kRobotFaultCommandRejected;
  last_refusal_ = "rejected: " + reason;
  log_.Log(key, "rejected ROBOT_COMMAND, arm not moved: " + reason, now_utime);
  return {CommandOutcome::kRejected, reason};
}

CommandResult RobotSim::RefuseStale(const std::string& key, const std::string& reason, bool stop,
                                    int64_t now_utime) {
  ++commands_stale_;
  fault_flags_ |= kRobotFaultCommandStale;
  last_refusal_ = "stale: " + reason;
  if (stop) Hold();
  log_.Log(key, std::string("stale ROBOT_COMMAND ignored") + (stop ? ", holding: " : ": ") + reason,
           now_utime);
  return {CommandOutcome::kStale, reason};
}

int64_t RobotSim::ExpiryUtime() const {
  // In whole us like the utimes it is compared with, so 0.1 s means exactly 100000 us.
  return static_cast<int64_t>(std::llround(options_.command_expiry_s * 1e6));
}

void RobotSim::Hold() {
  if (mode_ == RobotMode::kIdle) return;  // already holding the start position
  servo_.Stop();
  mode_ = RobotMode::kHolding;
}

CommandResult RobotSim::RefuseCommand(CommandRefusal kind, const std::string& reason,
                                      int64_t now_utime) {
  ++commands_received_;
  switch (kind) {
    case CommandRefusal::kMalformed:
      return Reject("malformed", reason, now_utime);
    case CommandRefusal::kStale:
      // Out of the bus's time window: not acted on; the command timeout holds the arm if no
      // acceptable command follows.
      return RefuseStale("out_of_window", reason, /*stop=*/false, now_utime);
    case CommandRefusal::kUnauthenticated:
      ++commands_unauthenticated_;
      fault_flags_ |= kRobotFaultCommandUnauthenticated;
      last_refusal_ = "unauthenticated: " + reason;
      log_.Log("unauthenticated", "refused ROBOT_COMMAND, arm not moved: " + reason, now_utime);
      return {CommandOutcome::kRejected, reason};
    case CommandRefusal::kForeign:
      ++commands_foreign_;
      fault_flags_ |= kRobotFaultSecondPublisher;
      last_refusal_ = "second publisher: " + reason;
      log_.Log("foreign", "refused ROBOT_COMMAND, arm not moved: " + reason, now_utime);
      return {CommandOutcome::kRejected, reason};
  }
  return {CommandOutcome::kRejected, reason};
}

void RobotSim::SetCommandSource(const std::string& source) {
  command_source_ = source;
  // The new stream's stamps are ordered among themselves (the gate checks its sequence);
  // the old stream's last stamp must not lock them out.
  if (mode_ != RobotMode::kIdle) last_command_utime_ = 0;
}

CommandResult RobotSim::HandleCommand(const RobotCommand& command, int64_t now_utime) {
  ++commands_received_;
  const int n = num_joints();
  if (command.position.size() != n) {
    return Reject("wrong_joint_count",
                  "position: expected " + std::to_string(n) + " joints (the robot's), received " +
                      std::to_string(command.position.size()),
                  now_utime);
  }
  if (command.velocity.size() != n && command.velocity.size() != 0) {
    return Reject("wrong_joint_count",
                  "velocity: expected " + std::to_string(n) +
                      " joints (the robot's) or none, received " +
                      std::to_string(command.velocity.size()),
                  now_utime);
  }
  for (const auto& [field, values] :
       {std::pair<const char*, const Eigen::VectorXd*>{"position", &command.position},
        std::pair<const char*, const Eigen::VectorXd*>{"velocity", &command.velocity}}) {
    const int bad = FirstNonFinite(*values);
    if (bad >= 0) {
      return Reject("not_finite",
                    std::string(field) + "[" + std::to_string(bad) +
                        "]: expected a finite number, received " + Format((*values)[bad]),
                    now_utime);
    }
  }
  const int64_t expiry_utime = ExpiryUtime();
  const int64_t age_utime = now_utime - command.utime;
  if (age_utime > expiry_utime || age_utime < -expiry_utime) {
    const std::string reason =
        age_utime > 0
            ? "age " + Milliseconds(age_utime) + ", expected at most " + Milliseconds(expiry_utime)
            : "utime " + Milliseconds(-age_utime) +
                  " in the future (clocks out of sync?), expected at most " +
                  Milliseconds(expiry_utime);
    return RefuseStale("expired", reason, /*stop=*/true, now_utime);
  }
  if (mode_ != RobotMode::kIdle && last_command_utime_ > 0 &&
      command.utime < last_command_utime_) {
    return RefuseStale("superseded",
                       "utime " + Milliseconds(last_command_utime_ - command.utime) +
                           " older than the last accepted command (reordered?)",
                       /*stop=*/false, now_utime);
  }

  const Eigen::VectorXd clamped = arm_.ClampToLimits(command.position, options_.limit_margin);
  CommandResult result;
  for (int i = 0; i < n; ++i) {
    if (clamped[i] != command.position[i]) {
      if (result.outcome != CommandOutcome::kClamped) {
        result.outcome = CommandOutcome::kClamped;
      } else {
        result.reason += "; ";
      }
      result.reason += "joint '" + options_.robot.arm.joints[i].name + "' " +
                       Format(command.position[i]) + " -> " + Format(clamped[i]) + " rad";
    }
  }
  if (result.outcome == CommandOutcome::kClamped) {
    ++commands_clamped_;
    fault_flags_ |= kRobotFaultJointLimitClamped;
    log_.Log("clamped",
             "ROBOT_COMMAND clamped to the joint limits (margin " + Format(options_.limit_margin) +
                 " rad): " + result.reason,
             now_utime);
  }
  servo_.SetSetpoint(clamped);
  if (mode_ != RobotMode::kTracking) {
    log_.Log("tracking",
             mode_ == RobotMode::kIdle ? "first ROBOT_COMMAND accepted: tracking"
                                       : "ROBOT_COMMAND again: tracking",
             now_utime);
  }
  mode_ = RobotMode::kTracking;
  last_command_utime_ = command.utime;
  return result;
}

void RobotSim::Step(double dt, int64_t now_utime) {
  servo_.Advance(dt);
  if (mode_ != RobotMode::kTracking) return;
  const int64_t silence_utime = now_utime - last_command_utime_;
  if (silence_utime > ExpiryUtime()) {
    ++commands_stale_;
    fault_flags_ |= kRobotFaultCommandStale;
    Hold();
    log_.Log("timeout",
             "no ROBOT_COMMAND for " + Milliseconds(silence_utime) + " (expiry " +
                 Milliseconds(ExpiryUtime()) + "): holding",
             now_utime);
  }
}

RobotStatus RobotSim::Status(int64_t now_utime) {
  const EncoderReading reading = encoder_.Read(servo_.position(), now_utime);
  RobotStatus status;
  status.joints.utime = reading.utime;
  status.joints.position = reading.position;
  status.joints.velocity = reading.velocity;
  status.commanded_position = servo_.setpoint();
  status.mode = mode_;
  status.fault_flags = fault_flags_;
  status.commands_received = commands_received_;
  status.commands_rejected = commands_rejected_;
  status.commands_clamped = commands_clamped_;
  status.commands_stale = commands_stale_;
  status.last_command_utime = last_command_utime_;
  status.commands_unauthenticated = commands_unauthenticated_;
  status.commands_foreign = commands_foreign_;
  status.command_source = command_source_;
  status.last_refusal = last_refusal_;
  fault_flags_ = kRobotFaultNone;
  return status;
}

SimRobotTruth RobotSim::Truth(int64_t now_utime) const {
  SimRobotTruth truth;
  truth.utime = now_utime;
  truth.position = servo_.position();
  return truth;
}

}  // namespace pbvs
