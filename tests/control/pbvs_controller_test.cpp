#include "control/pbvs_controller.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "control/control_test_fixtures.h"
#include "test_support/paper_target.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::Contains;
using test::Degrees;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int64_t kStartUtime = 1700000000000000;  // a bus-clock-like epoch, us

PbvsControllerOptions ShippedLikeOptions() {
  PbvsControllerOptions options;
  options.X_EO_desired = test::ShippedX_EO_desired();
  options.gain.at_zero = 1.2;
  options.gain.at_infinity = 0.4;
  options.gain.slope_at_zero = 10.0;
  // These tests drive the base-frame ellipse (the pose-independent plan); the target plan
  // has its own tests below.
  options.excitation_plan = ExcitationPlanKind::kBaseEllipse;
  options.excitation = test::ShippedExcitation();
  options.model_convergence.min_updates = 10;
  return options;
}

// An in-process closed loop at 1 ms resolution: a kinematic arm that moves each joint
// towards the commanded position at up to its max_velocity, ROBOT_STATUS every 10 ms with
// the encoders quantised to 1e-4 rad (config/robot.yaml), Tick
// every 20 ms, a perfect pose estimate of the true X_EO at 30 Hz delivered 20 ms after its
// exposure, and TARGET_MODEL every 2 s from model_at.
class ClosedLoop {
 public:
  explicit ClosedLoop(const PbvsControllerOptions& options,
                      const Pose& X_BO = test::PaperTableX_BO())
      : arm_(test::MakeA255ArmOptions()),
        X_BO_(X_BO),
        controller_(arm_.options(), test::ShippedX_EC(), test::A255HomePosition(), options),
        q_(test::A255HomePosition()) {}

  // Inputs the test can change between runs.
  bool send_status = true;
  double encoder_resolution = 1e-4;  // rad, 0 = ideal
  bool send_poses = true;
  PoseEstimateStatus pose_status = PoseEstimateStatus::kTracking;
  int features_used = 5;  // each pose's num_features_used
  std::function<void(PoseEstimate*)> corrupt_pose;      // applied to each delivered pose
  std::function<void(RobotStatus*)> corrupt_status;     // applied to each status
  std::function<ModelEstimate(double t)> model_at = [](double) { return ModelEstimate(); };

  void Run(double seconds) {
    const int64_t end = now_ + static_cast<int64_t>(seconds * 1e6);
    while (now_ < end) Step();
  }
  // Runs until `done` or `seconds` elapse; returns whether done happened.
  bool RunUntil(const std::function<bool()>& done, double seconds) {
    const int64_t end = now_ + static_cast<int64_t>(seconds * 1e6);
    while (now_ < end) {
      Step();
      if (done()) return true;
    }
    return false;
  }
  bool RunUntilMode(ServoMode mode, double seconds) {
    return RunUntil([&] { return controller_.mode() == mode; }, seconds);
  }

  double t() const { return 1e-6 * static_cast<double>(now_ - kStartUtime); }
  int64_t now() const { return now_; }
  PbvsController& controller() { return controller_; }
  const SerialArm& arm() const { return arm_; }
  const JointVector& q() const { return q_; }
  const std::vector<ServoMode>& modes() const { return modes_; }
  const std::vector<std::string>& events() const { return events_; }
  const std::vector<RobotCommand>& commands() const { return commands_; }
  const std::vector<JointVector>& measured_at_command() const { return measured_; }
  const ServoStatus& last_status() const { return last_status_; }
  int nan_outputs() const { return nan_outputs_; }

  // The true error of the arm's current pose against the goal.
  PbvsError TrueError() const {
    return ComputePbvsError(test::TrueX_EO(arm_, q_, X_BO_),
                            controller_.options().X_EO_desired);
  }

  void Record(const ControllerOutput& out, const JointVector& q_measured) {
    for (const std::string& event : out.events) events_.push_back(event);
    if (modes_.empty() || modes_.back() != out.status.mode) modes_.push_back(out.status.mode);
    const ServoStatus& s = out.status;
    if (!s.error_translation.allFinite() || !s.error_theta_u.allFinite() ||
        !std::isfinite(s.error_translation_norm) || !std::isfinite(s.error_rotation_norm)) {
      ++nan_outputs_;
    }
    last_status_ = s;
    if (out.command) {
      if (!out.command->position.allFinite() || !out.command->velocity.allFinite()) {
        ++nan_outputs_;
        return;
      }
      commands_.push_back(*out.command);
      measured_.push_back(q_measured);
      q_command_ = out.command->position;
    }
  }

