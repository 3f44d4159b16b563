#include "control/pbvs_controller.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "control/joint_safety.h"

namespace pbvs {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;
// Longest excitation time step taken from one Tick to the next: a stalled process must not
// make the excitation jump ahead on the ellipse.
constexpr double kMaxExcitationStep = 0.1;  // s

double Seconds(int64_t utime) { return 1e-6 * static_cast<double>(utime); }

std::string Fixed(double value, int digits) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

bool IsRigid(const Pose& X) {
  if (!X.matrix().allFinite()) return false;
  try {
    CheckRotation(X.linear(), "pose");
  } catch (const std::invalid_argument&) {
    return false;
  }
  return true;
}

void Require(bool ok, const char* field, const std::string& expected, double received) {
  if (ok) return;
  std::ostringstream msg;
  msg << "PBVS controller " << field << ": expected " << expected << ", received " << received;
  throw std::invalid_argument(msg.str());
}

}  // namespace

void PbvsControllerOptions::Validate() const {
  if (!X_EO_desired.matrix().allFinite()) {
    throw std::invalid_argument(
        "PBVS controller X_EO_desired: expected finite numbers, received NaN or infinity");
  }
  CheckRotation(X_EO_desired.linear(), "PBVS controller X_EO_desired rotation");
  gain.Validate();
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  Require(positive(converged_translation), "converged_translation", "a number > 0 m",
          converged_translation);
  Require(positive(converged_rotation), "converged_rotation", "a number > 0 rad",
          converged_rotation);
  Require(converged_samples >= 1, "converged_samples", "an integer >= 1", converged_samples);
  Require(positive(pose_timeout), "pose_timeout", "a number > 0 s", pose_timeout);
  Require(positive(robot_status_timeout), "robot_status_timeout", "a number > 0 s",
          robot_status_timeout);
  Require(positive(command_keepalive), "command_keepalive", "a number > 0 s",
          command_keepalive);
  Require(positive(nominal_pose_period), "nominal_pose_period", "a number > 0 s",
          nominal_pose_period);
  Require(std::isfinite(max_pose_period) && max_pose_period >= nominal_pose_period,
          "max_pose_period", "a number >= nominal_pose_period (" +
          std::to_string(nominal_pose_period) + " s)", max_pose_period);
  Require(velocity_limit_factor > 0.0 && velocity_limit_factor <= 1.0, "velocity_limit_factor",
          "a number in (0, 1]", velocity_limit_factor);
  Require(std::isfinite(position_limit_margin) && position_limit_margin >= 0.0,
          "position_limit_margin", "a number >= 0 rad", position_limit_margin);
  Require(std::isfinite(command_base_tolerance) && command_base_tolerance >= 0.0,
          "command_base_tolerance", "a number >= 0 rad", command_base_tolerance);
  excitation.Validate();
  Require(model_convergence.min_updates >= 0, "model_convergence.min_updates",
          "an integer >= 0", model_convergence.min_updates);
  Require(model_convergence.use_converged_flag || model_convergence.min_updates > 0,
          "model_convergence", "use_converged_flag or min_updates > 0 (else excitation never "
          "ends)", model_convergence.min_updates);
  reachability.Validate();
  Require(positive(reach_recheck_period), "reach_recheck_period", "a number > 0 s",
          reach_recheck_period);
}

PbvsController::PbvsController(const SerialArmOptions& arm, const Pose& X_EC,
                               const JointVector& home_position,
                               const PbvsControllerOptions& options)
    : arm_(arm), X_EC_(X_EC), home_position_(home_position), options_(options),
      law_(options.gain) {
  options_.Validate();
  if (!IsRigid(X_EC_)) {
    throw std::invalid_argument("PBVS controller X_EC: expected a finite rigid pose");
  }
  arm_.ForwardKinematics(home_position_);  // checks its size and finiteness
  if (options_.excite) {
    CheckExcitationFeasible(arm_, X_EC_, options_.excitation, home_position_,
                            options_.velocity_limit_factor, options_.position_limit_margin);
  }
  startup_check_ = CheckDesiredPoseSanity(arm_, X_EC_, options_.X_EO_desired,
                                          options_.reachability);
}

