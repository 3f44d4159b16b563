#include "sim/robot/joint_servo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pbvs {
namespace {

// How far a step may miss the remaining error and still count as landing. The braking
// recursion is exact in real numbers; in doubles the position drifts by rounding over the
// hundreds of ticks of a move (~1e-14 rad). Either bound is far below any encoder step.
constexpr double kLandingToleranceSteps = 1e-6;       // relative to a h^2
constexpr double kLandingToleranceEpsilons = 1000.0;  // machine epsilons of max(|q|, 1 rad)

std::string ToString(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void CheckPerJoint(const std::string& where, const Eigen::VectorXd& values, int num_joints,
                   const std::string& unit) {
  if (values.size() != num_joints) {
    throw std::invalid_argument(where + ": expected " + std::to_string(num_joints) +
                                " entries (one per joint), received " +
                                std::to_string(values.size()));
  }
  for (int i = 0; i < num_joints; ++i) {
    if (!std::isfinite(values[i]) || values[i] <= 0.0) {
      throw std::invalid_argument(where + "[" + std::to_string(i) + "]: expected a finite " + unit +
                                  " > 0, received " + ToString(values[i]));
    }
  }
}

void CheckJointVector(const std::string& where, const Eigen::VectorXd& q, int num_joints) {
  if (q.size() != num_joints) {
    throw std::invalid_argument(where + ": expected " + std::to_string(num_joints) +
                                " joint angles, received " + std::to_string(q.size()));
  }
  for (int i = 0; i < num_joints; ++i) {
    if (!std::isfinite(q[i])) {
      throw std::invalid_argument(where + "[" + std::to_string(i) +
                                  "]: expected a finite angle (rad), received " + ToString(q[i]));
    }
  }
}

}  // namespace

void JointServoOptions::Validate(int num_joints) const {
  if (num_joints < 1) {
    throw std::invalid_argument("JointServoOptions: expected at least 1 joint, received " +
                                std::to_string(num_joints));
  }
  CheckPerJoint("JointServoOptions.max_velocity", max_velocity, num_joints, "speed (rad/s)");
  CheckPerJoint("JointServoOptions.max_acceleration", max_acceleration, num_joints,
                "acceleration (rad/s^2)");
  if (!std::isfinite(rate_hz) || rate_hz < 1000.0) {
    throw std::invalid_argument(
        "JointServoOptions.rate_hz: expected a finite rate >= 1000 Hz, "
        "received " +
        ToString(rate_hz));
  }
}

JointServo::JointServo(const JointServoOptions& options, const Eigen::VectorXd& initial_position)
    : options_(options) {
  options_.Validate(static_cast<int>(initial_position.size()));
  CheckJointVector("JointServo initial_position", initial_position,
                   static_cast<int>(initial_position.size()));
  tick_period_ = 1.0 / options_.rate_hz;
  position_ = initial_position;
  velocity_ = Eigen::VectorXd::Zero(initial_position.size());
  setpoint_ = initial_position;
}

void JointServo::SetSetpoint(const Eigen::VectorXd& setpoint) {
  CheckJointVector("JointServo::SetSetpoint", setpoint, num_joints());
  setpoint_ = setpoint;
}

void JointServo::Stop() {
  for (int i = 0; i < num_joints(); ++i) {
    // Braking starts on the next tick, whose speed can be at most one step a h lower.
    const double speed_step = options_.max_acceleration[i] * tick_period_;
    const double next_speed = std::max(0.0, std::abs(velocity_[i]) - speed_step);
    const double distance = next_speed > 0.0 ? BrakingDistance(i, next_speed) : 0.0;
    setpoint_[i] = position_[i] + std::copysign(distance, velocity_[i]);
  }
}

double JointServo::BrakingDistance(int i, double speed) const {
  // Speeds s, s - a h, ..., s - n a h (the last positive one), one tick each:
  //   D(s) = h [(n + 1) s - a h n (n + 1) / 2],  n = floor(s / (a h)).
  const double h = tick_period_;
  const double speed_step = options_.max_acceleration[i] * h;
  const double n = std::floor(speed / speed_step);
  return h * ((n + 1.0) * speed - speed_step * n * (n + 1.0) / 2.0);
}

double JointServo::BrakingSpeed(int i, double distance) const {
  // Inverse of BrakingDistance. At the grid speeds s = n a h, D = a h^2 n (n + 1) / 2; find
  // the largest such n not beyond `distance`, then solve the linear piece above it for s.
  const double h = tick_period_;
  const double speed_step = options_.max_acceleration[i] * h;
  const double unit = speed_step * h;  // a h^2
  auto grid_distance = [unit](double n) { return unit * n * (n + 1.0) / 2.0; };
  double n = std::floor((-1.0 + std::sqrt(1.0 + 8.0 * distance / unit)) / 2.0);
  n = std::max(0.0, n);
  // The square root can round either way; settle n exactly.
  while (n > 0.0 && grid_distance(n) > distance) n -= 1.0;
  while (grid_distance(n + 1.0) <= distance) n += 1.0;
  return distance / (h * (n + 1.0)) + speed_step * n / 2.0;
}

void JointServo::Tick() {
  const double h = tick_period_;
  for (int i = 0; i < num_joints(); ++i) {
    const double error = setpoint_[i] - position_[i];
    const double speed_step = options_.max_acceleration[i] * h;
    const double braking_speed = BrakingSpeed(i, std::abs(error));
    const double desired = std::copysign(std::min(options_.max_velocity[i], braking_speed), error);
    const double velocity =
        std::clamp(desired, velocity_[i] - speed_step, velocity_[i] + speed_step);
    // The braking recursion ends with a step that covers exactly the remaining error (in
    // real numbers). Land on the setpoint then, so no rounding residue is left to creep
    // after, and no ulp of overshoot is made; a step that truly overshoots (the setpoint
    // moved behind a fast joint) is taken as it is.
    const double step = velocity * h;
    const double tolerance =
        std::max(kLandingToleranceSteps * speed_step * h,
                 kLandingToleranceEpsilons * std::numeric_limits<double>::epsilon() *
                     std::max({std::abs(position_[i]), std::abs(setpoint_[i]), 1.0}));
    velocity_[i] = velocity;
    if (step * error > 0.0 && std::abs(std::abs(step) - std::abs(error)) <= tolerance) {
      position_[i] = setpoint_[i];
    } else {
      position_[i] += step;
    }
  }
}

int JointServo::Advance(double dt) {
  // An upper bound keeps the tick count an int; no caller steps a servo for a day at once.
  constexpr double kMaxAdvance = 86400.0;  // s
  if (!std::isfinite(dt) || dt < 0.0 || dt > kMaxAdvance) {
    throw std::invalid_argument(
        "JointServo::Advance: expected a time step in [0, 86400] s, "
        "received " +
        ToString(dt));
  }
  const double total = carried_time_ + dt;
  // The small slack makes e.g. 10 steps of 1 ms run 10 ticks despite 0.001 not being exact.
  const int ticks = static_cast<int>(std::floor(total / tick_period_ + 1e-9));
  carried_time_ = std::max(0.0, total - ticks * tick_period_);
  for (int k = 0; k < ticks; ++k) Tick();
  return ticks;
}

bool JointServo::AtSetpoint() const {
  return position_ == setpoint_ && (velocity_.array() == 0.0).all();
}

}  // namespace pbvs