 private:
  void Step() {
    now_ += 1000;
    const double dt = 1e-3;
    if (q_command_) {
      for (int i = 0; i < arm_.num_joints(); ++i) {
        const double limit = arm_.options().joints[i].max_velocity * dt;
        q_[i] += std::clamp((*q_command_)[i] - q_[i], -limit, limit);
      }
    }
    const int64_t elapsed = now_ - kStartUtime;
    if (elapsed % 10000 == 0 && send_status) {
      RobotStatus status;
      status.joints.utime = now_;
      status.joints.position = q_;
      if (encoder_resolution > 0.0) {
        for (int i = 0; i < q_.size(); ++i) {
          status.joints.position[i] =
              encoder_resolution * std::round(q_[i] / encoder_resolution);
        }
      }
      status.joints.velocity = JointVector::Zero(q_.size());
      status.commanded_position = q_command_.value_or(q_);
      if (corrupt_status) corrupt_status(&status);
      controller_.OnRobotStatus(status);
      last_measured_ = status.joints.position;
    }
    if (elapsed % 2000000 == 0) {
      const ModelEstimate model = model_at(t());
      model_version_ = model.model_version;  // poses carry the version of the latest model
      controller_.OnModel(model);
    }
    // Exposures at 30 Hz, delivered 20 ms later.
    if (elapsed >= next_exposure_) {
      next_exposure_ += 33333;
      if (send_poses) {
        PoseEstimate pose;
        pose.utime = now_;
        pose.status = pose_status;
        pose.model_version = model_version_;
        pose.num_features_used = features_used;
        pose.X_EO = test::TrueX_EO(arm_, q_, X_BO_);
        pending_.push_back(pose);
      }
    }
    while (!pending_.empty() && pending_.front().utime + 20000 <= now_) {
      PoseEstimate pose = pending_.front();
      pending_.pop_front();
      pose.publish_utime = now_;
      if (corrupt_pose) corrupt_pose(&pose);
      Record(controller_.OnPose(pose, now_), last_measured_);
    }
    if (elapsed % 20000 == 0) Record(controller_.Tick(now_), last_measured_);
  }

  SerialArm arm_;
  Pose X_BO_;
  PbvsController controller_;
  JointVector q_;
  JointVector last_measured_;
  std::optional<JointVector> q_command_;
  int64_t now_ = kStartUtime;
  int64_t next_exposure_ = 0;
  int model_version_ = 0;
  std::deque<PoseEstimate> pending_;
  std::vector<ServoMode> modes_;
  std::vector<std::string> events_;
  std::vector<RobotCommand> commands_;
  std::vector<JointVector> measured_;
  ServoStatus last_status_;
  int nan_outputs_ = 0;
};

ModelEstimate ModelWith(int update_count, bool converged) {
  ModelEstimate model;
  model.update_count = update_count;
  model.converged = converged;
  return model;
}

// TARGET_MODEL of the paper's target with every coordinate's std `std_m` against the 0.5 mm
// threshold, converged when below it.
ModelEstimate PaperModel(double std_m, int update_count) {
  ModelEstimate model;
  model.labels = {1, 2, 3, 4, 5};
  model.points_O = test::PaperPointsO();
  model.std_O = Eigen::Matrix3Xd::Constant(3, 5, std_m);
  model.update_count = update_count;
  model.model_version = update_count + 1;
  model.converged_std = 0.0005;
  model.converged = std_m < model.converged_std;
  model.origin_label = 5;
  model.axis_label = 1;
  model.plane_label = 4;
  return model;
}

// The shipped controller: the excitation planned around the target.
PbvsControllerOptions TargetPlanOptions() {
  PbvsControllerOptions options = ShippedLikeOptions();
  options.excitation_plan = ExcitationPlanKind::kTarget;
  options.model_convergence.min_updates = 0;
  options.dot_diameters = {{1, 0.006}, {2, 0.007}, {3, 0.011}, {4, 0.008}, {5, 0.009}};
  return options;
}

