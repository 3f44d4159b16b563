#pragma once
// What pbvs_driver_check does to a driver, and what it saw, free of LCM, processes and the
// clock (app/driver_check_main.cpp moves the bytes and the time). The plan is a fixed script
// of phases, timed from the driver's first ROBOT_STATUS; each phase sends the commands a
// rule needs and the trace keeps every status, health message and command with its phase,
// for the rules (robot_driver/driver_check_rules.h). docs/hardware.md "pbvs_driver_check".
//
// Phases, after the first status (durations in DriverCheckOptions):
//   idle         no command: the driver must stay IDLE where it started
//   start_guard  one command stamped at the launch, before the driver started
//   nan          one fresh command with a NaN angle
//   wrong_size   one fresh command one joint short, then one a joint long
//   move         fresh commands at command_rate_hz to a step of move_rad on the tested joint
//   clamp        fresh commands beyond that joint's limit
//   back         fresh commands to the move target again
//   stale        commands aged stale_age_s to a further target: never acted on, HOLD
//   resume       fresh commands to the move target
//   silence      no command: HOLD within the expiry
//   sigint       SIGINT to the driver: a clean exit within sigint_timeout_s

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lcm_bridge/bus_types.h"
#include "pbvs/robot_command_t.hpp"
#include "robot/serial_arm.h"

namespace pbvs {

struct DriverCheckOptions {
  std::vector<DhJoint> joints;       // the robot config's: count, names, limits, speeds
  double command_expiry_s = 0.1;     // s, the expiry the driver must honour (> 0)
  double command_rate_hz = 50.0;     // Hz, fresh commands in the streaming phases (> 0)
  double min_status_rate_hz = 50.0;  // Hz, ROBOT_STATUS at least this often (> 0)
  double max_stamp_age_s = 0.05;     // s, receipt - utime of any ROBOT_STATUS (> 0)
  double max_stamp_error_s = 0.002;  // s, 90th percentile of the stamp error in motion (> 0)
  double health_period_s = 1.0;      // s, the bus contract's PBVS_HEALTH period (> 0)
  // s beyond the expiry a HOLD may take to show: the status period and scheduling (>= 0).
  double hold_allowance_s = 0.03;
  int joint = 0;                     // the joint moved, in [0, joints)
  double move_rad = 0.3;             // rad, the step of the move phase (> 0)
  double startup_timeout_s = 10.0;   // s, launch to the first ROBOT_STATUS (> 0)
  double sigint_timeout_s = 2.0;     // s, SIGINT to exit (> 0)
  double stale_age_s = 0.3;          // s, > command_expiry_s (the gate's own window is 1 s)
  // Phase durations, s (> 0).
  double idle_s = 1.0, guard_s = 0.4, nan_s = 0.3, wrong_size_s = 0.6, move_s = 1.5,
         clamp_s = 0.3, back_s = 1.2, stale_s = 0.5, resume_s = 0.5, silence_s = 1.0;

  // Throws std::invalid_argument ("...: expected X, received Y") for a value out of range.
  void Validate() const;
};

enum class CheckPhase {
  kWaitFirst, kIdle, kStartGuard, kNan, kWrongSize, kMove, kClamp, kBack, kStale, kResume,
  kSilence, kSigint, kDone
};
const char* ToString(CheckPhase phase);

struct StatusSample {
  int64_t receipt_utime = 0;  // us, the check's bus clock when it arrived
  CheckPhase phase = CheckPhase::kWaitFirst;
  RobotStatus status;
};

struct SentCommand {
  int64_t send_utime = 0;  // us
  CheckPhase phase = CheckPhase::kWaitFirst;
  robot_command_t message;  // as published (before signing)
};

struct DriverTrace {
  int64_t launch_utime = 0;  // us, just before the driver was started
  std::vector<StatusSample> statuses;     // admitted and decoded, in arrival order
  std::vector<std::string> status_refusals;  // ROBOT_STATUS the bus gate or decoder refused
  std::vector<int64_t> health_utimes;     // receipt times of the driver's PBVS_HEALTH
  std::vector<SentCommand> commands;
  std::vector<std::pair<CheckPhase, int64_t>> phase_starts;  // us
  int64_t sigint_utime = 0;      // us, 0 if never sent
  bool exited = false;
  int64_t exit_utime = 0;        // us
  CheckPhase exit_phase = CheckPhase::kWaitFirst;
  std::string exit_status;       // "exit code 0", "killed by signal 9", ...
  bool exit_clean = false;       // exit code 0
  Eigen::VectorXd start_position;  // rad, the first status's
  Eigen::VectorXd move_target;     // rad
  Eigen::VectorXd stale_target;    // rad
  Eigen::VectorXd clamp_target;    // rad, beyond the limit
};

class DriverCheckPlan {
 public:
  // launch_utime: the bus time just before the driver was started.
  DriverCheckPlan(const DriverCheckOptions& options, int64_t launch_utime);

  // A ROBOT_STATUS admitted and decoded at receipt_utime; the first one starts the script.
  void OnStatus(const RobotStatus& status, int64_t receipt_utime);
  void OnStatusRefused(const std::string& reason) { trace_.status_refusals.push_back(reason); }
  void OnHealth(int64_t receipt_utime) { trace_.health_utimes.push_back(receipt_utime); }
  // The driver process ended (status in words, clean = exit code 0).
  void OnExit(const std::string& status, bool clean, int64_t now_utime);

  // Advances the script to now_utime: the commands to publish now (stamped as they are to
  // go out, in order), and whether SIGINT is due. Call often (every few ms).
  std::vector<robot_command_t> Advance(int64_t now_utime);
  bool sigint_due() const { return phase_ == CheckPhase::kSigint && trace_.sigint_utime == 0; }
  void OnSigintSent(int64_t now_utime) { trace_.sigint_utime = now_utime; }

  // Finished: the script ran out, the driver exited, or it never spoke.
  bool done() const { return phase_ == CheckPhase::kDone; }
  CheckPhase phase() const { return phase_; }
  // One line per phase change for the progress output ("" if none since the last call).
  std::string TakeProgress();
  const DriverTrace& trace() const { return trace_; }
  const DriverCheckOptions& options() const { return options_; }

 private:
  void Enter(CheckPhase phase, int64_t now_utime);
  robot_command_t Command(const Eigen::VectorXd& q, int64_t stamp_utime) const;
  // Whether a streaming phase owes a command at now_utime.
  bool StreamDue(int64_t now_utime);

  DriverCheckOptions options_;
  DriverTrace trace_;
  CheckPhase phase_ = CheckPhase::kWaitFirst;
  int64_t phase_start_utime_ = 0;
  int64_t phase_end_utime_ = 0;
  int64_t next_stream_utime_ = 0;
  int sent_in_phase_ = 0;
  std::string progress_;
};

}  // namespace pbvs
