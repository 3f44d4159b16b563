#include "control/pbvs_controller.h"

#include "geometry/so3.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "config/option_checks.h"
#include "control/joint_safety.h"

namespace pbvs {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;
// Longest excitation time step taken from one Tick to the next: a stalled process must not
// make the excitation jump ahead on the ellipse.
constexpr double kMaxExcitationStep = 0.1;  // s
// A joint held at its limit this long while servoing is reported as stalling the servo.
constexpr double kStallTime = 1.0;  // s

double Seconds(int64_t utime) { return 1e-6 * static_cast<double>(utime); }

std::string Fixed(double value, int digits) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

// RequireOption with this file's prefix.
void Require(bool ok, const char* field, const std::string& expected, double received) {
  RequireOption(ok, std::string("PBVS controller ") + field, expected, received);
}

}  // namespace

const char* ToString(ExcitationPlanKind kind) {
  switch (kind) {
    case ExcitationPlanKind::kTarget:
      return "target";
    case ExcitationPlanKind::kBaseEllipse:
      return "base_ellipse";
  }
  return "unknown";
}

void PbvsControllerOptions::Validate() const {
  if (!X_EO_desired.matrix().allFinite()) {
    throw std::invalid_argument(
        "PBVS controller X_EO_desired: expected finite numbers, received NaN or infinity");
  }
  CheckRotation(X_EO_desired.linear(), "PBVS controller X_EO_desired rotation");
  gain.Validate();
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  Require(std::isfinite(align_before_approach) && align_before_approach >= 0.0,
          "align_before_approach", "an angle >= 0 rad", align_before_approach);
  Require(positive(converged_translation), "converged_translation", "a number > 0 m",
          converged_translation);
  Require(positive(converged_rotation), "converged_rotation", "a number > 0 rad",
          converged_rotation);
  Require(converged_samples >= 1, "converged_samples", "an integer >= 1", converged_samples);
  Require(min_pose_features >= 3, "min_pose_features",
          "an integer >= 3 (a pose needs three points, four to be unique)", min_pose_features);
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
  target_excitation.Validate();
  camera.Validate();
  for (const auto& [label, diameter] : dot_diameters) {
    Require(std::isfinite(diameter) && diameter > 0.0,
            ("dot_diameters[" + std::to_string(label) + "]").c_str(), "a size > 0 m", diameter);
  }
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
      law_(std::make_unique<PbvsLaw>(
          PbvsLawOptions{options.gain, options.priority, X_EC,
                         PbvsTranslationFeature::kTargetPoint, options.align_before_approach})) {
  options_.Validate();
  if (!IsRigid(X_EC_)) {
    throw std::invalid_argument("PBVS controller X_EC: expected a finite rigid pose");
  }
  arm_.ForwardKinematics(home_position_);  // checks its size and finiteness
  if (options_.excite && options_.excitation_plan == ExcitationPlanKind::kBaseEllipse) {
    CheckExcitationFeasible(arm_, X_EC_, options_.excitation, home_position_,
                            options_.velocity_limit_factor, options_.position_limit_margin);
  }
  startup_check_ = CheckDesiredPoseSanity(arm_, X_EC_, options_.X_EO_desired,
                                          options_.reachability);
}

Vector3 PbvsController::ServoPoint() const {
  return model_ && model_->points_O.cols() > 0 ? Vector3(model_->points_O.rowwise().mean())
                                               : Vector3::Zero();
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

void PbvsController::OnModel(const ModelEstimate& model) {
  model_ = model;
  // The estimator refined X_EC from the target (TARGET_MODEL.hand_eye_state REFINED): the
  // servo frame, the excitation plan and the predicted images use it from now on. The goal
  // X_EO* is in E and does not depend on it.
  if (model.hand_eye_state == HandEyeState::kRefined && IsRigid(model.X_EC) &&
      !model.X_EC.isApprox(X_EC_, 1e-12)) {
    const Pose X_CC = X_EC_.inverse(Eigen::Isometry) * model.X_EC;
    std::ostringstream event;
    event << "using the X_EC the estimator refined from the target ("
          << Fixed(1e3 * X_CC.translation().norm(), 2) << " mm, "
          << Fixed(kDegreesPerRadian * Eigen::AngleAxisd(X_CC.linear()).angle(), 3)
          << " deg from the one in use)";
    pending_events_.push_back(event.str());
    X_EC_ = model.X_EC;
    x_ec_refined_ = true;
    law_ = std::make_unique<PbvsLaw>(PbvsLawOptions{
        options_.gain, options_.priority, X_EC_, PbvsTranslationFeature::kTargetPoint,
        options_.align_before_approach});
  }
}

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
  if (mode_ == ServoMode::kServo || mode_ == ServoMode::kConverged) {
    Emit(ServoCommand(now_utime, &out), &out);
  } else if (mode_ == ServoMode::kHold) {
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
      Emit(HoldCommand(now_utime), &out);
      break;
    case ServoMode::kServo:  // commanded on every pose; this only bridges pauses
    case ServoMode::kConverged:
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
  if (!RobotFresh(now_utime, &health.reason)) {
    health.code = ServoReason::kRobotStatus;
    return health;
  }
  std::ostringstream why;
  health.code = ServoReason::kPose;
  if (!pose_invalid_.empty()) {
    why << pose_invalid_;
  } else if (!pose_) {
    why << "no TARGET_POSE yet";
  } else if (pose_->status != PoseEstimateStatus::kTracking &&
             !(allow_initialising && pose_->status == PoseEstimateStatus::kInitialising)) {
    why << "TARGET_POSE status " << ToString(pose_->status) << ", expected TRACKING"
        << (allow_initialising ? " or INITIALISING" : "");
    health.code = ServoReason::kNotTracking;
    if (pose_->status == PoseEstimateStatus::kLost) {
      const std::string out_of_view = FeaturesOutOfView();
      if (!out_of_view.empty()) {
        why << " (" << out_of_view << ")";
        health.code = ServoReason::kOutOfView;
      }
    } else {
      why << " (the estimator found " << pose_->num_features_used
          << " features in its last frame and starts once it sees every feature of the target";
      if (options_.excite && options_.excitation_plan == ExcitationPlanKind::kTarget &&
          !ModelConverged()) {
        why << "; the excitation is planned around its estimate";
      }
      why << ")";
    }
  } else {
    // The pose's utime is its image's exposure; compare it with the freshest clock we have.
    const int64_t reference = std::max(now_utime, robot_status_->joints.utime);
    const double age = Seconds(reference - pose_->utime);
    if (std::abs(age) > options_.pose_timeout) {
      why << "TARGET_POSE stale: age " << Fixed(age, 3) << " s, expected at most "
          << options_.pose_timeout << " s";
    } else if (pose_->status == PoseEstimateStatus::kTracking &&
               pose_->num_features_used < options_.min_pose_features) {
      // Tracking on a prediction: the pose is the filter's guess, not a measurement.
      why << "TARGET_POSE updated from " << pose_->num_features_used
          << " features, expected at least " << options_.min_pose_features;
      const std::string out_of_view = FeaturesOutOfView();
      if (!out_of_view.empty()) why << " (" << out_of_view << ")";
      health.code = ServoReason::kOutOfView;
    } else {
      health.ok = true;
      health.code = ServoReason::kNone;
      return health;
    }
  }
  health.reason = why.str();
  return health;
}

namespace {

bool MeetsConvergence(const ModelEstimate& model, const ModelConvergenceOptions& c) {
  return (c.use_converged_flag && model.converged) ||
         (c.min_updates > 0 && model.update_count >= c.min_updates);
}

}  // namespace

bool PbvsController::ModelConverged() const {
  if (!model_) return false;
  if (pose_ && pose_->model_version != model_->model_version) return false;
  return MeetsConvergence(*model_, options_.model_convergence);
}

bool PbvsController::PoseModelUnconverged() const {
  return model_ && pose_ && pose_->model_version == model_->model_version &&
         !MeetsConvergence(*model_, options_.model_convergence);
}

std::string PbvsController::ModelSummary() const {
  std::ostringstream text;
  if (!model_) {
    text << "no TARGET_MODEL yet";
    return text.str();
  }
  const double max_std = model_->std_O.size() > 0 ? model_->std_O.maxCoeff() : 0.0;
  text << "model std " << Fixed(1e3 * max_std, 2) << " mm "
       << (model_->converged ? "within " : "above ") << Fixed(1e3 * model_->converged_std, 2)
       << " mm after " << model_->update_count << " updates";
  if (!model_->converged && !model_->consistency_warning.empty()) {
    // The std may be within the threshold: what withholds convergence is the estimator's
    // check of its innovations against the pixel noise.
    text << "; convergence withheld: " << model_->consistency_warning;
  } else if (!model_->converged && !model_->last_skip_reason.empty()) {
    text << " (last update skipped: " << model_->last_skip_reason << ")";
  }
  return text.str();
}

std::string PbvsController::FeaturesOutOfView() const {
  if (!model_ || !pose_ || model_->points_O.cols() == 0) return "";
  const PinholeCamera camera(options_.camera);
  const Pose X_CO = X_EC_.inverse(Eigen::Isometry) * pose_->X_EO;
  std::string labels;
  std::string first_position;
  for (int j = 0; j < model_->points_O.cols(); ++j) {
    const Vector3 p_C = X_CO * model_->points_O.col(j);
    bool inside = p_C.z() > PinholeCamera::kMinDepth;
    Vector2 uv = Vector2::Zero();
    if (inside) {
      uv = camera.Project(p_C);
      inside = camera.IsInImage(uv);
    }
    if (inside) continue;
    if (labels.empty() && p_C.z() > PinholeCamera::kMinDepth) {
      first_position = " (feature " + std::to_string(model_->labels[j]) + " at u, v = " +
                       Fixed(uv.x(), 0) + ", " + Fixed(uv.y(), 0) + " px)";
    }
    labels += (labels.empty() ? "" : ", ") + std::to_string(model_->labels[j]);
  }
  if (labels.empty()) return "";
  return (labels.find(',') == std::string::npos ? "feature " : "features ") + labels +
         " predicted out of view" + first_position;
}

Pose PbvsController::GoalCameraPose(const ExcitationTarget& target) const {
  return target.X_BO * options_.X_EO_desired.inverse(Eigen::Isometry) * X_EC_;
}

std::optional<ExcitationTarget> PbvsController::EstimatedTarget() const {
  if (!model_ || !pose_ || !robot_status_ || model_->points_O.cols() == 0) return std::nullopt;
  ExcitationTarget target;
  target.X_BO = arm_.ForwardKinematics(robot_status_->joints.position) * pose_->X_EO;
  target.points_O = model_->points_O;
  target.labels = model_->labels;
  for (const int label : model_->labels) {
    const auto it = options_.dot_diameters.find(label);
    if (it == options_.dot_diameters.end()) {
      target.dot_radii.clear();
      break;
    }
    target.dot_radii.push_back(0.5 * it->second);
  }
  return target;
}

// ---- modes ----

void PbvsController::EnterMode(ServoMode mode, const std::string& why,
                               ControllerOutput* out) {
  if (mode == mode_) return;
  out->events.push_back(std::string(ToString(mode_)) + " -> " + ToString(mode) +
                        (why.empty() ? "" : ": " + why));
  mode_ = mode;
}

void PbvsController::EnterHold(ServoReason code, const std::string& reason,
                               ControllerOutput* out) {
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
  hold_code_ = code;
  hold_reason_ = reason;
  EnterMode(ServoMode::kHold, reason, out);
}

void PbvsController::StartExcitation(int64_t now_utime, ControllerOutput* out) {
  const JointVector& q = robot_status_->joints.position;
  if (options_.excitation_plan == ExcitationPlanKind::kTarget) {
    // A refused plan is tried again from where the arm is after reach_recheck_period.
    if (excitation_refused_utime_ != 0 &&
        Seconds(now_utime - excitation_refused_utime_) < options_.reach_recheck_period) {
      return;
    }
    const std::optional<ExcitationTarget> target = EstimatedTarget();
    if (!target) {
      hold_code_ = ServoReason::kModel;
      hold_reason_ = "waiting for TARGET_MODEL to plan the excitation around the target";
      return;
    }
    target_excitation_.emplace(arm_, X_EC_, options_.camera, options_.target_excitation,
                               options_.velocity_limit_factor, options_.position_limit_margin);
    ExcitationPlanReport report;
    try {
      report = target_excitation_->Start(q, *target, GoalCameraPose(*target));
    } catch (const std::exception& e) {
      report.feasible = false;
      report.message = std::string("cannot plan the excitation: ") + e.what();
    }
    if (!report.feasible) {
      target_excitation_.reset();
      excitation_refused_utime_ = now_utime;
      if (mode_ != ServoMode::kHold || hold_reason_ != report.message) {
        out->events.push_back("refusing to excite: " + report.message);
      }
      EnterHold(ServoReason::kExcitation, report.message, out);
      resume_mode_ = ServoMode::kExcite;
      return;
    }
    excitation_refused_utime_ = 0;
    planned_model_version_ = model_->model_version;
    last_replan_utime_ = now_utime;
    planned_scale_ = report.scale;
    excitation_time_ = 0.0;
    excitation_clock_utime_ = now_utime;
    EnterMode(ServoMode::kExcite,
              "exciting until the model converges (" + ModelSummary() + "): " + report.message,
              out);
    return;
  }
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
    EnterHold(ServoReason::kExcitation, "cannot start the excitation: " + error, out);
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

void PbvsController::MaybeReplanExcitation(int64_t now_utime, ControllerOutput* out) {
  if (!target_excitation_ || !model_ || model_->model_version == planned_model_version_) return;
  if (Seconds(now_utime - last_replan_utime_) < options_.target_excitation.replan_period) return;
  last_replan_utime_ = now_utime;
  const std::optional<ExcitationTarget> target = EstimatedTarget();
  if (!target) return;
  planned_model_version_ = model_->model_version;
  ExcitationPlanReport report;
  try {
    report = target_excitation_->Replan(*target, GoalCameraPose(*target));
  } catch (const std::exception& e) {
    report.feasible = false;
    report.message = std::string("cannot re-plan the excitation: ") + e.what();
  }
  if (!report.feasible) {
    // The new estimate says the motion would lose the target: stop, and plan afresh from
    // where the arm stops once the hold clears.
    target_excitation_.reset();
    excitation_refused_utime_ = now_utime;
    out->events.push_back("excitation re-plan on model v" +
                          std::to_string(model_->model_version) + ": " + report.message);
    EnterHold(ServoReason::kExcitation, report.message, out);
    resume_mode_ = ServoMode::kExcite;
    return;
  }
  if ((report.scale - planned_scale_).cwiseAbs().maxCoeff() > 1e-9) {
    out->events.push_back("excitation re-planned on model v" +
                          std::to_string(model_->model_version) + ": " + report.message);
  }
  planned_scale_ = report.scale;
}

void PbvsController::TryStartServo(int64_t now_utime, ControllerOutput* out) {
  if (reach_checked_ && !servo_verified_ &&
      Seconds(now_utime - last_reach_check_utime_) < options_.reach_recheck_period) {
    if (mode_ != ServoMode::kExcite) {
      hold_code_ = ServoReason::kGoalUnreachable;
      hold_reason_ = "refusing to servo: " + reach_message_;  // refused recently
    }
    return;
  }
  reach_checked_ = true;
  last_reach_check_utime_ = now_utime;
  const JointVector& q = robot_status_->joints.position;
  // Where the estimate puts the target: X_BO = X_BE(q) * X_EO.
  const Pose X_BO = arm_.ForwardKinematics(q) * pose_->X_EO;
  // From where the arm is first (the branch it would servo on), then the other branches.
  std::vector<JointVector> seeds = ReachabilitySeeds(arm_, q);
  seeds.push_back(home_position_);
  // The point the law holds exact (the model's centroid, pbvs_law.h kTargetPoint) where the
  // goal puts it in E*: the reach check holds the same point, so a goal it accepts with a
  // rotation released is the pose the law converges to.
  const Vector3 p_EP_desired = options_.X_EO_desired * ServoPoint();
  const ReachabilityResult reach = CheckDesiredPoseReachable(
      arm_, X_BO, options_.X_EO_desired, seeds, options_.reachability, p_EP_desired);
  reach_message_ = reach.message;
  released_theta_u_ = reach.released_theta_u;
  if (!reach.reachable) {
    const std::string reason = "refusing to servo: " + reach.message;
    if (mode_ == ServoMode::kExcite) {
      if (refusal_.empty()) out->events.push_back(reason + "; exciting on");
      refusal_ = reason;
      return;
    }
    // Entering HOLD logs the reason with the mode change; already holding for another
    // reason, log it here. Repeated refusals (every recheck) are not logged again.
    if (mode_ == ServoMode::kHold && hold_reason_.rfind("refusing to servo", 0) != 0) {
      out->events.push_back(reason);
    }
    EnterHold(ServoReason::kGoalUnreachable, reason, out);
    resume_mode_ = ServoMode::kServo;
    return;
  }
  servo_verified_ = true;
  refusal_.clear();
  converged_count_ = 0;
  stalled_count_ = 0;
  clamped_since_utime_ = 0;
  last_servo_pose_utime_ = 0;
  EnterMode(ServoMode::kServo, ModelSummary() + "; " + reach.message, out);
}

void PbvsController::ReExcite(int64_t now_utime, ControllerOutput* out) {
  out->events.push_back("not servoing on TARGET_MODEL v" + std::to_string(model_->model_version) +
                        ", not converged (" + ModelSummary() +
                        "): the estimate was re-initialised; exciting again");
  servo_verified_ = false;  // the goal is re-checked on the new estimate
  reach_checked_ = false;
  target_excitation_.reset();
  excitation_.reset();
  excitation_refused_utime_ = 0;
  if (mode_ == ServoMode::kHold) resume_mode_ = ServoMode::kExcite;
  StartExcitation(now_utime, out);
  if (mode_ != ServoMode::kExcite && mode_ != ServoMode::kHold) {
    // No plan yet (no model to plan around): hold, and excite once there is one.
    EnterHold(ServoReason::kModel, "re-initialised estimate: waiting to plan the excitation",
              out);
    resume_mode_ = ServoMode::kExcite;
  }
}

void PbvsController::Update(int64_t now_utime, ControllerOutput* out) {
  for (std::string& event : pending_events_) out->events.push_back(std::move(event));
  pending_events_.clear();
  if (!startup_check_.reachable) return;  // refused for good: WAIT, no commands
  // Servoing needs a TRACKING estimate; the excitation does not use the pose, and may run on
  // an INITIALISING one if so configured (a two-view estimator start needs the motion).
  const Health tracking = Assess(now_utime, /*allow_initialising=*/false);
  // The target plan is made around the estimate, so it needs a TRACKING one.
  const Health exciting =
      Assess(now_utime, options_.excite_while_initialising &&
                            options_.excitation_plan == ExcitationPlanKind::kBaseEllipse);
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
        hold_code_ = health.code;
        hold_reason_ = health.reason;
        return;
      }
      const bool excitation_planned =
          options_.excitation_plan == ExcitationPlanKind::kTarget ? target_excitation_.has_value()
                                                                  : excitation_.has_value();
      if (resume_mode_ != ServoMode::kExcite && options_.excite && PoseModelUnconverged()) {
        ReExcite(now_utime, out);  // re-initialised while holding: not on this estimate
        return;
      }
      if (resume_mode_ == ServoMode::kExcite && !wants_excitation) {
        TryStartServo(now_utime, out);  // the model converged meanwhile
      } else if (resume_mode_ == ServoMode::kServo && !servo_verified_) {
        TryStartServo(now_utime, out);
      } else if (resume_mode_ == ServoMode::kExcite && !excitation_planned) {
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
        EnterHold(exciting.code, exciting.reason, out);
      } else if (!wants_excitation && tracking.ok) {
        TryStartServo(now_utime, out);
      }
      return;
    case ServoMode::kServo:
    case ServoMode::kConverged:
      if (!tracking.ok) {
        EnterHold(tracking.code, tracking.reason, out);
      } else if (options_.excite && PoseModelUnconverged()) {
        ReExcite(now_utime, out);
      }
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
    // The model's centroid moves on a straight line in the camera (pbvs_law.h): the target
    // stays in view. Before a model, the target frame's origin.
    step = law_->Compute(pose_->X_EO, options_.X_EO_desired, FlangeJacobian(arm_, q),
                        ServoPoint());
  } catch (const std::exception& e) {
    // Inputs are checked before; this is the last line, so the arm holds rather than
    // the process dying mid-motion.
    EnterHold(ServoReason::kCommand, std::string("PBVS law failed: ") + e.what(), out);
    return HoldCommand(now_utime);
  }
  if (!step.q_dot.allFinite()) {
    EnterHold(ServoReason::kCommand, "PBVS law produced a non-finite joint velocity", out);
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
  // A joint the limits stop from taking its step, pose after pose, stalls the servo.
  clamped_joint_ = -1;
  for (int i = 0; i < arm_.num_joints(); ++i) {
    if (std::abs(q_command[i] - (q_base[i] + step.q_dot[i] * dt)) > 1e-9) clamped_joint_ = i;
  }
  if (clamped_joint_ < 0) {
    clamped_since_utime_ = 0;
  } else if (clamped_since_utime_ == 0) {
    clamped_since_utime_ = now_utime;
  }

  // Within tolerance: the motion the law still has to make, the flange's displacement for
  // the whole remaining step q_dot / lambda (eJe maps it into E), is within the tolerances;
  // what the joints cannot take out (an orientation the arm lacks) makes no motion and must
  // be within the tolerances the goal was accepted with. Frame-free: the tolerances are the
  // flange's, whatever frame and feature the law servoes.
  const Vector6 remaining = FlangeJacobian(arm_, q) * (step.q_dot / step.gain);
  const double t_norm = remaining.head<3>().norm();
  const double r_norm = remaining.tail<3>().norm();
  const Vector6 unreachable = step.error - step.reducible_error;
  last_unreachable_rotation_ = unreachable.tail<3>().norm();
  const bool at_rest = t_norm <= options_.converged_translation &&
                       r_norm <= options_.converged_rotation;
  last_unreachable_translation_ = unreachable.head<3>().norm();
  // The rotation the goal released (reachability.h) is not the servo's to take out.
  const bool reached = last_unreachable_translation_ <= options_.reachability.position_tolerance &&
                       last_unreachable_rotation_ <= options_.reachability.rotation_tolerance +
                                                         released_theta_u_.norm();
  const bool within = at_rest && reached;
  // At rest short of the goal: nothing the law can still take out, more than the goal was
  // accepted with left (a joint limit or another branch of the arm in the way).
  stalled_count_ = at_rest && !reached ? stalled_count_ + 1 : 0;
  converged_count_ = within ? converged_count_ + 1 : 0;
  if (mode_ == ServoMode::kServo && converged_count_ >= options_.converged_samples) {
    std::ostringstream why;
    why << "remaining motion " << Fixed(1e3 * t_norm, 3) << " mm, "
        << Fixed(kDegreesPerRadian * r_norm, 3) << " deg within "
        << 1e3 * options_.converged_translation << " mm, "
        << kDegreesPerRadian * options_.converged_rotation << " deg for "
        << options_.converged_samples << " poses";
    if (last_unreachable_rotation_ > 1e-6) {
      why << " (plus " << Fixed(kDegreesPerRadian * last_unreachable_rotation_, 3)
          << " deg the arm cannot turn)";
    }
    why << "; regulating on";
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
  if (options_.excitation_plan == ExcitationPlanKind::kTarget) {
    MaybeReplanExcitation(now_utime, out);
    if (mode_ != ServoMode::kExcite) return HoldCommand(now_utime);
  }
  JointVector q_target;
  try {
    q_target = options_.excitation_plan == ExcitationPlanKind::kTarget
                   ? target_excitation_->Step(step)
                   : excitation_->PositionAt(excitation_time_);
  } catch (const std::runtime_error& e) {
    excitation_.reset();  // re-planned from the measured joints on resume
    target_excitation_.reset();
    EnterHold(ServoReason::kExcitation, std::string("excitation failed: ") + e.what(), out);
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
    EnterHold(ServoReason::kCommand, "computed a non-finite joint command; not sent", out);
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
  status.released_theta_u = released_theta_u_;
  if (pose_) {
    status.utime = pose_->utime;
    const PbvsError error = ComputePbvsError(pose_->X_EO, options_.X_EO_desired);
    status.error_translation = error.translation;
    status.error_theta_u = error.theta_u;
    status.error_translation_norm = error.translation_norm();
    status.error_rotation_norm = error.rotation_norm();
  }
  std::ostringstream msg;
  status.reason = ServoReason::kNone;
  switch (mode_) {
    case ServoMode::kWait: {
      if (!startup_check_.reachable) {
        status.reason = ServoReason::kGoalUnreachable;
        msg << "refusing to servo: " << startup_check_.message;
      } else {
        const bool excite = options_.excite && !ModelConverged();
        const Health health =
            Assess(now_utime, excite && options_.excite_while_initialising &&
                                  options_.excitation_plan == ExcitationPlanKind::kBaseEllipse);
        status.reason = health.ok ? ServoReason::kNone : health.code;
        msg << "waiting: " << (health.ok ? "starting" : health.reason);
        if (health.ok && excite && options_.excitation_plan == ExcitationPlanKind::kTarget &&
            !target_excitation_) {
          status.reason = ServoReason::kModel;
          msg << " (" << (hold_reason_.empty() ? "planning the excitation" : hold_reason_) << ")";
        }
      }
      break;
    }
    case ServoMode::kExcite:
      status.reason = ServoReason::kModel;
      if (!refusal_.empty()) {
        status.reason = ServoReason::kGoalUnreachable;
        msg << refusal_ << "; exciting on to refine the estimate: ";
      }
      if (options_.excitation_plan == ExcitationPlanKind::kTarget && target_excitation_) {
        const Eigen::Vector2d parallax = target_excitation_->parallax_now() * kDegreesPerRadian;
        msg << "exciting around the target (parallax " << Fixed(parallax.x(), 1) << " x "
            << Fixed(parallax.y(), 1) << " deg";
        if (planned_scale_.minCoeff() < 1.0) {
          msg << ", shrunk to " << Fixed(100.0 * planned_scale_.x(), 0) << " x "
              << Fixed(100.0 * planned_scale_.y(), 0) << " %";
        }
        msg << ", t = " << Fixed(excitation_time_, 2) << " s): ";
      } else {
        msg << "exciting ("
            << (excitation_ && excitation_->on_ellipse(excitation_time_) ? "ellipse" : "approach")
            << ", t = " << Fixed(excitation_time_, 2) << " s): ";
      }
      msg << "waiting for the model: " << ModelSummary()
          << (options_.model_convergence.min_updates > 0
                  ? " (or update_count >= " +
                        std::to_string(options_.model_convergence.min_updates) + ")"
                  : "");
      if (const std::string out_of_view = FeaturesOutOfView(); !out_of_view.empty()) {
        msg << "; " << out_of_view;
      }
      break;
    case ServoMode::kServo:
      if (clamped_joint_ >= 0 && clamped_since_utime_ != 0 &&
          Seconds(now_utime - clamped_since_utime_) >= kStallTime) {
        const DhJoint& joint = arm_.options().joints[static_cast<size_t>(clamped_joint_)];
        status.reason = ServoReason::kGoalUnreachable;
        msg << "servo held by joint '" << joint.name << "' at its limit ["
            << Fixed(joint.min_position, 3) << ", " << Fixed(joint.max_position, 3) << "] less "
            << options_.position_limit_margin << " rad for "
            << Fixed(Seconds(now_utime - clamped_since_utime_), 1)
            << " s (the goal is on another branch of the arm, or out of its range); ";
      } else if (stalled_count_ >= options_.converged_samples) {
        status.reason = ServoReason::kGoalUnreachable;
        msg << "servo stalled short of the goal: " << Fixed(1e3 * last_unreachable_translation_, 2)
            << " mm and " << Fixed(kDegreesPerRadian * last_unreachable_rotation_, 2)
            << " deg of the error the arm cannot take out from where it is, expected at most "
            << 1e3 * options_.reachability.position_tolerance << " mm and "
            << kDegreesPerRadian * options_.reachability.rotation_tolerance
            << " deg (a joint limit or another branch of the arm in the way); ";
      }
      msg << "servoing: |t| = " << Fixed(1e3 * status.error_translation_norm, 2)
          << " mm, |theta u| = " << Fixed(kDegreesPerRadian * status.error_rotation_norm, 2)
          << " deg, gain " << Fixed(last_gain_, 3) << " 1/s";
      if (last_velocity_scale_ < 1.0) {
        msg << ", q_dot scaled by " << Fixed(last_velocity_scale_, 3) << " to the velocity limits";
      }
      if (pose_ && model_ && pose_->num_features_used < model_->points_O.cols()) {
        msg << "; " << pose_->num_features_used << " of " << model_->points_O.cols()
            << " features used";
        if (const std::string out_of_view = FeaturesOutOfView(); !out_of_view.empty()) {
          msg << " (" << out_of_view << ")";
        }
      }
      break;
    case ServoMode::kConverged:
      msg << "converged: |t| = " << Fixed(1e3 * status.error_translation_norm, 3)
          << " mm, |theta u| = " << Fixed(kDegreesPerRadian * status.error_rotation_norm, 3)
          << " deg";
      if (last_unreachable_rotation_ > 1e-6) {
        msg << " (" << Fixed(kDegreesPerRadian * last_unreachable_rotation_, 3)
            << " deg of it the arm cannot turn";
        if (released_theta_u_.norm() > options_.reachability.rotation_tolerance) {
          msg << ": the goal releases " << Fixed(kDegreesPerRadian * released_theta_u_.norm(), 3)
              << " deg about the axis the arm lacks";
        }
        msg << ")";
      }
      msg << "; regulating";
      break;
    case ServoMode::kHold:
      status.reason = hold_code_ == ServoReason::kNone ? ServoReason::kPose : hold_code_;
      msg << "holding" << (q_hold_ ? "" : " (no position to command yet)") << ", resumes "
          << ToString(resume_mode_) << ": " << hold_reason_;
      break;
  }
  if (x_ec_refined_) msg << "; X_EC refined from the target";
  status.message = msg.str();
}

}  // namespace pbvs