// Every command's joint speed, from the measurement it was computed on, within the limits.
void ExpectCommandsWithinVelocityLimits(const ClosedLoop& loop, double factor) {
  for (size_t k = 0; k < loop.commands().size(); ++k) {
    const RobotCommand& command = loop.commands()[k];
    for (int i = 0; i < loop.arm().num_joints(); ++i) {
      ASSERT_LE(std::abs(command.velocity[i]),
                factor * loop.arm().options().joints[i].max_velocity + 1e-9)
          << "command " << k << " joint " << i;
    }
  }
}

TEST(PbvsControllerTest, ClosedLoopExcitesServosAndConvergesOnTheTrueTarget) {
  ClosedLoop loop(ShippedLikeOptions());
  // The model estimator converges after 12 s of excitation.
  loop.model_at = [](double t) { return ModelWith(static_cast<int>(t / 2), t >= 12.0); };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kExcite, 1.0));
  EXPECT_TRUE(Contains(loop.last_status().message, "exciting (approach"));
  // Excitation: the camera reaches the ellipse (0.27 m above the base, looking down).
  ASSERT_TRUE(loop.RunUntil(
      [&] {
        return loop.controller().mode() == ServoMode::kExcite &&
               loop.last_status().message.find("exciting (ellipse") != std::string::npos;
      },
      6.0));
  loop.Run(4.0);
  const Pose X_BC = CameraPoseInBase(loop.arm(), loop.q(), test::ShippedX_EC());
  EXPECT_NEAR(X_BC.translation().z(), 0.27, 2e-3);
  EXPECT_EQ(loop.controller().mode(), ServoMode::kExcite);

  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 10.0)) << loop.last_status().message;
  EXPECT_NEAR(loop.t(), 12.0, 0.05);
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kConverged, 60.0)) << loop.last_status().message;
  loop.Run(5.0);
  const PbvsError error = loop.TrueError();
  EXPECT_LT(error.translation_norm(), 0.0005);
  EXPECT_LT(error.rotation_norm(), Degrees(0.5));
  EXPECT_TRUE(Contains(loop.last_status().message, "converged"));
  EXPECT_EQ(loop.modes(), (std::vector<ServoMode>{ServoMode::kWait, ServoMode::kExcite,
                                                  ServoMode::kServo, ServoMode::kConverged}));
  EXPECT_EQ(loop.nan_outputs(), 0);
  ExpectCommandsWithinVelocityLimits(loop, 0.5);
  // CONVERGED keeps regulating: the commands settle to within an encoder step of each other
  // and the arm sits on them.
  const RobotCommand& last = loop.commands().back();
  EXPECT_LT((last.position - loop.commands()[loop.commands().size() - 10].position)
                .cwiseAbs()
                .maxCoeff(),
            1e-4);
  EXPECT_LT((loop.q() - last.position).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PbvsControllerTest, TargetPlanExcitesAroundTheEstimateUntilTheModelHasConverged) {
  ClosedLoop loop(TargetPlanOptions());
  // TARGET_MODEL every 2 s from 2 s on; its std falls below the threshold at 6 s.
  loop.model_at = [](double t) { return PaperModel(t >= 6.0 ? 0.0003 : 0.0009, 2); };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kExcite, 2.5)) << loop.last_status().message;
  loop.Run(1.0);
  EXPECT_EQ(loop.last_status().reason, ServoReason::kModel);
  EXPECT_TRUE(Contains(loop.last_status().message, "exciting around the target"))
      << loop.last_status().message;
  EXPECT_TRUE(Contains(loop.last_status().message, "model std 0.90 mm above 0.50 mm"))
      << loop.last_status().message;
  // The camera moves around the target, keeping it in view (the true projections).
  const Pose X_BC_start = CameraPoseInBase(loop.arm(), loop.q(), test::ShippedX_EC());
  loop.Run(1.5);
  const Pose X_BC_later = CameraPoseInBase(loop.arm(), loop.q(), test::ShippedX_EC());
  EXPECT_GT((X_BC_later.translation() - X_BC_start.translation()).norm(), 0.01);
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 4.0)) << loop.last_status().message;
  EXPECT_NEAR(loop.t(), 6.0, 0.05);
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kConverged, 20.0)) << loop.last_status().message;
  loop.Run(3.0);
  EXPECT_EQ(loop.last_status().reason, ServoReason::kNone);
  EXPECT_LT(loop.TrueError().translation_norm(), 0.0002);
  EXPECT_LT(loop.TrueError().rotation_norm(), Degrees(0.05));
  EXPECT_EQ(loop.nan_outputs(), 0);
  ExpectCommandsWithinVelocityLimits(loop, 0.5);
}