// ---- inputs ----

void PbvsController::OnRobotStatus(const RobotStatus& status) {
  std::ostringstream reason;
  const Eigen::VectorXd& q = status.joints.position;
  if (q.size() != arm_.num_joints()) {
    reason << "ROBOT_STATUS has " << q.size() << " joints, expected " << arm_.num_joints();
  } else if (!q.allFinite()) {
    reason << "ROBOT_STATUS joint positions not finite";
  } else if (status.joints.utime <= 0) {
    reason << "ROBOT_STATUS utime " << status.joints.utime << ", expected > 0";
  } else if (robot_status_ && status.joints.utime < robot_status_->joints.utime) {
    // Reordered on the network: the newer reading stays.
    return;
  } else {
    robot_status_ = status;
    robot_status_invalid_.clear();
    return;
  }
  RejectRobotStatus(reason.str());
}

void PbvsController::RejectRobotStatus(const std::string& reason) {
  robot_status_invalid_ = reason.empty() ? "ROBOT_STATUS rejected" : reason;
}

void PbvsController::OnModel(const ModelEstimate& model) { model_ = model; }

void PbvsController::RejectPose(const std::string& reason) {
  pose_invalid_ = reason.empty() ? "TARGET_POSE rejected" : reason;
}

ControllerOutput PbvsController::OnPose(const PoseEstimate& pose, int64_t now_utime) {
  ControllerOutput out;
  std::string robot_reason;
  // Without a fresh joint reading the pose cannot be turned into a command: ignore it.
  if (RobotFresh(now_utime, &robot_reason)) {
    if (!IsRigid(pose.X_EO)) {
      RejectPose("TARGET_POSE X_EO is not a finite rigid pose (NaN, infinity or not a rotation)");
    } else if (pose_ && pose.utime < pose_->utime) {
      // Reordered: keep the newer estimate.
    } else {
      pose_ = pose;
      pose_invalid_.clear();
    }
  }
  Update(now_utime, &out);
  if (mode_ == ServoMode::kServo) {
    Emit(ServoCommand(now_utime, &out), &out);
  } else if (mode_ == ServoMode::kHold || mode_ == ServoMode::kConverged) {
    Emit(HoldCommand(now_utime), &out);
  }
  FillStatus(now_utime, &out);
  return out;
}

ControllerOutput PbvsController::Tick(int64_t now_utime) {
  ControllerOutput out;
  Update(now_utime, &out);
  switch (mode_) {
    case ServoMode::kExcite:
      Emit(ExciteCommand(now_utime, &out), &out);
      break;
    case ServoMode::kHold:
    case ServoMode::kConverged:
      Emit(HoldCommand(now_utime), &out);
      break;
    case ServoMode::kServo:  // commanded on every pose; this only bridges pauses
      Emit(KeepAliveCommand(now_utime), &out);
      break;
    case ServoMode::kWait:
      break;
  }
  FillStatus(now_utime, &out);
  return out;
}

// ---- health ----

bool PbvsController::RobotFresh(int64_t now_utime, std::string* reason) const {
  std::ostringstream why;
  if (!robot_status_invalid_.empty()) {
    why << robot_status_invalid_;
  } else if (!robot_status_) {
    why << "no ROBOT_STATUS yet";
  } else {
    const double age = Seconds(now_utime - robot_status_->joints.utime);
    if (std::abs(age) <= options_.robot_status_timeout) return true;
    why << "ROBOT_STATUS stale: age " << Fixed(age, 3) << " s, expected at most "
        << options_.robot_status_timeout << " s";
  }
  *reason = why.str();
  return false;
}

