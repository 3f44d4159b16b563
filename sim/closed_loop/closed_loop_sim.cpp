#include "sim/closed_loop/closed_loop_sim.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <variant>

#include "config/option_checks.h"
#include "control/pbvs_law.h"
#include "control/reachability.h"
#include "lcm_bridge/bus_names.h"

namespace pbvs {
namespace {

// Simulated bus time starts here (us): positive and far from 0, as a real clock would be.
constexpr int64_t kStartUtime = 1000000000;
constexpr int64_t kStepUs = 1000;  // the robot servo's 1 ms

int64_t PeriodUs(double rate_hz) { return std::llround(1e6 / rate_hz); }

// RequireOption with this file's prefix.
void Require(bool ok, const char* field, const std::string& expected, double received) {
  RequireOption(ok, std::string("closed loop ") + field, expected, received);
}

// RMS over the free coordinates of the estimated model against the truth (both in the
// frame their frame features define).
double ModelRmse(const TargetLayout& layout, const Eigen::Matrix3Xd& estimated,
                 const Eigen::Matrix3Xd& truth) {
  const Eigen::VectorXd error =
      layout.ModelVectorFromPoints(estimated) - layout.ModelVectorFromPoints(truth);
  return std::sqrt(error.squaredNorm() / static_cast<double>(error.size()));
}

}  // namespace

void ClosedLoopSetup::Validate() const {
  Require(std::isfinite(frame_rate) && frame_rate > 0.0 && frame_rate <= 1000.0, "frame_rate",
          "a rate in (0, 1000] Hz", frame_rate);
  Require(std::isfinite(feature_latency) && feature_latency >= 0.0 && feature_latency < 1.0,
          "feature_latency", "a time in [0, 1) s", feature_latency);
  Require(std::isfinite(duration) && duration > 0.0, "duration", "a time > 0 s", duration);
  Require(std::isfinite(history_interval) && history_interval > 0.0, "history_interval",
          "a time > 0 s", history_interval);
  Require(robot_sim.status_rate_hz >= 1.0 && robot_sim.status_rate_hz <= 1000.0,
          "robot_sim.status_rate_hz", "a rate in [1, 1000] Hz", robot_sim.status_rate_hz);
  feature_camera.Validate();
  robot_sim.options.Validate();
  if (!X_BO.matrix().allFinite()) {
    throw std::invalid_argument("closed loop X_BO: expected a finite pose, received NaN");
  }
  const auto joints = [](const RobotConfig& robot) {
    return static_cast<int>(robot.arm.joints.size());
  };
  const int n = joints(robot_sim.options.robot);
  Require(joints(controller.robot) == n, "controller robot joints",
          std::to_string(n) + " (the simulated arm's)", joints(controller.robot));
  Require(joints(estimator.robot) == n, "estimator robot joints",
          std::to_string(n) + " (the simulated arm's)", joints(estimator.robot));
}

ClosedLoopTrial RunClosedLoop(const ClosedLoopSetup& setup) {
  setup.Validate();
  const auto wall_start = std::chrono::steady_clock::now();
  RobotSim robot(setup.robot_sim.options);
  EstimatorNode node = MakeEstimatorNode(setup.estimator);
  const ControllerConfig& cc = setup.controller;
  PbvsController controller(cc.robot.arm, cc.camera.X_EC, cc.robot.home_position, cc.controller);
  const SerialArm true_arm(setup.robot_sim.options.robot.arm);
  FeatureCamera camera(setup.camera.intrinsics, setup.camera.X_EC, setup.target, setup.X_BO,
                       setup.feature_camera, setup.seed);
  const TargetLayout layout = setup.target.layout();

  ClosedLoopTrial trial;
  Pose X_EO_goal = cc.controller.X_EO_desired;  // the reachable goal, below
  trial.seed = setup.seed;
  trial.X_BO = setup.X_BO;
  trial.num_features = layout.num_points();
  {
    // The truth: the goal for the true target, on any branch (the controller checks the
    // same seeds around where the arm is when it has located the target).
    std::vector<JointVector> seeds =
        ReachabilitySeeds(true_arm, setup.robot_sim.options.StartPosition());
    // The point the controller's law holds: the true target's centroid.
    const Vector3 p_EP_desired =
        cc.controller.X_EO_desired * Vector3(setup.target.points_O.rowwise().mean());
    const ReachabilityResult reach =
        CheckDesiredPoseReachable(true_arm, setup.X_BO, cc.controller.X_EO_desired, seeds,
                                  cc.controller.reachability, p_EP_desired);
    trial.goal_reachable = reach.reachable;
    trial.goal_check = reach.message;
    trial.released_rotation = reach.released_rotation();
    // The goal as the arm can reach it: X_E*O with E* the reachable goal flange, so the
    // true error below leaves out the rotation the goal releases (zero when none is).
    if (reach.reachable && reach.released_rotation() > 0.0) {
      X_EO_goal = reach.X_BE_goal.inverse() * setup.X_BO;
    }
  }

  const auto seconds = [](int64_t utime) {
    return 1e-6 * static_cast<double>(utime - kStartUtime);
  };
  node.SetEventSink([&](const std::string& kind, const std::string& what, int64_t now) {
    trial.events.push_back({seconds(now), "estimator:" + kind, what});
  });

  ServoStatus last_status;
  bool have_status = false;
  std::optional<PoseEstimate> last_pose;
  std::map<int64_t, Pose> X_EO_true_at;  // by exposure utime, for the pose error
  const auto on_controller = [&](const ControllerOutput& out, int64_t now) {
    for (const std::string& event : out.events) {
      trial.events.push_back({seconds(now), "controller", event});
    }
    if (out.command) {
      RobotCommand command = *out.command;
      command.utime = now;
      robot.HandleCommand(command, now);
    }
    const ServoStatus& status = out.status;
    if (!have_status || status.mode != last_status.mode) {
      if (!trial.modes.empty()) trial.modes.back().end = seconds(now);
      trial.modes.push_back({status.mode, seconds(now), seconds(now), status.message});
      if (status.mode == ServoMode::kHold) ++trial.holds;
      if (status.mode == ServoMode::kConverged && trial.time_to_converged < 0.0) {
        trial.time_to_converged = seconds(now);
        trial.converged = true;
      }
      if (status.mode == ServoMode::kServo && trial.time_to_servo < 0.0) {
        trial.time_to_servo = seconds(now);
        trial.model_rmse_at_servo =
            ModelRmse(layout, node.estimator().points_O(), setup.target.points_O);
      }
    }
    last_status = status;
    have_status = true;
  };
  const auto on_estimator = [&](const std::vector<EstimatorNodeMessage>& messages, int64_t now) {
    for (const EstimatorNodeMessage& message : messages) {
      if (const auto* model = std::get_if<ModelEstimate>(&message)) {
        controller.OnModel(*model);
        if (model->hand_eye_state == HandEyeState::kRefined && trial.time_hand_eye_refined < 0.0) {
          trial.time_hand_eye_refined = seconds(now);
        }
        if (model->converged && trial.time_model_converged < 0.0) {
          trial.time_model_converged = seconds(now);
        }
      } else if (const auto* pose = std::get_if<PoseEstimate>(&message)) {
        last_pose = *pose;
        on_controller(controller.OnPose(*pose, now), now);
      }
    }
  };

  // The latest TARGET_POSE against the truth at its exposure (m, rad), if both exist.
  const auto pose_error = [&]() -> std::optional<std::pair<double, double>> {
    if (!last_pose || last_pose->status == PoseEstimateStatus::kInitialising) return std::nullopt;
    const auto truth_at = X_EO_true_at.find(last_pose->utime);
    if (truth_at == X_EO_true_at.end()) return std::nullopt;
    const Pose error = truth_at->second.inverse() * last_pose->X_EO;
    return std::make_pair((last_pose->X_EO.translation() - truth_at->second.translation()).norm(),
                          Eigen::AngleAxisd(error.linear()).angle());
  };
  const int64_t history_period = std::llround(setup.history_interval * 1e6);
  int64_t next_sample = kStartUtime;
  const auto sample = [&](int64_t now) {
    ClosedLoopSample s;
    s.t = seconds(now);
    s.mode = controller.mode();
    const Pose X_EO_true = true_arm.ForwardKinematics(robot.position()).inverse() * setup.X_BO;
    const PbvsError truth = ComputePbvsError(X_EO_true, X_EO_goal);
    s.translation_error = truth.translation_norm();
    s.rotation_error = truth.rotation_norm();
    if (const auto error = pose_error()) {
      s.pose_translation_error = error->first;
      s.pose_rotation_error = error->second;
    }
    if (node.estimator().initialized()) {
      s.model_rmse = ModelRmse(layout, node.estimator().points_O(), setup.target.points_O);
    }
    trial.history.push_back(s);
  };

  struct PendingFrame {
    int64_t deliver_utime;
    FeatureFrame frame;
  };
  std::deque<PendingFrame> pending;
  const int64_t status_period = PeriodUs(setup.robot_sim.status_rate_hz);
  const int64_t frame_period = PeriodUs(setup.frame_rate);
  const int64_t tick_period = PeriodUs(cc.command_rate_hz);
  const int64_t latency = std::llround(setup.feature_latency * 1e6);
  const int64_t end = kStartUtime + std::llround(setup.duration * 1e6);
  int64_t next_status = kStartUtime, next_frame = kStartUtime, next_tick = kStartUtime;
  int64_t seq = 0, observations = 0, lost = 0;
  for (int64_t now = kStartUtime; now <= end; now += kStepUs) {
    robot.Step(1e-3, now);
    if (now >= next_status) {
      next_status += status_period;
      const RobotStatus status = robot.Status(now);
      controller.OnRobotStatus(status);
      on_estimator(node.OnRobotStatus(status, now), now);
    }
    if (now >= next_frame) {
      next_frame += frame_period;
      const Pose X_BE_true = true_arm.ForwardKinematics(robot.position());
      X_EO_true_at[now] = X_BE_true.inverse() * setup.X_BO;
      while (X_EO_true_at.size() > 64) X_EO_true_at.erase(X_EO_true_at.begin());
      FeatureFrame frame = camera.Capture(now, ++seq, X_BE_true);
      for (const ImageFeature& feature : frame.features) {
        ++observations;
        if (!feature.found) ++lost;
      }
      pending.push_back({now + latency, std::move(frame)});
    }
    while (!pending.empty() && pending.front().deliver_utime <= now) {
      FeatureFrame frame = std::move(pending.front().frame);
      pending.pop_front();
      frame.publish_utime = now;
      on_estimator(node.OnFeatures(frame, now), now);
    }
    on_estimator(node.OnTick(now), now);
    if (now >= next_tick) {
      next_tick += tick_period;
      on_controller(controller.Tick(now), now);
    }
    if (now >= next_sample) {
      next_sample += history_period;
      sample(now);
    }
  }

  const double t_end = seconds(end);
  if (!trial.modes.empty()) trial.modes.back().end = t_end;
  const Pose X_EO_true = true_arm.ForwardKinematics(robot.position()).inverse() * setup.X_BO;
  const PbvsError truth = ComputePbvsError(X_EO_true, X_EO_goal);
  trial.final_translation_error = truth.translation_norm();
  trial.final_rotation_error = truth.rotation_norm();
  trial.final_estimated_translation_error = last_status.error_translation_norm;
  trial.final_estimated_rotation_error = last_status.error_rotation_norm;
  if (const auto error = pose_error()) {
    trial.final_pose_translation_error = error->first;
    trial.final_pose_rotation_error = error->second;
  }
  trial.final_mode = last_status.mode;
  trial.final_message = last_status.message;
  trial.final_reason = ToString(last_status.reason);
  trial.estimator_counters = node.counters();
  const auto X_EC_error = [&](const Pose& X_EC, double* translation, double* rotation) {
    *translation = (X_EC.translation() - setup.camera.X_EC.translation()).norm();
    *rotation = Eigen::AngleAxisd(setup.camera.X_EC.linear().transpose() * X_EC.linear()).angle();
  };
  X_EC_error(setup.estimator.camera.X_EC, &trial.told_X_EC_translation_error,
             &trial.told_X_EC_rotation_error);
  X_EC_error(node.X_EC(), &trial.final_X_EC_translation_error, &trial.final_X_EC_rotation_error);
  trial.hand_eye_state = ToString(node.hand_eye_state());
  if (node.latest_refinement()) trial.hand_eye_message = node.latest_refinement()->message;
  if (node.estimator().initialized()) {
    trial.final_model_rmse = ModelRmse(layout, node.estimator().points_O(), setup.target.points_O);
  }
  trial.features_lost_fraction =
      observations > 0 ? static_cast<double>(lost) / static_cast<double>(observations) : 0.0;
  trial.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return trial;
}

}  // namespace pbvs