TEST(PbvsControllerTest, EveryStateThatWaitsNamesItsReason) {
  ClosedLoop loop(TargetPlanOptions());
  loop.send_status = false;
  loop.send_poses = false;
  loop.Run(0.5);
  EXPECT_EQ(loop.last_status().reason, ServoReason::kRobotStatus);
  loop.send_status = true;
  loop.Run(0.5);
  EXPECT_EQ(loop.last_status().reason, ServoReason::kPose);
  EXPECT_TRUE(Contains(loop.last_status().message, "no TARGET_POSE yet"));
  // The planned excitation needs a TRACKING estimate, and says so.
  loop.send_poses = true;
  loop.pose_status = PoseEstimateStatus::kInitialising;
  loop.Run(0.5);
  EXPECT_EQ(loop.controller().mode(), ServoMode::kWait);
  EXPECT_EQ(loop.last_status().reason, ServoReason::kNotTracking);
  EXPECT_TRUE(Contains(loop.last_status().message, "planned around its estimate"))
      << loop.last_status().message;
  EXPECT_TRUE(Contains(loop.last_status().message, "starts once it sees every feature"));
  // Without a model there is nothing to plan the excitation around.
  loop.pose_status = PoseEstimateStatus::kTracking;
  loop.Run(0.5);
  EXPECT_EQ(loop.last_status().reason, ServoReason::kModel);
  EXPECT_TRUE(Contains(loop.last_status().message, "waiting for TARGET_MODEL"))
      << loop.last_status().message;
  // A LOST estimate whose features the pose puts outside the image says which.
  loop.model_at = [](double) { return PaperModel(0.002, 0); };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kExcite, 2.5)) << loop.last_status().message;
  loop.pose_status = PoseEstimateStatus::kLost;
  loop.corrupt_pose = [](PoseEstimate* pose) { pose->X_EO.translation().y() += 0.2; };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kHold, 0.5));
  loop.Run(0.2);
  EXPECT_EQ(loop.last_status().reason, ServoReason::kOutOfView) << loop.last_status().message;
  EXPECT_TRUE(Contains(loop.last_status().message, "predicted out of view"))
      << loop.last_status().message;
}

TEST(PbvsControllerTest, AGoalRefusedWhileExcitingKeepsTheExcitationGoing) {
  PbvsControllerOptions options = TargetPlanOptions();
  options.X_EO_desired.translation().z() = 0.7;  // out of the arm's reach
  ClosedLoop loop(options);
  loop.model_at = [](double t) { return PaperModel(t >= 4.0 ? 0.0003 : 0.002, 1); };
  loop.Run(7.0);
  EXPECT_EQ(loop.controller().mode(), ServoMode::kExcite);
  EXPECT_EQ(loop.last_status().reason, ServoReason::kGoalUnreachable);
  EXPECT_TRUE(Contains(loop.last_status().message, "refusing to servo"));
  EXPECT_TRUE(Contains(loop.last_status().message, "exciting on"));
  int refusals = 0;
  for (const std::string& event : loop.events()) refusals += Contains(event, "refusing") ? 1 : 0;
  EXPECT_EQ(refusals, 1);
}

TEST(PbvsControllerTest, QuantisedEncodersDoNotStallTheServoShortOfTheGoal) {
  // Stepping from the quantised measurement alone (tolerance 0) stalls where q_dot * dt
  // drops below half an encoder count; stepping from the last command does not.
  for (const double tolerance : {0.0, 0.001}) {
    PbvsControllerOptions options = ShippedLikeOptions();
    options.excite = false;
    options.command_base_tolerance = tolerance;
    ClosedLoop loop(options);
    ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 1.0));
    const bool converged = loop.RunUntilMode(ServoMode::kConverged, 40.0);
    if (tolerance == 0.0) {
      EXPECT_FALSE(converged) << "no stall to guard against: the test lost its point";
      EXPECT_GT(loop.TrueError().translation_norm(), 0.0005);
    } else {
      EXPECT_TRUE(converged) << loop.last_status().message;
      EXPECT_LT(loop.TrueError().translation_norm(), 0.0005);
      EXPECT_LT(loop.TrueError().rotation_norm(), Degrees(0.5));
    }
  }
}

