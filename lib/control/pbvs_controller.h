#pragma once
// The PBVS controller's logic, free of LCM (app/controller_main.cpp is the bus around it):
// which mode it is in, what it commands, and what it reports on PBVS_STATUS.
//
// Modes (servo_status_t::MODE_*):
//   WAIT      until there is a fresh ROBOT_STATUS and a fresh TRACKING TARGET_POSE (to
//             excite, INITIALISING will do with excite_while_initialising); no commands.
//             A desired pose that fails the start-up sanity check (control/reachability.h)
//             keeps the controller here for good, saying why.
//   EXCITE    motion that gives the model estimator parallax, until the model has converged
//             by its covariance (TARGET_MODEL.converged: every coordinate's std below the
//             estimator's model_converged_std; optionally also update_count >= min_updates).
//             Two plans (ExcitationPlanKind): kTarget (the default,
//             control/target_excitation.h) puts the camera on a cone around the line of sight
//             to the estimated target, keeping every feature's predicted image inside the
//             image and apart, turning the view about the line of sight towards the goal's
//             roll, re-planned on every new model and shrunk (saying why) where the full
//             parallax is infeasible; it needs a TRACKING pose and a TARGET_MODEL.
//             kBaseEllipse is the paper's ellipse fixed in B (control/excitation_trajectory.h),
//             which may run on an INITIALISING estimate (excite_while_initialising).
//             Commands come from Tick() (time-driven). Skipped if the model has already
//             converged or excitation is disabled.
//   SERVO     PBVS (control/pbvs_law.h) in the camera frame with the model's centroid as the
//             translation feature (its image moves on a straight line, so the target stays in
//             view; the goal is X_EO* all the same): on every TARGET_POSE,
//               q_cmd = clamp(q_measured + q_dot * dt),  q_dot velocity-limited,
//             dt the interval between poses; q_measured there is taken as the last command
//             if the arm is within command_base_tolerance of it (joint_safety.h StepBase:
//             quantised encoders would otherwise stall the servo). If poses pause for
//             command_keepalive, Tick() repeats the last command, so the driver's own command
//             timeout does not fire before pose_timeout decides. Entered only once the goal
//             flange pose has been found reachable by inverse kinematics from the located
//             target; otherwise it refuses (HOLD, with the reason, re-checked every
//             reach_recheck_period).
//             At rest short of the goal (nothing left the law can take out, more than the
//             reachability tolerances left over), or held by a joint at its limit for 1 s, it
//             says so on PBVS_STATUS, reason GOAL_UNREACHABLE, naming what is left or the
//             joint.
//   CONVERGED the estimate stayed within the tolerances for converged_samples poses: the
//             flange motion the law still has to make (eJe q_dot / lambda) within
//             converged_translation / converged_rotation, and the error the joints cannot take
//             out (a tilt a 5-joint arm lacks, PbvsStep::reducible_error) within the
//             reachability tolerances.
//             The law keeps regulating on every pose (as in SERVO), so the true final error
//             is set by the estimate and the encoders, not by the tolerance.
//   HOLD      the pose is stale (|reference - pose.utime| > pose_timeout, reference =
//             max(now, latest ROBOT_STATUS utime)), not TRACKING (while exciting with
//             excite_while_initialising: LOST), or not finite; or the robot status is stale
//             or invalid; or the law produced NaN; or the goal was refused. Commands the
//             position held when it began; resumes the mode it interrupted once the cause is
//             gone.
// Safety: poses are ignored until there is a fresh ROBOT_STATUS; every command is checked
// finite before it leaves (otherwise no command and HOLD); positions are clamped to the
// limits less position_limit_margin; velocities scaled to velocity_limit_factor * max.
// Each command's source_utime is the utime of the TARGET_POSE it came from (SERVO, CONVERGED
// and their repeats), or of the ROBOT_STATUS it was planned on (EXCITE, HOLD).
// PBVS_STATUS carries a reason code (ServoReason) and a message for every state that waits,
// holds or refuses: what it waits for, which features are predicted out of view, the model's
// std against its threshold and the estimator's last skipped update, the joint a refused
// goal would need.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/pinhole_camera.h"
#include "control/excitation_trajectory.h"
#include "control/pbvs_law.h"
#include "control/reachability.h"
#include "control/target_excitation.h"
#include "lcm_bridge/bus_names.h"
#include "lcm_bridge/bus_types.h"
#include "robot/serial_arm.h"