PbvsController::Health PbvsController::Assess(int64_t now_utime,
                                               bool allow_initialising) const {
  Health health;
  if (!RobotFresh(now_utime, &health.reason)) return health;
  std::ostringstream why;
  if (!pose_invalid_.empty()) {
    why << pose_invalid_;
  } else if (!pose_) {
    why << "no TARGET_POSE yet";
  } else if (pose_->status != PoseEstimateStatus::kTracking &&
             !(allow_initialising && pose_->status == PoseEstimateStatus::kInitialising)) {
    why << "TARGET_POSE status " << ToString(pose_->status) << ", expected TRACKING"
        << (allow_initialising ? " or INITIALISING" : "");
  } else {
    // The pose's utime is its image's exposure; compare it with the freshest clock we have.
    const int64_t reference = std::max(now_utime, robot_status_->joints.utime);
    const double age = Seconds(reference - pose_->utime);
    if (std::abs(age) <= options_.pose_timeout) {
      health.ok = true;
      return health;
    }
    why << "TARGET_POSE stale: age " << Fixed(age, 3) << " s, expected at most "
        << options_.pose_timeout << " s";
  }
  health.reason = why.str();
  return health;
}

bool PbvsController::ModelConverged() const {
  if (!model_) return false;
  const ModelConvergenceOptions& c = options_.model_convergence;
  return (c.use_converged_flag && model_->converged) ||
         (c.min_updates > 0 && model_->update_count >= c.min_updates);
}

std::string PbvsController::ModelSummary() const {
  std::ostringstream text;
  if (!model_) {
    text << "no TARGET_MODEL yet";
  } else {
    text << "model update_count " << model_->update_count << ", converged "
         << (model_->converged ? "yes" : "no");
  }
  return text.str();
}

// ---- modes ----

void PbvsController::EnterMode(ServoMode mode, const std::string& why,
                               ControllerOutput* out) {
  if (mode == mode_) return;
  out->events.push_back(std::string(ToString(mode_)) + " -> " + ToString(mode) +
                        (why.empty() ? "" : ": " + why));
  mode_ = mode;
}

void PbvsController::EnterHold(const std::string& reason, ControllerOutput* out) {
  if (mode_ != ServoMode::kHold) {
    resume_mode_ = mode_;
    // Hold where the arm was last sent (it is at most one step ahead of the measurement);
    // without a command yet, where it was last measured.
    if (q_last_command_) {
      q_hold_ = q_last_command_;
    } else if (robot_status_ && robot_status_invalid_.empty()) {
      q_hold_ = arm_.ClampToLimits(robot_status_->joints.position,
                                   options_.position_limit_margin);
    } else {
      q_hold_.reset();
    }
  }
  hold_reason_ = reason;
  EnterMode(ServoMode::kHold, reason, out);
}

