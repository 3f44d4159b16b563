#include "robot_driver/driver_contract.h"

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

// Index of the first non-finite entry, or -1.
int FirstNonFinite(const Eigen::VectorXd& values) {
  for (int i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) return i;
  }
  return -1;
}

const DriverContractOptions& Validated(const DriverContractOptions& options) {
  options.Validate();
  return options;
}

// Appends "what" to a "; "-separated list of reasons.
void AddReason(std::string* reasons, const std::string& what) {
  if (!reasons->empty()) *reasons += "; ";
  *reasons += what;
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

void DriverContractOptions::Validate() const {
  const int n = static_cast<int>(joints.size());
  if (n < 1) {
    throw std::invalid_argument("DriverContractOptions.joints: expected at least 1 joint, received 0");
  }
  Check(std::isfinite(command_expiry_s) && command_expiry_s > 0.0,
        "DriverContractOptions.command_expiry_s", "a time > 0 s", command_expiry_s);
  Check(std::isfinite(limit_margin) && limit_margin >= 0.0, "DriverContractOptions.limit_margin",
        "a margin >= 0 rad", limit_margin);
  for (const DhJoint& joint : joints) {
    Check(std::isfinite(joint.min_position) && std::isfinite(joint.max_position) &&
              joint.min_position < joint.max_position,
          "DriverContractOptions joint '" + joint.name + "' max_position",
          "a finite limit above min_position " + Format(joint.min_position), joint.max_position);
    Check(std::isfinite(joint.max_velocity) && joint.max_velocity > 0.0,
          "DriverContractOptions joint '" + joint.name + "' max_velocity", "a speed > 0 rad/s",
          joint.max_velocity);
    // A margin that closes a joint's range leaves nothing to command: say so now.
    const double half_range = 0.5 * (joint.max_position - joint.min_position);
    Check(limit_margin < half_range, "DriverContractOptions.limit_margin",
          "a margin below half of joint '" + joint.name + "''s range (" + Format(half_range) +
              " rad)",
          limit_margin);
  }
  if (max_acceleration.size() != n) {
    throw std::invalid_argument("DriverContractOptions.max_acceleration: expected " +
                                std::to_string(n) + " entries (one per joint), received " +
                                std::to_string(max_acceleration.size()));
  }
  for (int i = 0; i < n; ++i) {
    Check(std::isfinite(max_acceleration[i]) && max_acceleration[i] > 0.0,
          "DriverContractOptions.max_acceleration[" + std::to_string(i) + "]",
          "an acceleration > 0 rad/s^2", max_acceleration[i]);
  }
  if (max_step.size() != 0 && max_step.size() != n) {
    throw std::invalid_argument("DriverContractOptions.max_step: expected " + std::to_string(n) +
                                " entries (one per joint) or none (derived), received " +
                                std::to_string(max_step.size()));
  }
  for (int i = 0; i < max_step.size(); ++i) {
    Check(std::isfinite(max_step[i]) && max_step[i] > 0.0,
          "DriverContractOptions.max_step[" + std::to_string(i) + "]", "a distance > 0 rad",
          max_step[i]);
  }
  Check(start_utime >= 0, "DriverContractOptions.start_utime", "a time >= 0 us",
        static_cast<double>(start_utime));
}

Eigen::VectorXd DriverContractOptions::MaxStep() const {
  if (max_step.size() != 0) return max_step;
  const int n = static_cast<int>(joints.size());
  Eigen::VectorXd derived(n);
  for (int i = 0; i < n; ++i) {
    const double v = joints[i].max_velocity;
    derived[i] = v * command_expiry_s + v * v / (2.0 * max_acceleration[i]);
  }
  return derived;
}

DriverContract::DriverContract(const DriverContractOptions& options, RateLimitedLog::Sink log)
    : options_(Validated(options)),
      max_step_(options_.MaxStep()),
      log_(std::move(log), kLogIntervalUtime) {}

int64_t DriverContract::ExpiryUtime() const {
  // In whole us like the utimes it is compared with, so 0.1 s means exactly 100000 us.
  return static_cast<int64_t>(std::llround(options_.command_expiry_s * 1e6));
}

CommandResult DriverContract::Reject(const std::string& key, const std::string& reason,
                                     int64_t now_utime) {
  ++commands_rejected_;
  fault_flags_ |= kRobotFaultCommandRejected;
  last_refusal_ = "rejected: " + reason;
  log_.Log(key, "rejected ROBOT_COMMAND, arm not moved: " + reason, now_utime);
  CommandResult result;
  result.outcome = CommandOutcome::kRejected;
  result.reason = reason;
  return result;
}

CommandResult DriverContract::RefuseStale(const std::string& key, const std::string& reason,
                                          bool stop, int64_t now_utime) {
  ++commands_stale_;
  fault_flags_ |= kRobotFaultCommandStale;
  last_refusal_ = "stale: " + reason;
  CommandResult result;
  result.outcome = CommandOutcome::kStale;
  result.reason = reason;
  result.stop = stop && Hold();
  log_.Log(key,
           std::string("stale ROBOT_COMMAND ignored") + (result.stop ? ", holding: " : ": ") +
               reason,
           now_utime);
  return result;
}

bool DriverContract::Hold() {
  if (mode_ == RobotMode::kIdle || mode_ == RobotMode::kFault) return false;
  mode_ = RobotMode::kHolding;
  return true;
}

CommandResult DriverContract::RefuseCommand(CommandRefusal kind, const std::string& reason,
                                            int64_t now_utime) {
  ++commands_received_;
  CommandResult result;
  result.outcome = CommandOutcome::kRejected;
  result.reason = reason;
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
      return result;
    case CommandRefusal::kForeign:
      ++commands_foreign_;
      fault_flags_ |= kRobotFaultSecondPublisher;
      last_refusal_ = "second publisher: " + reason;
      log_.Log("foreign", "refused ROBOT_COMMAND, arm not moved: " + reason, now_utime);
      return result;
  }
  return result;
}

