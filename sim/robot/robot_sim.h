#pragma once
// The simulated arm and its controller, free of LCM: what a CRS-style driver does with
// ROBOT_COMMAND and what it reports on ROBOT_STATUS, so that pbvs_robot_sim and a real
// driver are interchangeable on the bus (docs/DESIGN.md "Processes").
//
// What it does with each command, and what it reports, is the driver kit's contract
// (robot_driver/driver_contract.h), which a real driver shares: start guard, rejection,
// expiry into HOLD, clamping to the joint and step limits, counters. The sim adds the arm:
// a joint servo and its encoders. The command's velocity feed-forward is checked but not
// used: the servo tracks positions, as an arm controller does in joint-position mode.
//
// Times: now_utime arguments are the bus clock (CLOCK_REALTIME, us), the same clock the
// controller stamps its commands with.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>

#include "config/robot_config.h"
#include "lcm_bridge/bus_types.h"
#include "sim/robot/encoder_model.h"
#include "sim/robot/joint_servo.h"
#include "robot/serial_arm.h"
#include "robot_driver/driver_bus.h"
#include "robot_driver/driver_contract.h"
#include "runtime/rate_limited_log.h"

namespace pbvs {

struct RobotSimOptions {
  RobotConfig robot;                // limits, max_velocity, home, encoder_resolution
  Eigen::VectorXd start_position;   // rad; empty = robot.home_position
  double servo_rate_hz = 1000.0;    // servo ticks per second, >= 1000
  double max_acceleration = 5.0;    // rad/s^2, every joint
  double command_expiry_s = 0.1;    // s, > 0
  double limit_margin = 0.0;        // rad, >= 0 and below half of every joint's range
  Eigen::VectorXd max_step;         // rad per joint; empty = derived (DriverContractOptions)
  double encoder_noise_std = 0.0;   // rad
  uint64_t seed = 0;                // of the encoder noise
  double velocity_filter_s = 0.01;  // s, time constant of the encoder velocity estimate

  // The start position actually used.
  const Eigen::VectorXd& StartPosition() const;
  // Throws std::invalid_argument ("...: expected X, received Y") for any value out of range
  // (including a start position outside the joint limits).
  void Validate() const;
};

// The contract's options for this sim (limits, expiry, margin, step) and start time.
DriverContractOptions MakeContractOptions(const RobotSimOptions& options, int64_t start_utime);
// The servo's and the encoders' options of the sim (also the arm emulator's arm).
JointServoOptions MakeServoOptions(const RobotSimOptions& options);
EncoderModelOptions MakeEncoderOptions(const RobotSimOptions& options);

class RobotSim : public CommandHandler {
 public:
  // log receives human-readable lines about rejected, stale and clamped commands and mode
  // changes, at most one per second per reason (repeats are counted in the next line).
  // start_utime: the bus time the driver started (the start guard); 0 = no guard.
  explicit RobotSim(const RobotSimOptions& options,
                    RateLimitedLog::Sink log = RateLimitedLog::Sink(), int64_t start_utime = 0);

  // Applies (or refuses) one ROBOT_COMMAND received at now_utime. Never throws on bad
  // content: that is counted and reported in the result and on ROBOT_STATUS.
  CommandResult HandleCommand(const RobotCommand& command, int64_t now_utime) override;
  // Counts a ROBOT_COMMAND the bus refused before HandleCommand (reason: the gate's or the
  // translator's message) as received and refused by kind. Never moves or stops the arm.
  CommandResult RefuseCommand(CommandRefusal kind, const std::string& reason,
                              int64_t now_utime) override;
  // The controller whose commands are followed changed (its auth_t.source): reported on
  // ROBOT_STATUS, and the previous stream's stamps no longer order the new one's.
  void SetCommandSource(const std::string& source) override {
    contract_.SetCommandSource(source);
  }
  // A refusal that stands before any command arrives (no bus key), for last_refusal.
  void SetStandingRefusal(const std::string& reason) override {
    contract_.SetStandingRefusal(reason);
  }

  // Advances the servo by dt >= 0 s in whole servo ticks (the remainder carries over), then
  // checks the command timeout against now_utime, the bus time at the end of the step.
  void Step(double dt, int64_t now_utime);

  // Reads the encoders at now_utime and reports them. Not const: the encoders' velocity
  // estimate advances, and fault_flags are those raised since the previous Status().
  RobotStatus Status(int64_t now_utime);
  // The true joint angles (SIM_ROBOT_TRUTH), stamped now_utime.
  SimRobotTruth Truth(int64_t now_utime) const;

  int num_joints() const { return arm_.num_joints(); }
  RobotMode mode() const override { return contract_.mode(); }
  const Eigen::VectorXd& position() const { return servo_.position(); }            // rad, true
  const Eigen::VectorXd& velocity() const { return servo_.velocity(); }            // rad/s, true
  const Eigen::VectorXd& commanded_position() const { return servo_.setpoint(); }  // rad
  const RobotSimOptions& options() const { return options_; }

 private:
  RobotSimOptions options_;
  SerialArm arm_;
  JointServo servo_;
  EncoderModel encoder_;
  DriverContract contract_;
};

}  // namespace pbvs
