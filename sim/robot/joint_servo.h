#pragma once
// The joint position servo of the simulated arm: each joint tracks its setpoint as fast as
// its velocity and acceleration limits allow, in fixed ticks of 1 / rate_hz (>= 1 kHz, the
// order of an industrial joint servo loop), and comes to rest exactly on the setpoint.
//
// Per tick h and joint (semi-implicit Euler, v then q):
//   v_k+1 = clamp(v_desired, v_k - a h, v_k + a h),   q_k+1 = q_k + v_k+1 h,
//   v_desired = sign(e) min(v_max, v_brake(|e|)),       e = setpoint - q_k,
// where v_brake(d) is the largest speed from which the *discrete* braking sequence
// v, v - a h, v - 2 a h, ... covers exactly d (see joint_servo.cpp). Because v_brake is exact
// for the discretisation, the joint decelerates at the limit and its last step lands on the
// setpoint: no overshoot, no chatter, bit-for-bit deterministic.

#include <Eigen/Core>

namespace pbvs {

struct JointServoOptions {
  Eigen::VectorXd max_velocity;      // rad/s per joint, > 0
  Eigen::VectorXd max_acceleration;  // rad/s^2 per joint, > 0
  double rate_hz = 1000.0;           // servo ticks per second, >= 1000

  // Throws std::invalid_argument ("...: expected X, received Y") unless both vectors have
  // num_joints finite entries > 0 and rate_hz is finite and >= 1000.
  void Validate(int num_joints) const;
};

class JointServo {
 public:
  // Starts at rest at initial_position (rad), which is also the first setpoint.
  JointServo(const JointServoOptions& options, const Eigen::VectorXd& initial_position);

  int num_joints() const { return static_cast<int>(position_.size()); }
  double tick_period() const { return tick_period_; }  // s

  // The position to track (rad). Throws std::invalid_argument on a wrong size or a
  // non-finite entry (the caller validates bus input; this guards against library misuse).
  void SetSetpoint(const Eigen::VectorXd& setpoint);
  // Brings every joint to rest as soon as its acceleration limit allows: the setpoint
  // becomes the point where maximal braking from the current velocity ends.
  void Stop();

  // One servo tick of tick_period().
  void Tick();
  // Advances dt >= 0 seconds in whole ticks; the remainder is carried to the next call, so
  // many small calls add up to the same ticks as one big one. Returns the ticks run.
  int Advance(double dt);

  const Eigen::VectorXd& position() const { return position_; }  // rad, true
  const Eigen::VectorXd& velocity() const { return velocity_; }  // rad/s, true
  const Eigen::VectorXd& setpoint() const { return setpoint_; }  // rad
  // True when every joint rests exactly on its setpoint.
  bool AtSetpoint() const;

 private:
  // Largest speed (rad/s, >= 0) from which joint i's discrete braking covers `distance`.
  double BrakingSpeed(int i, double distance) const;
  // Distance (rad) covered while braking at the limit from speed (rad/s, >= 0) to rest,
  // counting the tick that moves at `speed`.
  double BrakingDistance(int i, double speed) const;

  JointServoOptions options_;
  double tick_period_ = 0.0;   // s
  double carried_time_ = 0.0;  // s, < tick_period_
  Eigen::VectorXd position_;
  Eigen::VectorXd velocity_;
  Eigen::VectorXd setpoint_;
};

}  // namespace pbvs