void DriverContract::SetCommandSource(const std::string& source) {
  command_source_ = source;
  // The new stream's stamps are ordered among themselves (the gate checks its sequence);
  // the old stream's last stamp must not lock them out. The timeout still runs from the
  // last accepted command.
  order_utime_ = 0;
}

CommandResult DriverContract::HandleCommand(const RobotCommand& command,
                                            const Eigen::VectorXd& measured_position,
                                            int64_t now_utime) {
  ++commands_received_;
  const int n = num_joints();
  if (!arm_fault_.empty()) {
    return Reject("arm_fault", "the arm reports a fault: " + arm_fault_, now_utime);
  }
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
  if (options_.start_utime > 0 && command.utime < options_.start_utime) {
    return RefuseStale("before_start",
                       "utime " + Milliseconds(options_.start_utime - command.utime) +
                           " before this driver started (sent to an earlier driver, or buffered)",
                       /*stop=*/false, now_utime);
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
  if (order_utime_ > 0 && command.utime < order_utime_) {
    return RefuseStale("superseded",
                       "utime " + Milliseconds(order_utime_ - command.utime) +
                           " older than the last accepted command (reordered?)",
                       /*stop=*/false, now_utime);
  }
  if (measured_position.size() != n || FirstNonFinite(measured_position) >= 0) {
    // The driver's own reading is broken: nothing to step from. Its fault, not the command's.
    SetArmFault("the measured joint position is not " + std::to_string(n) + " finite angles",
                now_utime);
    return Reject("arm_fault", "the arm reports a fault: " + arm_fault_, now_utime);
  }

  CommandResult result;
  result.move = true;
  result.setpoint.resize(n);
  result.velocity = command.velocity.size() == n ? command.velocity : Eigen::VectorXd::Zero(n);
  std::string clamps;
  for (int i = 0; i < n; ++i) {
    const DhJoint& joint = options_.joints[i];
    const double lo = joint.min_position + options_.limit_margin;
    const double hi = joint.max_position - options_.limit_margin;
    double q = std::min(std::max(command.position[i], lo), hi);
    if (q != command.position[i]) {
      AddReason(&clamps, "joint '" + joint.name + "' " + Format(command.position[i]) + " -> " +
                             Format(q) + " rad (limit)");
    }
    // Both ends lie within the limits, so the step-limited target does too.
    const double step = q - measured_position[i];
    if (std::abs(step) > max_step_[i]) {
      const double pulled = measured_position[i] + std::copysign(max_step_[i], step);
      AddReason(&clamps, "joint '" + joint.name + "' " + Format(q) + " -> " + Format(pulled) +
                             " rad (a step of " + Format(step) + " rad from the measured " +
                             Format(measured_position[i]) + ", max_step " + Format(max_step_[i]) +
                             ")");
      q = pulled;
    }
    result.setpoint[i] = q;
    const double v = std::min(std::max(result.velocity[i], -joint.max_velocity), joint.max_velocity);
    if (v != result.velocity[i]) {
      AddReason(&clamps, "joint '" + joint.name + "' velocity " + Format(result.velocity[i]) +
                             " -> " + Format(v) + " rad/s");
      result.velocity[i] = v;
    }
  }
  if (!clamps.empty()) {
    result.outcome = CommandOutcome::kClamped;
    result.reason = clamps;
    ++commands_clamped_;
    fault_flags_ |= kRobotFaultJointLimitClamped;
    log_.Log("clamped",
             "ROBOT_COMMAND clamped (limit margin " + Format(options_.limit_margin) +
                 " rad): " + clamps,
             now_utime);
  }
  if (mode_ != RobotMode::kTracking) {
    log_.Log("tracking",
             mode_ == RobotMode::kIdle ? "first ROBOT_COMMAND accepted: tracking"
                                       : "ROBOT_COMMAND again: tracking",
             now_utime);
  }
  mode_ = RobotMode::kTracking;
  ever_accepted_ = true;
  last_command_utime_ = command.utime;
  order_utime_ = command.utime;
  return result;
}

bool DriverContract::CheckTimeout(int64_t now_utime) {
  if (mode_ != RobotMode::kTracking) return false;
  const int64_t silence_utime = now_utime - last_command_utime_;
  if (silence_utime <= ExpiryUtime()) return false;
  ++commands_stale_;
  fault_flags_ |= kRobotFaultCommandStale;
  Hold();
  log_.Log("timeout",
           "no ROBOT_COMMAND for " + Milliseconds(silence_utime) + " (expiry " +
               Milliseconds(ExpiryUtime()) + "): holding",
           now_utime);
  return true;
}

void DriverContract::SetArmFault(const std::string& reason, int64_t now_utime) {
  if (arm_fault_ != reason) log_.Log("arm_fault", "the arm reports a fault: " + reason, now_utime);
  arm_fault_ = reason;
  mode_ = RobotMode::kFault;
}

void DriverContract::ClearArmFault(int64_t now_utime) {
  if (arm_fault_.empty()) return;
  log_.Log("arm_fault_cleared", "the arm's fault cleared (" + arm_fault_ + "): holding",
           now_utime);
  arm_fault_.clear();
  mode_ = ever_accepted_ ? RobotMode::kHolding : RobotMode::kIdle;
}

RobotStatus DriverContract::Status(const JointState& joints,
                                   const Eigen::VectorXd& commanded_position) {
  RobotStatus status;
  status.joints = joints;
  status.commanded_position = commanded_position;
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
  status.last_refusal = !arm_fault_.empty() ? "arm fault: " + arm_fault_ : last_refusal_;
  fault_flags_ = kRobotFaultNone;
  return status;
}

}  // namespace pbvs