TEST(PbvsControllerTest, ServoCommandsCarryTheirPoseUtimeAndStepFromTheMeasurement) {
  PbvsControllerOptions options = ShippedLikeOptions();
  options.excite = false;
  ClosedLoop loop(options);
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 1.0));
  loop.Run(1.0);
  // Servo commands: delivered 20 ms after their pose's exposure (ticks carry the status
  // utime, at most 10 ms old). Each steps q_dot * dt from the measurement, dt the interval
  // between the poses.
  int servo_commands = 0;
  int64_t previous_source = 0;
  for (size_t k = 0; k < loop.commands().size(); ++k) {
    const RobotCommand& command = loop.commands()[k];
    if (command.utime - command.source_utime != 20000) continue;
    ++servo_commands;
    if (previous_source > 0) {
      const double dt = 1e-6 * static_cast<double>(command.source_utime - previous_source);
      EXPECT_GT(dt, 0.03);
      EXPECT_LT(dt, 0.035);
      // From the measurement, or from the last command if within 1 mrad of it.
      const JointVector step = command.position - loop.measured_at_command()[k];
      EXPECT_LE((step - command.velocity * dt).cwiseAbs().maxCoeff(), 1e-3 + 1e-12);
    }
    previous_source = command.source_utime;
  }
  EXPECT_GE(servo_commands, 25);
}

TEST(PbvsControllerTest, BridgesAShortPoseGapWithTheLastCommandBeforeThePoseTimesOut) {
  PbvsControllerOptions options = ShippedLikeOptions();
  options.excite = false;
  ClosedLoop loop(options);
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 1.0));
  loop.Run(0.5);
  loop.send_poses = false;
  loop.Run(0.02);  // the poses already exposed are delivered
  const size_t from = loop.commands().size();
  const RobotCommand last_servo = loop.commands().back();
  loop.Run(0.15);  // shorter than pose_timeout, longer than the robot's 0.1 s expiry
  EXPECT_EQ(loop.controller().mode(), ServoMode::kServo);
  ASSERT_GE(loop.commands().size() - from, 2u);
  int64_t previous = last_servo.utime;
  for (size_t k = from; k < loop.commands().size(); ++k) {
    const RobotCommand& command = loop.commands()[k];
    EXPECT_EQ(command.position, last_servo.position);
    EXPECT_EQ(command.source_utime, last_servo.source_utime);
    EXPECT_TRUE(command.velocity.isZero());
    EXPECT_LE(command.utime - previous, 70000);  // keepalive 50 ms + a 20 ms tick
    previous = command.utime;
  }
  loop.send_poses = true;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kConverged, 30.0));
}

TEST(PbvsControllerTest, ExcitesUntilTheModelConvergesByFlagOrByUpdateCount) {
  ClosedLoop loop(ShippedLikeOptions());
  loop.model_at = [](double) { return ModelWith(3, false); };
  loop.Run(30.0);
  EXPECT_EQ(loop.controller().mode(), ServoMode::kExcite);
  EXPECT_TRUE(Contains(loop.last_status().message, "after 3 updates"));
  EXPECT_TRUE(Contains(loop.last_status().message, "update_count >= 10"));
  // update_count reaching min_updates ends it, without the flag.
  loop.model_at = [](double) { return ModelWith(10, false); };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 2.1));

  ClosedLoop flagged(ShippedLikeOptions());
  flagged.model_at = [](double t) { return ModelWith(1, t >= 4.0); };
  ASSERT_TRUE(flagged.RunUntilMode(ServoMode::kServo, 10.0));
  EXPECT_NEAR(flagged.t(), 4.0, 0.05);
}

TEST(PbvsControllerTest, HoldsOnAStalePoseAndResumesTheInterruptedMode) {
  ClosedLoop loop(ShippedLikeOptions());
  loop.model_at = [](double t) { return ModelWith(0, t >= 6.0); };
  // In EXCITE: poses stop, HOLD within the 0.2 s timeout (+ delivery and a tick).
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kExcite, 1.0));
  loop.Run(2.0);
  loop.send_poses = false;
  const double stopped = loop.t();
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kHold, 1.0));
  EXPECT_LT(loop.t() - stopped, 0.2 + 0.02 + 0.034 + 0.021);
  EXPECT_TRUE(Contains(loop.last_status().message, "resumes EXCITE: TARGET_POSE stale"));
  const JointVector held = loop.commands().back().position;
  const size_t held_from = loop.commands().size();
  loop.Run(1.0);
  // Held: the same command again and again, at the Tick rate (>= 10 Hz).
  ASSERT_GE(loop.commands().size() - held_from, 45u);
  for (size_t k = held_from; k < loop.commands().size(); ++k) {
    EXPECT_EQ(loop.commands()[k].position, held);
  }
  loop.send_poses = true;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kExcite, 0.2));
  EXPECT_TRUE(Contains(loop.events().back(), "HOLD -> EXCITE: resumed"));

  // In SERVO: a LOST estimate holds, TRACKING again resumes.
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 10.0));
  loop.Run(0.5);
  loop.pose_status = PoseEstimateStatus::kLost;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kHold, 0.1));
  EXPECT_TRUE(Contains(loop.last_status().message, "TARGET_POSE status LOST, expected TRACKING"));
  loop.pose_status = PoseEstimateStatus::kTracking;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 0.1));
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kConverged, 60.0));
  EXPECT_LT(loop.TrueError().translation_norm(), 0.0005);
  EXPECT_EQ(loop.nan_outputs(), 0);
}

