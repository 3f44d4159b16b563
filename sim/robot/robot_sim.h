#pragma once
// The simulated arm and its controller, free of LCM: what a CRS-style driver does with
// ROBOT_COMMAND and what it reports on ROBOT_STATUS, so that pbvs_robot_sim and a real
// driver are interchangeable on the bus (DESIGN.md "Processes").
//
// Behaviour, in the words of robot_status_t:
// - MODE_IDLE until the first command is accepted, holding the start position (home).
// - A command is *rejected* (never acted on, FAULT_COMMAND_REJECTED, commands_rejected) if
//   it has the wrong joint count or a NaN / inf entry, or could not be decoded at all.
// - A command the bus gate refused as unauthenticated or replayed (no key, bad MAC, an old
//   sequence number; FAULT_COMMAND_UNAUTHENTICATED, commands_unauthenticated) or as a second
//   controller's (FAULT_SECOND_PUBLISHER, commands_foreign) is never acted on and changes
//   nothing but those counters and last_refusal: such a message cannot move or stop the arm.
// - A command is *stale* (not acted on, FAULT_COMMAND_STALE, commands_stale) if its age
//   now - utime exceeds command_expiry_s (either way: a command from the future means the
//   clocks disagree), or if it is older than the last accepted command (superseded, e.g.
//   reordered on the network). An expired command also stops the arm.
// - A command beyond the joint limits is *clamped* into [min + limit_margin,
//   max - limit_margin] and acted on (FAULT_JOINT_LIMIT_CLAMPED, commands_clamped).
// - MODE_TRACKING while accepted commands keep coming; when none has arrived for
//   command_expiry_s the command timeout expires (FAULT_COMMAND_STALE, commands_stale), the
//   arm brakes to a stop where it is and the mode becomes MODE_HOLDING.
// The command's velocity feed-forward is checked but not used: the servo tracks positions,
// as an arm controller does in joint-position mode.
//
// Times: now_utime arguments are the bus clock (CLOCK_REALTIME, us), the same clock the
// controller stamps its commands with.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>

#include "config/robot_config.h"
#include "lcm_bridge/bus_types.h"
#include "robot/encoder_model.h"
#include "robot/joint_servo.h"
#include "robot/rate_limited_log.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct RobotSimOptions {
  RobotConfig robot;                // limits, max_velocity, home, encoder_resolution
  Eigen::VectorXd start_position;   // rad; empty = robot.home_position
  double servo_rate_hz = 1000.0;    // servo ticks per second, >= 1000
  double max_acceleration = 5.0;    // rad/s^2, every joint
  double command_expiry_s = 0.1;    // s, > 0
  double limit_margin = 0.0;        // rad, >= 0 and below half of every joint's range
  double encoder_noise_std = 0.0;   // rad
  uint64_t seed = 0;                // of the encoder noise
  double velocity_filter_s = 0.01;  // s, time constant of the encoder velocity estimate

  // The start position actually used.
  const Eigen::VectorXd& StartPosition() const;
  // Throws std::invalid_argument ("...: expected X, received Y") for any value out of range
  // (including a start position outside the joint limits).
  void Validate() const;
};

enum class CommandOutcome { kAccepted, kClamped, kRejected, kStale };
// Why a command that never reached HandleCommand was refused (by the bus gate).
enum class CommandRefusal { kMalformed, kUnauthenticated, kForeign, kStale };
const char* ToString(CommandOutcome outcome);

struct CommandResult {
  CommandOutcome outcome = CommandOutcome::kAccepted;
  std::string reason;  // why it was clamped, rejected or stale; empty when accepted as sent
};

class RobotSim {
 public:
  // log receives human-readable lines about rejected, stale and clamped commands and mode
  // changes, at most one per second per reason (repeats are counted in the next line).
  explicit RobotSim(const RobotSimOptions& options,
                    RateLimitedLog::Sink log = RateLimitedLog::Sink());

  // Applies (or refuses) one ROBOT_COMMAND received at now_utime. Never throws on bad
  // content: that is counted and reported in the result and on ROBOT_STATUS.
  CommandResult HandleCommand(const RobotCommand& command, int64_t now_utime);
  // Counts a ROBOT_COMMAND the bus refused before HandleCommand (reason: the gate's or the
  // translator's message) as received and refused by kind. Never moves or stops the arm.
  CommandResult RefuseCommand(CommandRefusal kind, const std::string& reason, int64_t now_utime);
  // The controller whose commands are followed changed (its auth_t.source): reported on
  // ROBOT_STATUS, and the previous stream's stamps no longer order the new one's.
  void SetCommandSource(const std::string& source);
  // A refusal that stands before any command arrives (no bus key), for last_refusal.
  void SetStandingRefusal(const std::string& reason) { last_refusal_ = reason; }

  // Advances the servo by dt >= 0 s in whole servo ticks (the remainder carries over), then
  // checks the command timeout against now_utime, the bus time at the end of the step.
  void Step(double dt, int64_t now_utime);

  // Reads the encoders at now_utime and reports them. Not const: the encoders' velocity
  // estimate advances, and fault_flags are those raised since the previous Status().
  RobotStatus Status(int64_t now_utime);
  // The true joint angles (SIM_ROBOT_TRUTH), stamped now_utime.
  SimRobotTruth Truth(int64_t now_utime) const;

  int num_joints() const { return arm_.num_joints(); }
  RobotMode mode() const { return mode_; }
  const Eigen::VectorXd& position() const { return servo_.position(); }            // rad, true
  const Eigen::VectorXd& velocity() const { return servo_.velocity(); }            // rad/s, true
  const Eigen::VectorXd& commanded_position() const { return servo_.setpoint(); }  // rad
  const RobotSimOptions& options() const { return options_; }

 private:
  CommandResult Reject(const std::string& key, const std::string& reason, int64_t now_utime);
  CommandResult RefuseStale(const std::string& key, const std::string& reason, bool stop,
                            int64_t now_utime);
  // Brakes to a stop and holds there (MODE_HOLDING), unless no command was ever accepted.
  void Hold();
  int64_t ExpiryUtime() const;

  RobotSimOptions options_;
  SerialArm arm_;
  JointServo servo_;
  EncoderModel encoder_;
  RateLimitedLog log_;
  RobotMode mode_ = RobotMode::kIdle;
  int32_t fault_flags_ = kRobotFaultNone;  // since the previous Status()
  int64_t commands_received_ = 0;
  int64_t commands_rejected_ = 0;
  int64_t commands_clamped_ = 0;
  int64_t commands_stale_ = 0;
  int64_t last_command_utime_ = 0;  // us; 0 until a command is accepted
  int64_t commands_unauthenticated_ = 0;
  int64_t commands_foreign_ = 0;
  std::string command_source_;
  std::string last_refusal_;
};

}  // namespace pbvs