namespace pbvs {

// When the model estimator is taken to have converged (either criterion suffices).
struct ModelConvergenceOptions {
  bool use_converged_flag = true;  // TARGET_MODEL.converged (its covariance, the threshold
                                   // in the estimator's config)
  int min_updates = 0;             // TARGET_MODEL.update_count >= this; 0 disables it
};

enum class ExcitationPlanKind {
  kTarget,       // around the estimated target (control/target_excitation.h)
  kBaseEllipse,  // the paper's ellipse fixed in B (control/excitation_trajectory.h)
};
const char* ToString(ExcitationPlanKind kind);  // "target", "base_ellipse"

struct PbvsControllerOptions {
  Pose X_EO_desired = Pose::Identity();  // X_E*O, the target in the desired flange frame
  PbvsGain gain;
  // kTranslationFirst: the rotation only with the joints the translation leaves free, so an
  // unreachable tilt of the estimate does not pull the flange off the goal position.
  PbvsPriority priority = PbvsPriority::kTranslationFirst;
  // rad: turn about the target before closing in while |theta u| exceeds this (pbvs_law.h).
  double align_before_approach = 0.17453292519943295;  // 10 deg
  double converged_translation = 0.0005;             // m, |p_E*E| at most this...
  double converged_rotation = 0.008726646259971648;  // rad (0.5 deg), ...and |theta u|
  int converged_samples = 3;                         // for this many poses in a row, >= 1
  // SERVO and CONVERGED hold while the TRACKING pose was updated from fewer features than
  // this: three points leave up to four poses (P3P), four in general position one; a pose
  // updated from fewer is the filter's prediction, not a measurement. >= 3.
  int min_pose_features = 4;
  double pose_timeout = 0.2;                         // s, > 0
  double robot_status_timeout = 0.2;                 // s, > 0
  double command_keepalive = 0.05;                   // s, > 0, see SERVO above
  double nominal_pose_period = 1.0 / 30.0;           // s, dt when the interval is unknown
  double max_pose_period = 0.1;                      // s, longer intervals use the nominal
  double velocity_limit_factor = 0.5;                // of each joint's max_velocity, (0, 1]
  double position_limit_margin = 0.05;               // rad, inside the joint limits, >= 0
  double command_base_tolerance = 0.001;             // rad, >= 0, see SERVO above
  bool excite = true;
  // EXCITE may start and run while TARGET_POSE is INITIALISING (not only TRACKING): the
  // motion does not use the pose, and an estimator that starts from two views needs it.
  bool excite_while_initialising = true;
  ExcitationPlanKind excitation_plan = ExcitationPlanKind::kTarget;
  TargetExcitationOptions target_excitation;  // kTarget
  ExcitationOptions excitation;               // kBaseEllipse
  // The wrist camera's intrinsics: the features' predicted images (excitation plan, the
  // out-of-view reasons).
  CameraIntrinsics camera;
  // m, each feature's dot diameter by label (target.yaml), for the separation check; a
  // feature missing here counts as a point.
  std::map<int, double> dot_diameters;
  ModelConvergenceOptions model_convergence;
  ReachabilityOptions reachability;
  double reach_recheck_period = 1.0;  // s, between refused reach checks, > 0
  // Throws std::invalid_argument naming the field that is wrong.
  void Validate() const;
};

struct ControllerOutput {
  std::optional<RobotCommand> command;  // to publish on ROBOT_COMMAND, if any
  ServoStatus status;                   // to publish on PBVS_STATUS
  std::vector<std::string> events;      // mode changes and refusals, each to log once
};

class PbvsController {
 public:
  // Throws std::invalid_argument for invalid options or arm, std::runtime_error if the
  // base-frame excitation ellipse (kBaseEllipse) cannot be followed from home_position
  // (checked before anything moves). A desired pose that fails CheckDesiredPoseSanity does not throw: the controller
  // then stays in WAIT, saying why (startup_check()).
  PbvsController(const SerialArmOptions& arm, const Pose& X_EC, const JointVector& home_position,
                 const PbvsControllerOptions& options);

  // Inputs. A status with the wrong joint count, a non-finite position or utime <= 0 counts
  // as invalid (HOLD until a valid one arrives), as does Reject*() for a message the bus
  // translator refused.
  void OnRobotStatus(const RobotStatus& status);
  void RejectRobotStatus(const std::string& reason);
  void OnModel(const ModelEstimate& model);
  // Acts on the pose (SERVO step) and reports. now_utime is the bus clock (us).
  ControllerOutput OnPose(const PoseEstimate& pose, int64_t now_utime);
  void RejectPose(const std::string& reason);
  // Call at the command rate: excitation and hold commands, timeouts.
  ControllerOutput Tick(int64_t now_utime);

  ServoMode mode() const { return mode_; }
  // The start-up sanity check of the desired pose (reachable = false: refused for good).
  const ReachabilityResult& startup_check() const { return startup_check_; }
  const SerialArm& arm() const { return arm_; }
  const PbvsControllerOptions& options() const { return options_; }

 private:
  struct Health {
    bool ok = false;
    ServoReason code = ServoReason::kNone;
    std::string reason;  // why not ok
  };
  Health Assess(int64_t now_utime, bool allow_initialising) const;
  bool RobotFresh(int64_t now_utime, std::string* reason) const;
  // The model is taken as converged (model_convergence) and is the one the latest pose was
  // made with (same model_version): after a re-initialisation the pose moves on to a new
  // model version, and the converged flag of the old one says nothing about it.
  bool ModelConverged() const;
  // Positive evidence that the estimate servoed on is not converged: the model of the pose's
  // own version says so (the estimator re-initialised, or its covariance grew).
  bool PoseModelUnconverged() const;
  std::string ModelSummary() const;
  // "features 1, 4 predicted out of view" from the latest model and pose, or "".
  std::string FeaturesOutOfView() const;
  // The plan's view of the target: the pose carried into B by the latest joints.
  std::optional<ExcitationTarget> EstimatedTarget() const;
  // The target point the law servoes (m, in O): the model's centroid, before a model the
  // target frame's origin.
  Vector3 ServoPoint() const;
  // Where the servo will put the camera for that target: X_BC* = X_BO X_EO*^-1 X_EC.
  Pose GoalCameraPose(const ExcitationTarget& target) const;