TEST(PbvsControllerTest, HoldsWhileThePoseIsUpdatedFromTooFewFeatures) {
  ClosedLoop loop(ShippedLikeOptions());
  loop.model_at = [](double t) { return ModelWith(0, t >= 4.0); };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 10.0));
  loop.Run(0.5);
  // Three features: the pose is not unique (P3P), the estimator's is mostly its prediction.
  loop.features_used = 3;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kHold, 0.1));
  EXPECT_EQ(loop.last_status().reason, ServoReason::kOutOfView);
  EXPECT_TRUE(Contains(loop.last_status().message,
                       "TARGET_POSE updated from 3 features, expected at least 4"))
      << loop.last_status().message;
  const JointVector held = loop.commands().back().position;
  const size_t held_from = loop.commands().size();
  loop.Run(1.0);
  ASSERT_GT(loop.commands().size(), held_from);
  for (size_t k = held_from; k < loop.commands().size(); ++k) {
    EXPECT_EQ(loop.commands()[k].position, held) << "command " << k;
  }
  loop.features_used = 4;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 0.1));
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kConverged, 60.0));
  EXPECT_LT(loop.TrueError().translation_norm(), 0.0005);
}

TEST(PbvsControllerTest, AfterAReinitialisationExcitesAgainAndServosOnlyOnceConverged) {
  ClosedLoop loop(TargetPlanOptions());
  // Converged from 4 s; at 10 s the estimator re-initialises (model version 50, its std
  // far above the threshold), converging again at 16 s (version 51).
  loop.model_at = [](double t) {
    if (t < 10.0) return PaperModel(t >= 4.0 ? 0.0003 : 0.0009, static_cast<int>(t));
    ModelEstimate model = PaperModel(t >= 16.0 ? 0.0003 : 0.003, 0);
    model.model_version = t >= 16.0 ? 51 : 50;
    return model;
  };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 10.0)) << loop.last_status().message;
  loop.RunUntil([&] { return loop.t() >= 10.0; }, 10.0);
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kExcite, 0.1)) << loop.last_status().message;
  bool said = false;
  for (const std::string& e : loop.events()) said |= Contains(e, "re-initialised; exciting again");
  EXPECT_TRUE(said);
  // No SERVO (nor CONVERGED) on the re-initialised estimate before it converges.
  const bool servoed =
      loop.RunUntil([&] { return loop.controller().mode() == ServoMode::kServo ||
                                 loop.controller().mode() == ServoMode::kConverged; },
                    15.9 - loop.t());
  EXPECT_FALSE(servoed) << "at t " << loop.t();
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 1.0)) << loop.last_status().message;
  EXPECT_GE(loop.t(), 16.0);
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kConverged, 30.0)) << loop.last_status().message;
  EXPECT_EQ(loop.nan_outputs(), 0);
}

