#pragma once
// The simulated arm behind a wire: the robot sim's joint servo and encoders answering the
// arm driver template's protocol (robot_driver/arm_protocol.h) line by line, as an arm's
// controller would. pbvs_arm_emulator serves it on TCP or a pseudo-terminal, so the
// template (pbvs_arm_driver) is tested through its real transport and protocol layers.
// Free of sockets and the clock: the caller advances time and hands over lines.

#include <string>

#include "sim/robot/encoder_model.h"
#include "sim/robot/joint_servo.h"
#include "sim/robot/robot_sim.h"

namespace pbvs {

class ArmEmulator {
 public:
  // The servo, limits and encoders of the robot sim's options (its contract is not used:
  // the contract is the driver's job).
  explicit ArmEmulator(const RobotSimOptions& options);

  // The reply to one request line, never throwing: a malformed request gets "ERR <why>".
  std::string Handle(const std::string& line, int64_t now_utime);
  void Advance(double dt) { servo_.Advance(dt); }
  // A fault the controller reports (an e-stop) until cleared with "".
  void SetFault(const std::string& reason) { fault_ = reason; }

  const Eigen::VectorXd& position() const { return servo_.position(); }
  const Eigen::VectorXd& setpoint() const { return servo_.setpoint(); }
  int64_t requests() const { return requests_; }
  int64_t errors() const { return errors_; }

 private:
  RobotSimOptions options_;
  JointServo servo_;
  EncoderModel encoder_;
  std::string fault_;
  int64_t requests_ = 0;
  int64_t errors_ = 0;
};

}  // namespace pbvs