  void Update(int64_t now_utime, ControllerOutput* out);
  void EnterMode(ServoMode mode, const std::string& why, ControllerOutput* out);
  void EnterHold(ServoReason code, const std::string& reason, ControllerOutput* out);
  void StartExcitation(int64_t now_utime, ControllerOutput* out);
  void TryStartServo(int64_t now_utime, ControllerOutput* out);
  // Leaves SERVO / CONVERGED / a HOLD that would resume them for EXCITE, re-planned on the
  // new estimate: PoseModelUnconverged() (docs/closed_loop.md, "Safe recovery").
  void ReExcite(int64_t now_utime, ControllerOutput* out);

  std::optional<RobotCommand> ServoCommand(int64_t now_utime, ControllerOutput* out);
  std::optional<RobotCommand> ExciteCommand(int64_t now_utime, ControllerOutput* out);
  // kTarget: a new model re-plans the cone; infeasible holds (saying why).
  void MaybeReplanExcitation(int64_t now_utime, ControllerOutput* out);
  std::optional<RobotCommand> HoldCommand(int64_t now_utime) const;
  std::optional<RobotCommand> KeepAliveCommand(int64_t now_utime) const;
  // Records q as the last command if finite; else HOLD and nothing.
  void Emit(std::optional<RobotCommand> command, ControllerOutput* out);
  void FillStatus(int64_t now_utime, ControllerOutput* out) const;

  SerialArm arm_;
  Pose X_EC_;
  JointVector home_position_;
  PbvsControllerOptions options_;
  std::unique_ptr<PbvsLaw> law_;  // rebuilt when X_EC is refined (its servo frame)
  bool x_ec_refined_ = false;      // X_EC_ is the estimator's refinement, not camera.yaml's
  std::vector<std::string> pending_events_;  // from OnModel, logged by the next Update
  ReachabilityResult startup_check_;

  std::optional<RobotStatus> robot_status_;
  std::string robot_status_invalid_;  // non-empty: the latest status was rejected
  std::optional<PoseEstimate> pose_;
  std::string pose_invalid_;  // non-empty: the latest pose was rejected
  std::optional<ModelEstimate> model_;

  ServoMode mode_ = ServoMode::kWait;
  ServoMode resume_mode_ = ServoMode::kWait;  // what HOLD interrupted
  ServoReason hold_code_ = ServoReason::kNone;
  std::string hold_reason_;
  std::optional<JointVector> q_hold_;
  std::optional<JointVector> q_last_command_;
  int64_t last_command_utime_ = 0;
  int64_t last_command_source_utime_ = 0;

  std::optional<ExcitationTrajectory> excitation_;         // kBaseEllipse
  std::optional<TargetExcitation> target_excitation_;     // kTarget
  int planned_model_version_ = -1;      // kTarget: the model the plan was made on
  int64_t last_replan_utime_ = 0;       // kTarget: when it was (re-)planned
  Eigen::Vector2d planned_scale_ = Eigen::Vector2d::Zero();  // kTarget: share of the parallax
  int64_t excitation_refused_utime_ = 0;  // kTarget: last infeasible start, for the retry
  double excitation_time_ = 0.0;        // s of excitation run so far
  int64_t excitation_clock_utime_ = 0;  // when excitation_time_ was last advanced

  bool servo_verified_ = false;  // the goal passed the runtime reach check
  int64_t last_reach_check_utime_ = 0;
  bool reach_checked_ = false;
  std::string reach_message_;
  // Refused while exciting: the excitation goes on (the estimate may be what makes the goal
  // look unreachable) and PBVS_STATUS says why it does not servo.
  std::string refusal_;
  int64_t last_servo_pose_utime_ = 0;
  int converged_count_ = 0;
  double last_gain_ = 0.0;
  double last_velocity_scale_ = 1.0;
  double last_unreachable_rotation_ = 0.0;  // rad, the error the arm cannot turn out
  // rad, theta*u in E*: the rotation the accepted goal releases (reachability.h), zero
  // before a goal is accepted or when the arm reaches it whole.
  Vector3 released_theta_u_ = Vector3::Zero();
  double last_unreachable_translation_ = 0.0;  // m, likewise
  int stalled_count_ = 0;  // poses in a row at rest short of the goal
  int clamped_joint_ = -1;  // the joint the limits clamped in the last servo step, or -1
  int64_t clamped_since_utime_ = 0;  // since when a joint has been clamped, 0 if none
};

}  // namespace pbvs