TEST(PbvsControllerTest, ExcitesOnAnInitialisingEstimateButServosOnlyOnATrackingOne) {
  ClosedLoop loop(ShippedLikeOptions());
  loop.pose_status = PoseEstimateStatus::kInitialising;
  loop.model_at = [](double t) { return ModelWith(0, t >= 4.0); };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kExcite, 0.2));
  loop.Run(6.0);  // the model has converged, but the pose is not TRACKING yet
  EXPECT_EQ(loop.controller().mode(), ServoMode::kExcite);
  loop.pose_status = PoseEstimateStatus::kLost;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kHold, 0.1));
  EXPECT_TRUE(Contains(loop.last_status().message, "expected TRACKING or INITIALISING"));
  loop.pose_status = PoseEstimateStatus::kTracking;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 0.1));

  PbvsControllerOptions strict = ShippedLikeOptions();
  strict.excite_while_initialising = false;
  ClosedLoop waiting(strict);
  waiting.pose_status = PoseEstimateStatus::kInitialising;
  waiting.Run(1.0);
  EXPECT_EQ(waiting.modes(), std::vector<ServoMode>{ServoMode::kWait});
  EXPECT_TRUE(Contains(waiting.last_status().message,
                       "waiting: TARGET_POSE status INITIALISING, expected TRACKING"));
}

TEST(PbvsControllerTest, IgnoresPosesUntilThereIsAFreshRobotStatus) {
  ClosedLoop loop(ShippedLikeOptions());
  loop.send_status = false;
  loop.Run(1.0);
  EXPECT_EQ(loop.controller().mode(), ServoMode::kWait);
  EXPECT_TRUE(loop.commands().empty());
  EXPECT_TRUE(Contains(loop.last_status().message, "waiting: no ROBOT_STATUS yet"));
  loop.send_status = true;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kExcite, 0.2));

  // A robot status that goes stale mid-run holds too.
  loop.Run(1.0);
  loop.send_status = false;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kHold, 0.3));
  EXPECT_TRUE(Contains(loop.last_status().message, "ROBOT_STATUS stale"));
  loop.send_status = true;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kExcite, 0.1));
}

TEST(PbvsControllerTest, NaNInputsHoldAndNothingNonFiniteComesOut) {
  PbvsControllerOptions options = ShippedLikeOptions();
  options.excite = false;
  ClosedLoop loop(options);
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 1.0));
  loop.Run(0.5);
  loop.corrupt_pose = [](PoseEstimate* pose) { pose->X_EO.translation().y() = kNaN; };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kHold, 0.1));
  EXPECT_TRUE(Contains(loop.last_status().message, "X_EO is not a finite rigid pose"));
  const size_t from = loop.commands().size();
  loop.Run(0.5);
  EXPECT_GT(loop.commands().size(), from);
  EXPECT_EQ(loop.controller().mode(), ServoMode::kHold);
  loop.corrupt_pose = nullptr;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 0.1));

  loop.corrupt_status = [](RobotStatus* status) { status->joints.position[2] = kNaN; };
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kHold, 0.1));
  EXPECT_TRUE(Contains(loop.last_status().message, "ROBOT_STATUS joint positions not finite"));
  loop.Run(0.5);
  loop.corrupt_status = nullptr;
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 0.1));
  EXPECT_EQ(loop.nan_outputs(), 0);

  // A pose the bus translator rejected (e.g. NaN on the wire) holds as well.
  loop.controller().RejectPose("TARGET_POSE rejected: p_EO[0]: expected a finite number");
  const ControllerOutput out = loop.controller().Tick(loop.now());
  EXPECT_EQ(out.status.mode, ServoMode::kHold);
  ASSERT_TRUE(out.command.has_value());
  EXPECT_TRUE(out.command->position.allFinite());
  EXPECT_TRUE(Contains(out.status.message, "p_EO[0]: expected a finite number"));
}

TEST(PbvsControllerTest, ScalesFastServoVelocitiesToTheLimits) {
  PbvsControllerOptions options = ShippedLikeOptions();
  options.excite = false;
  options.gain = PbvsGain::Constant(20.0);  // far too fast without the limits
  options.velocity_limit_factor = 0.25;
  ClosedLoop loop(options);
  ASSERT_TRUE(loop.RunUntilMode(ServoMode::kServo, 1.0));
  loop.Run(0.2);
  EXPECT_TRUE(Contains(loop.last_status().message, "to the velocity limits"));
  ExpectCommandsWithinVelocityLimits(loop, 0.25);
  // Some joint runs at its limit: the scaling is by the worst joint, not a clamp to zero.
  double highest = 0.0;
  for (const RobotCommand& command : loop.commands()) {
    for (int i = 0; i < 5; ++i) {
      highest = std::max(highest, std::abs(command.velocity[i]) /
                                      (0.25 * loop.arm().options().joints[i].max_velocity));
    }
  }
  EXPECT_NEAR(highest, 1.0, 1e-9);
  EXPECT_EQ(loop.nan_outputs(), 0);
}

