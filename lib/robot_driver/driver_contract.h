#pragma once
// The driver side of the ROBOT_COMMAND / ROBOT_STATUS contract (docs/DESIGN.md "The bus
// contract", lcm_types/robot_status_t.lcm), free of LCM, the clock and the arm: what any
// driver, the robot sim's or a real arm's (docs/hardware.md "A robot driver"), decides about
// each command, and what it reports. The driver owns the arm and does what the decision says.
//
// The rules, in the words of robot_status_t:
// - Start guard: MODE_IDLE until the first command is accepted, the arm held where it
//   started; a command stamped before the driver started (start_utime) is stale, never acted
//   on: it was sent to an earlier driver, or sat in a buffer.
// - A command is *rejected* (FAULT_COMMAND_REJECTED, commands_rejected) if it has the wrong
//   joint count or a NaN / inf entry, or could not be decoded at all: never acted on.
// - A command the bus gate refused (unauthenticated, replayed, a second controller's, out
//   of the time window) is counted by kind and never moves or stops the arm.
// - A command is *stale* (FAULT_COMMAND_STALE, commands_stale) if |now - utime| exceeds
//   command_expiry_s (a command from the future means the clocks disagree) or it is older
//   than the last accepted one (reordered). An expired command also stops the arm: the
//   controller behind it is late.
// - Clamping: a target beyond the joint limits is clamped into [min + limit_margin,
//   max - limit_margin]; a target further than max_step from the measured position is
//   pulled to that distance (a jump, not the next step of a path); a feed-forward beyond
//   max_velocity is clamped to it. Acted on, FAULT_JOINT_LIMIT_CLAMPED, commands_clamped.
// - MODE_TRACKING while accepted commands keep coming; when none has arrived for
//   command_expiry_s the timeout expires (FAULT_COMMAND_STALE, commands_stale) and the arm
//   brakes to a stop where it is: MODE_HOLDING until the next accepted command.
// - MODE_FAULT while the arm itself reports a fault (a real arm's e-stop, a protocol
//   error): commands are rejected, saying why, until the arm reports it cleared.
//
// Times are the bus clock (CLOCK_REALTIME, us), the clock the controller stamps with.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "lcm_bridge/bus_types.h"
#include "robot/serial_arm.h"
#include "runtime/rate_limited_log.h"

namespace pbvs {

enum class CommandOutcome { kAccepted, kClamped, kRejected, kStale };
// Why a command that never reached HandleCommand was refused (by the bus gate).
enum class CommandRefusal { kMalformed, kUnauthenticated, kForeign, kStale };
const char* ToString(CommandOutcome outcome);

struct CommandResult {
  CommandOutcome outcome = CommandOutcome::kAccepted;
  std::string reason;  // why it was clamped, rejected or stale; empty when accepted as sent
  // What the arm is to do: move to setpoint with the feed-forward (accepted or clamped), or
  // brake to a stop where it is (an expired command). Neither: leave it alone.
  bool move = false;
  bool stop = false;
  Eigen::VectorXd setpoint;  // rad, within the limits and max_step of the measured position
  Eigen::VectorXd velocity;  // rad/s, within max_velocity; zeros if the command had none
};

struct DriverContractOptions {
  std::vector<DhJoint> joints;     // names, limits and max_velocity (the robot config's)
  double command_expiry_s = 0.1;   // s, > 0
  double limit_margin = 0.0;       // rad, >= 0 and below half of every joint's range
  // rad per joint; empty = derived, v_max T + v_max^2 / (2 a_max) with T = command_expiry_s:
  // at full speed the arm covers v T before the next command must arrive and needs
  // v^2 / 2a to stop, so a target further away is no step of a path the arm can follow.
  Eigen::VectorXd max_step;
  Eigen::VectorXd max_acceleration;  // rad/s^2 per joint, > 0 (for the derived max_step)
  int64_t start_utime = 0;  // us, bus clock; commands stamped before it are stale (0: none)

  // Throws std::invalid_argument ("...: expected X, received Y") for a value out of range.
  void Validate() const;
  // max_step, derived where empty.
  Eigen::VectorXd MaxStep() const;
};

class DriverContract {
 public:
  // log receives lines about refused and clamped commands and mode changes, at most one
  // per second per reason (repeats are counted in the next line).
  explicit DriverContract(const DriverContractOptions& options, RateLimitedLog::Sink log = {});

  // Decides about one decoded ROBOT_COMMAND received at now_utime, the arm measured at
  // measured_position. Never throws on bad content: that is counted and reported.
  CommandResult HandleCommand(const RobotCommand& command, const Eigen::VectorXd& measured_position,
                              int64_t now_utime);
  // Counts a ROBOT_COMMAND the bus refused before HandleCommand (reason: the gate's or the
  // translator's message). Never moves or stops the arm.
  CommandResult RefuseCommand(CommandRefusal kind, const std::string& reason, int64_t now_utime);
  // The controller whose commands are followed changed (its auth_t.source): reported on
  // ROBOT_STATUS, and the previous stream's stamps no longer order the new one's.
  void SetCommandSource(const std::string& source);
  // A refusal that stands before any command arrives (no bus key), for last_refusal.
  void SetStandingRefusal(const std::string& reason) { last_refusal_ = reason; }

  // Checks the command timeout at now_utime. True when it expired now: brake the arm to a
  // stop where it is (the mode is HOLDING from here).
  bool CheckTimeout(int64_t now_utime);

  // The arm reports a fault (reason in words) or that it cleared. While faulted, commands
  // are rejected and the mode is FAULT; once cleared the mode is HOLDING (IDLE if no
  // command was ever accepted) until the next accepted command.
  void SetArmFault(const std::string& reason, int64_t now_utime);
  void ClearArmFault(int64_t now_utime);

  // ROBOT_STATUS: the joints as read, the setpoint the arm holds or tracks, and the mode,
  // counters and fault flags raised since the previous Status() (which this clears).
  RobotStatus Status(const JointState& joints, const Eigen::VectorXd& commanded_position);

  int num_joints() const { return static_cast<int>(options_.joints.size()); }
  RobotMode mode() const { return mode_; }
  int64_t ExpiryUtime() const;
  const DriverContractOptions& options() const { return options_; }

 private:
  CommandResult Reject(const std::string& key, const std::string& reason, int64_t now_utime);
  CommandResult RefuseStale(const std::string& key, const std::string& reason, bool stop,
                            int64_t now_utime);
  // Brakes to a stop (MODE_HOLDING), unless no command was ever accepted: true if the arm
  // is to stop.
  bool Hold();

  DriverContractOptions options_;
  Eigen::VectorXd max_step_;
  RateLimitedLog log_;
  RobotMode mode_ = RobotMode::kIdle;
  bool ever_accepted_ = false;
  std::string arm_fault_;
  int32_t fault_flags_ = kRobotFaultNone;  // since the previous Status()
  int64_t commands_received_ = 0;
  int64_t commands_rejected_ = 0;
  int64_t commands_clamped_ = 0;
  int64_t commands_stale_ = 0;
  int64_t last_command_utime_ = 0;  // us; 0 until a command is accepted
  int64_t order_utime_ = 0;         // us; later commands of the stream may not be older
  int64_t commands_unauthenticated_ = 0;
  int64_t commands_foreign_ = 0;
  std::string command_source_;
  std::string last_refusal_;
};

}  // namespace pbvs