void PbvsController::StartExcitation(int64_t now_utime, ControllerOutput* out) {
  const JointVector& q = robot_status_->joints.position;
  std::string error;
  // From the measured joints first; from home if the IK cannot start there (another branch).
  for (const JointVector& seed : {q, home_position_}) {
    try {
      excitation_.emplace(arm_, X_EC_, options_.excitation, q, options_.velocity_limit_factor,
                          seed);
      break;
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  }
  if (!excitation_) {
    EnterHold("cannot start the excitation: " + error, out);
    resume_mode_ = ServoMode::kExcite;
    return;
  }
  excitation_time_ = 0.0;
  excitation_clock_utime_ = now_utime;
  std::ostringstream why;
  why << "robot and target pose fresh; exciting until the model converges ("
      << ModelSummary() << "); approach " << Fixed(excitation_->approach_duration(), 2) << " s";
  EnterMode(ServoMode::kExcite, why.str(), out);
}

void PbvsController::TryStartServo(int64_t now_utime, ControllerOutput* out) {
  if (reach_checked_ && !servo_verified_ &&
      Seconds(now_utime - last_reach_check_utime_) < options_.reach_recheck_period) {
    hold_reason_ = "refusing to servo: " + reach_message_;  // refused recently
    return;
  }
  reach_checked_ = true;
  last_reach_check_utime_ = now_utime;
  const JointVector& q = robot_status_->joints.position;
  // Where the estimate puts the target: X_BO = X_BE(q) * X_EO.
  const Pose X_BO = arm_.ForwardKinematics(q) * pose_->X_EO;
  const ReachabilityResult reach = CheckDesiredPoseReachable(
      arm_, X_BO, options_.X_EO_desired, {q, home_position_}, options_.reachability);
  reach_message_ = reach.message;
  if (!reach.reachable) {
    const std::string reason = "refusing to servo: " + reach.message;
    // Entering HOLD logs the reason with the mode change; already holding for another
    // reason, log it here. Repeated refusals (every recheck) are not logged again.
    if (mode_ == ServoMode::kHold && hold_reason_.rfind("refusing to servo", 0) != 0) {
      out->events.push_back(reason);
    }
    EnterHold(reason, out);
    resume_mode_ = ServoMode::kServo;
    return;
  }
  servo_verified_ = true;
  converged_count_ = 0;
  last_servo_pose_utime_ = 0;
  EnterMode(ServoMode::kServo, ModelSummary() + "; " + reach.message, out);
}

void PbvsController::Update(int64_t now_utime, ControllerOutput* out) {
  if (!startup_check_.reachable) return;  // refused for good: WAIT, no commands
  // Servoing needs a TRACKING estimate; the excitation does not use the pose, and may run on
  // an INITIALISING one if so configured (a two-view estimator start needs the motion).
  const Health tracking = Assess(now_utime, /*allow_initialising=*/false);
  const Health exciting = Assess(now_utime, options_.excite_while_initialising);
  const bool wants_excitation = options_.excite && !ModelConverged();
  switch (mode_) {
    case ServoMode::kWait:
      if (wants_excitation) {
        if (exciting.ok) StartExcitation(now_utime, out);
      } else if (tracking.ok) {
        TryStartServo(now_utime, out);
      }
      return;
    case ServoMode::kHold: {
      const Health& health = resume_mode_ == ServoMode::kExcite ? exciting : tracking;
      if (!health.ok) {
        hold_reason_ = health.reason;
        return;
      }
      if (resume_mode_ == ServoMode::kServo && !servo_verified_) {
        TryStartServo(now_utime, out);
      } else if (resume_mode_ == ServoMode::kExcite && !excitation_) {
        StartExcitation(now_utime, out);
      } else {
        if (resume_mode_ == ServoMode::kExcite) excitation_clock_utime_ = now_utime;
        if (resume_mode_ == ServoMode::kServo) last_servo_pose_utime_ = 0;
        EnterMode(resume_mode_, "resumed (was holding: " + hold_reason_ + ")", out);
      }
      if (mode_ == ServoMode::kExcite && !wants_excitation && tracking.ok) {
        TryStartServo(now_utime, out);
      }
      return;
    }
    case ServoMode::kExcite:
      if (!exciting.ok) {
        EnterHold(exciting.reason, out);
      } else if (!wants_excitation && tracking.ok) {
        TryStartServo(now_utime, out);
      }
      return;
    case ServoMode::kServo:
    case ServoMode::kConverged:
      if (!tracking.ok) EnterHold(tracking.reason, out);
      return;
  }
}

// ---- commands ----

std::optional<RobotCommand> PbvsController::ServoCommand(int64_t now_utime,
                                                         ControllerOutput* out) {
  if (pose_->utime == last_servo_pose_utime_) return std::nullopt;  // already acted on
  const JointVector& q = robot_status_->joints.position;
  PbvsStep step;
  try {
    step = law_.Compute(pose_->X_EO, options_.X_EO_desired, FlangeJacobian(arm_, q));
  } catch (const std::exception& e) {
    // Inputs are checked before; this is the last line, so the arm holds rather than
    // the process dying mid-motion.
    EnterHold(std::string("PBVS law failed: ") + e.what(), out);
    return HoldCommand(now_utime);
  }
  if (!step.q_dot.allFinite()) {
    EnterHold("PBVS law produced a non-finite joint velocity", out);
    return HoldCommand(now_utime);
  }
  last_gain_ = step.gain;
  last_velocity_scale_ = ScaleToVelocityLimits(arm_, options_.velocity_limit_factor,
                                               &step.q_dot);
  // dt: the time to the next pose, estimated by the last interval between poses.
  double dt = options_.nominal_pose_period;
  if (last_servo_pose_utime_ > 0) {
    const double interval = Seconds(pose_->utime - last_servo_pose_utime_);
    if (interval > 0.0 && interval <= options_.max_pose_period) dt = interval;
  }
  last_servo_pose_utime_ = pose_->utime;
  const JointVector q_base =
      q_last_command_ ? StepBase(arm_, q, *q_last_command_, options_.command_base_tolerance) : q;
  const JointVector q_command =
      StepWithinLimits(arm_, q_base, step.q_dot, dt, options_.position_limit_margin);

  RobotCommand command;
  command.utime = now_utime;
  command.source_utime = pose_->utime;
  command.position = q_command;
  // The feed-forward matches the step actually taken (zero where a limit clamped it).
  command.velocity = (q_command - q_base) / dt;

  const double t_norm = step.error.head<3>().norm();
  const double r_norm = step.error.tail<3>().norm();
  const bool within = t_norm <= options_.converged_translation &&
                      r_norm <= options_.converged_rotation;
  converged_count_ = within ? converged_count_ + 1 : 0;
  if (converged_count_ >= options_.converged_samples) {
    q_last_command_ = q_command;
    q_hold_ = q_command;
    std::ostringstream why;
    why << "error " << Fixed(1e3 * t_norm, 3) << " mm, " << Fixed(kDegreesPerRadian * r_norm, 3)
        << " deg within " << 1e3 * options_.converged_translation << " mm, "
        << kDegreesPerRadian * options_.converged_rotation << " deg for "
        << options_.converged_samples << " poses; holding";
    EnterMode(ServoMode::kConverged, why.str(), out);
  }
  return command;
}

std::optional<RobotCommand> PbvsController::ExciteCommand(int64_t now_utime,
                                                          ControllerOutput* out) {
  const double step = std::clamp(Seconds(now_utime - excitation_clock_utime_), 0.0,
                                 kMaxExcitationStep);
  excitation_clock_utime_ = now_utime;
  excitation_time_ += step;
  JointVector q_target;
  try {
    q_target = excitation_->PositionAt(excitation_time_);
  } catch (const std::runtime_error& e) {
    excitation_.reset();  // re-planned from the measured joints on resume
    EnterHold(std::string("excitation failed: ") + e.what(), out);
    resume_mode_ = ServoMode::kExcite;
    return HoldCommand(now_utime);
  }
  RobotCommand command;
  command.utime = now_utime;
  command.source_utime = robot_status_->joints.utime;
  command.position = arm_.ClampToLimits(q_target, options_.position_limit_margin);
  command.velocity = JointVector::Zero(arm_.num_joints());
  return command;
}

std::optional<RobotCommand> PbvsController::KeepAliveCommand(int64_t now_utime) const {
  if (!q_last_command_ ||
      Seconds(now_utime - last_command_utime_) < options_.command_keepalive) {
    return std::nullopt;
  }
  // The last servo target again, at rest: it came from the same pose.
  RobotCommand command;
  command.utime = now_utime;
  command.source_utime = last_command_source_utime_;
  command.position = *q_last_command_;
  command.velocity = JointVector::Zero(arm_.num_joints());
  return command;
}

std::optional<RobotCommand> PbvsController::HoldCommand(int64_t now_utime) const {
  if (!q_hold_) return std::nullopt;
  RobotCommand command;
  command.utime = now_utime;
  command.source_utime = robot_status_ ? robot_status_->joints.utime : 0;
  command.position = *q_hold_;
  command.velocity = JointVector::Zero(arm_.num_joints());
  return command;
}

void PbvsController::Emit(std::optional<RobotCommand> command, ControllerOutput* out) {
  if (!command) return;
  const int n = arm_.num_joints();
  if (!IsFiniteOfSize(command->position, n) || !IsFiniteOfSize(command->velocity, n)) {
    // Never publish NaN: hold instead (q_hold_ is only ever set from finite commands).
    if (q_hold_ && !q_hold_->allFinite()) q_hold_.reset();
    if (q_last_command_ && !q_last_command_->allFinite()) q_last_command_.reset();
    EnterHold("computed a non-finite joint command; not sent", out);
    command = HoldCommand(command->utime);
    if (!command || !command->position.allFinite()) return;
  }
  q_last_command_ = command->position;
  last_command_utime_ = command->utime;
  last_command_source_utime_ = command->source_utime;
  out->command = std::move(command);
}

// ---- status ----

void PbvsController::FillStatus(int64_t now_utime, ControllerOutput* out) const {
  ServoStatus& status = out->status;
  status.publish_utime = now_utime;
  status.mode = mode_;
  status.X_EO_desired = options_.X_EO_desired;
  if (pose_) {
    status.utime = pose_->utime;
    const PbvsError error = ComputePbvsError(pose_->X_EO, options_.X_EO_desired);
    status.error_translation = error.translation;
    status.error_theta_u = error.theta_u;
    status.error_translation_norm = error.translation_norm();
    status.error_rotation_norm = error.rotation_norm();
  }
  std::ostringstream msg;
  switch (mode_) {
    case ServoMode::kWait: {
      if (!startup_check_.reachable) {
        msg << "refusing to servo: " << startup_check_.message;
      } else {
        const bool excite = options_.excite && !ModelConverged();
        const Health health =
            Assess(now_utime, excite && options_.excite_while_initialising);
        msg << "waiting: " << (health.ok ? "starting" : health.reason);
      }
      break;
    }
    case ServoMode::kExcite:
      msg << "exciting ("
          << (excitation_ && excitation_->on_ellipse(excitation_time_) ? "ellipse" : "approach")
          << ", t = " << Fixed(excitation_time_, 2) << " s): " << ModelSummary()
          << "; servoing once converged"
          << (options_.model_convergence.min_updates > 0
                  ? " or update_count >= " + std::to_string(options_.model_convergence.min_updates)
                  : "");
      break;
    case ServoMode::kServo:
      msg << "servoing: |t| = " << Fixed(1e3 * status.error_translation_norm, 2)
          << " mm, |theta u| = " << Fixed(kDegreesPerRadian * status.error_rotation_norm, 2)
          << " deg, gain " << Fixed(last_gain_, 3) << " 1/s";
      if (last_velocity_scale_ < 1.0) {
        msg << ", q_dot scaled by " << Fixed(last_velocity_scale_, 3) << " to the velocity limits";
      }
      break;
    case ServoMode::kConverged:
      msg << "converged: |t| = " << Fixed(1e3 * status.error_translation_norm, 3)
          << " mm, |theta u| = " << Fixed(kDegreesPerRadian * status.error_rotation_norm, 3)
          << " deg; holding";
      break;
    case ServoMode::kHold:
      msg << "holding" << (q_hold_ ? "" : " (no position to command yet)") << ", resumes "
          << ToString(resume_mode_) << ": " << hold_reason_;
      break;
  }
  status.message = msg.str();
}

}  // namespace pbvs