TEST(PbvsControllerTest, RefusesAGoalBehindTheCameraAtStartUpAndNeverMoves) {
  PbvsControllerOptions options = ShippedLikeOptions();
  options.X_EO_desired.translation().z() = -0.1;
  ClosedLoop loop(options);
  EXPECT_FALSE(loop.controller().startup_check().reachable);
  loop.Run(2.0);
  EXPECT_EQ(loop.modes(), std::vector<ServoMode>{ServoMode::kWait});
  EXPECT_TRUE(loop.commands().empty());
  EXPECT_TRUE(Contains(loop.last_status().message, "refusing to servo: desired X_EO puts the "
                                                   "target origin at depth"));
}

TEST(PbvsControllerTest, RefusesAGoalOutOfReachOnceTheTargetIsLocated) {
  PbvsControllerOptions options = ShippedLikeOptions();
  options.excite = false;
  options.X_EO_desired.translation().z() = 0.7;
  ClosedLoop loop(options);
  ASSERT_TRUE(loop.controller().startup_check().reachable);
  loop.Run(3.0);
  EXPECT_EQ(loop.controller().mode(), ServoMode::kHold);
  EXPECT_TRUE(Contains(loop.last_status().message,
                       "resumes SERVO: refusing to servo: the goal flange pose"));
  EXPECT_TRUE(Contains(loop.last_status().message, "is out of the arm's reach"));
  // Said once in the log, though re-checked every second.
  int refusals = 0;
  for (const std::string& event : loop.events()) refusals += Contains(event, "refusing") ? 1 : 0;
  EXPECT_EQ(refusals, 1);
  EXPECT_TRUE(Contains(loop.events().back(), "WAIT -> HOLD: refusing to servo"));
  // The arm holds where it started (as measured, to within an encoder count).
  EXPECT_LT((loop.q() - test::A255HomePosition()).cwiseAbs().maxCoeff(), 1e-4);
  double farthest = 0.0;
  for (const RobotCommand& command : loop.commands()) {
    farthest = std::max(farthest,
                        (command.position - test::A255HomePosition()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(farthest, 1e-4);
}

TEST(PbvsControllerTest, AdoptsTheXecTheEstimatorRefinedAndSaysSo) {
  PbvsController controller(test::MakeA255ArmOptions(), test::ShippedX_EC(),
                            test::A255HomePosition(), ShippedLikeOptions());
  ModelEstimate model = PaperModel(1e-4, 5);
  model.X_EC = test::ShippedX_EC() * MakePose(Matrix3::Identity(), Vector3(0.002, 0.0, 0.0));
  // Still refining: camera.yaml's stays.
  model.hand_eye_state = HandEyeState::kRefining;
  controller.OnModel(model);
  ControllerOutput out = controller.Tick(1'000'000);
  EXPECT_FALSE(Contains(out.status.message, "X_EC refined"));
  for (const std::string& event : out.events) EXPECT_FALSE(Contains(event, "refined"));
  model.hand_eye_state = HandEyeState::kRefined;
  controller.OnModel(model);
  out = controller.Tick(1'020'000);
  bool said = false;
  for (const std::string& event : out.events) {
    said = said || Contains(event, "using the X_EC the estimator refined from the target (2.00 mm");
  }
  EXPECT_TRUE(said);
  EXPECT_TRUE(Contains(out.status.message, "X_EC refined from the target")) << out.status.message;
  // Said once: the same X_EC again changes nothing.
  controller.OnModel(model);
  out = controller.Tick(1'040'000);
  for (const std::string& event : out.events) EXPECT_FALSE(Contains(event, "using the X_EC"));
}

TEST(PbvsControllerTest, RejectsInvalidOptionsAndAnUnreachableEllipse) {
  const SerialArm arm(test::MakeA255ArmOptions());
  PbvsControllerOptions options = ShippedLikeOptions();
  options.pose_timeout = 0.0;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] {
        PbvsController c(arm.options(), test::ShippedX_EC(), test::A255HomePosition(), options);
      },
      {"pose_timeout", "expected a number > 0 s"});
  options = ShippedLikeOptions();
  options.excitation.motion.center_B.x() = 0.9;
  test::ExpectThrowWithMessage<std::runtime_error>(
      [&] {
        PbvsController c(arm.options(), test::ShippedX_EC(), test::A255HomePosition(), options);
      },
      {"cannot put the camera"});
}

}  // namespace
}  // namespace pbvs

