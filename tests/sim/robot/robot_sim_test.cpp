#include "sim/robot/robot_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/a255_test_arm.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::Contains;

constexpr int64_t kT0 = 1700000000000000;  // us, an arbitrary bus time
constexpr int64_t kMs = 1000;              // us
constexpr double kResolution = 1e-4;       // rad
constexpr double kMargin = 0.01;           // rad

RobotSimOptions Options() {
  RobotSimOptions options;
  options.robot.arm = test::MakeA255ArmOptions();
  options.robot.home_position = test::A255HomePosition();
  options.robot.encoder_resolution = kResolution;
  options.limit_margin = kMargin;
  return options;
}

RobotCommand Command(const Eigen::VectorXd& position, int64_t utime) {
  RobotCommand command;
  command.utime = utime;
  command.source_utime = utime;
  command.position = position;
  command.velocity = Eigen::VectorXd::Zero(position.size());
  return command;
}

// A reachable setpoint away from home.
Eigen::VectorXd Target() { return test::JointVectorOf({0.3, -0.3, 0.3, 0.2, 0.5}); }

// Runs the sim from `*now` for `duration_ms`, in 1 ms steps, sending `target` every 10 ms
// (as fresh commands) if it is non-empty.
void RunFor(RobotSim* sim, int64_t* now, int duration_ms, const Eigen::VectorXd& target) {
  for (int ms = 0; ms < duration_ms; ++ms) {
    if (target.size() > 0 && ms % 10 == 0) sim->HandleCommand(Command(target, *now), *now);
    *now += kMs;
    sim->Step(0.001, *now);
  }
}

class RobotSimTest : public ::testing::Test {
 protected:
  RobotSimTest() : sim_(Options(), [this](const std::string& line) { log_.push_back(line); }) {}

  RobotSim sim_;
  std::vector<std::string> log_;
  int64_t now_ = kT0;
};

TEST_F(RobotSimTest, HoldsHomeUntilTheFirstCommand) {
  RunFor(&sim_, &now_, 1000, Eigen::VectorXd());
  EXPECT_EQ(sim_.position(), test::A255HomePosition());
  EXPECT_EQ(sim_.commanded_position(), test::A255HomePosition());
  EXPECT_TRUE(sim_.velocity().isZero(0.0));
  EXPECT_EQ(sim_.mode(), RobotMode::kIdle);
  const RobotStatus status = sim_.Status(now_);
  EXPECT_EQ(status.mode, RobotMode::kIdle);
  EXPECT_EQ(status.fault_flags, kRobotFaultNone);  // waiting is not a timeout
  EXPECT_EQ(status.commands_stale, 0);
  EXPECT_EQ(status.last_command_utime, 0);
}

TEST_F(RobotSimTest, TracksFreshCommandsToTheTarget) {
  const CommandResult result = sim_.HandleCommand(Command(Target(), now_), now_);
  EXPECT_EQ(result.outcome, CommandOutcome::kAccepted);
  EXPECT_TRUE(result.reason.empty());
  EXPECT_EQ(sim_.mode(), RobotMode::kTracking);
  RunFor(&sim_, &now_, 2000, Target());
  EXPECT_EQ(sim_.position(), Target());  // settled exactly
  EXPECT_TRUE(sim_.velocity().isZero(0.0));
  EXPECT_EQ(sim_.mode(), RobotMode::kTracking);
  const RobotStatus status = sim_.Status(now_);
  EXPECT_EQ(status.commands_received, 201);
  EXPECT_EQ(status.commands_rejected, 0);
  EXPECT_EQ(status.commands_stale, 0);
  EXPECT_EQ(status.last_command_utime, now_ - 10 * kMs);
  ASSERT_EQ(log_.size(), 1u);
  EXPECT_TRUE(Contains(log_[0], "first ROBOT_COMMAND accepted"));
}

TEST_F(RobotSimTest, RejectsAWrongJointCountAndDoesNotMove) {
  const CommandResult result =
      sim_.HandleCommand(Command(test::JointVectorOf({0.1, 0.2, 0.3, 0.4}), now_), now_);
  EXPECT_EQ(result.outcome, CommandOutcome::kRejected);
  EXPECT_TRUE(Contains(result.reason, "expected 5 joints"));
  EXPECT_TRUE(Contains(result.reason, "received 4"));
  RunFor(&sim_, &now_, 100, Eigen::VectorXd());
  EXPECT_EQ(sim_.position(), test::A255HomePosition());
  EXPECT_EQ(sim_.mode(), RobotMode::kIdle);
  const RobotStatus status = sim_.Status(now_);
  EXPECT_EQ(status.commands_received, 1);
  EXPECT_EQ(status.commands_rejected, 1);
  EXPECT_EQ(status.fault_flags, kRobotFaultCommandRejected);
  EXPECT_EQ(status.last_command_utime, 0);
  // Flags are those raised since the previous status; the counter stays.
  const RobotStatus next = sim_.Status(now_ + 10 * kMs);
  EXPECT_EQ(next.fault_flags, kRobotFaultNone);
  EXPECT_EQ(next.commands_rejected, 1);
}

TEST_F(RobotSimTest, RejectsNanAndInfAndKeepsTrackingThePreviousTarget) {
  sim_.HandleCommand(Command(Target(), now_), now_);
  RunFor(&sim_, &now_, 50, Target());
  const Eigen::VectorXd setpoint = sim_.commanded_position();
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Eigen::VectorXd position = Target();
    position[2] = bad;
    const CommandResult result = sim_.HandleCommand(Command(position, now_), now_);
    EXPECT_EQ(result.outcome, CommandOutcome::kRejected);
    EXPECT_TRUE(Contains(result.reason, "position[2]: expected a finite number"));
    EXPECT_EQ(sim_.commanded_position(), setpoint);
  }
  RobotCommand bad_velocity = Command(Target(), now_);
  bad_velocity.velocity[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(sim_.HandleCommand(bad_velocity, now_).outcome, CommandOutcome::kRejected);
  EXPECT_EQ(sim_.commanded_position(), setpoint);
  const RobotStatus status = sim_.Status(now_);
  EXPECT_EQ(status.commands_rejected, 3);
  EXPECT_TRUE(status.fault_flags & kRobotFaultCommandRejected);
  EXPECT_EQ(status.mode, RobotMode::kTracking);
}

TEST_F(RobotSimTest, ANanCommandFromIdleNeverMovesTheArm) {
  Eigen::VectorXd position = Target();
  position[0] = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 100; ++k) {
    sim_.HandleCommand(Command(position, now_), now_);
    now_ += 10 * kMs;
    sim_.Step(0.01, now_);
  }
  EXPECT_EQ(sim_.position(), test::A255HomePosition());
  EXPECT_EQ(sim_.mode(), RobotMode::kIdle);
  EXPECT_EQ(sim_.Status(now_).commands_rejected, 100);
}

TEST_F(RobotSimTest, MalformedMessagesAreCountedAsReceivedAndRejected) {
  const CommandResult result = sim_.RefuseCommand(
      CommandRefusal::kMalformed, "robot_command_t.position[0]: expected ...", now_);
  EXPECT_EQ(result.outcome, CommandOutcome::kRejected);
  const RobotStatus status = sim_.Status(now_);
  EXPECT_EQ(status.commands_received, 1);
  EXPECT_EQ(status.commands_rejected, 1);
  EXPECT_EQ(status.fault_flags, kRobotFaultCommandRejected);
  EXPECT_TRUE(Contains(status.last_refusal, "robot_command_t.position[0]"));
  ASSERT_EQ(log_.size(), 1u);
  EXPECT_TRUE(Contains(log_[0], "robot_command_t.position[0]"));
}

TEST_F(RobotSimTest, UnauthenticatedAndForeignCommandsNeverMoveOrStopTheArm) {
  // Tracking a command first, so that a stop would show.
  sim_.HandleCommand(Command(Target(), now_), now_);
  for (int k = 0; k < 50; ++k) {
    now_ += 10 * kMs;
    sim_.HandleCommand(Command(Target(), now_), now_);
    sim_.Step(0.01, now_);
  }
  const Eigen::VectorXd setpoint = sim_.commanded_position();
  ASSERT_EQ(sim_.mode(), RobotMode::kTracking);
  sim_.RefuseCommand(CommandRefusal::kUnauthenticated, "bad MAC", now_);
  sim_.RefuseCommand(CommandRefusal::kForeign, "second publisher 'x'", now_);
  EXPECT_EQ(sim_.mode(), RobotMode::kTracking);
  EXPECT_EQ(sim_.commanded_position(), setpoint);
  const RobotStatus status = sim_.Status(now_);
  EXPECT_EQ(status.commands_unauthenticated, 1);
  EXPECT_EQ(status.commands_foreign, 1);
  EXPECT_EQ(status.commands_rejected, 0);
  EXPECT_EQ(status.fault_flags, kRobotFaultCommandUnauthenticated | kRobotFaultSecondPublisher);
  EXPECT_TRUE(Contains(status.last_refusal, "second publisher"));
}

TEST_F(RobotSimTest, ANewCommandStreamIsNotLockedOutByTheOldOnesStamps) {
  sim_.HandleCommand(Command(Target(), now_ + 50 * kMs), now_);  // stamped 50 ms ahead
  now_ += 10 * kMs;
  EXPECT_EQ(sim_.HandleCommand(Command(Target(), now_), now_).outcome, CommandOutcome::kStale);
  sim_.SetCommandSource("pbvs_controller pid 2");
  EXPECT_EQ(sim_.HandleCommand(Command(Target(), now_), now_).outcome, CommandOutcome::kAccepted);
  EXPECT_EQ(sim_.Status(now_).command_source, "pbvs_controller pid 2");
}

TEST_F(RobotSimTest, RejectionLogLinesAreRateLimited) {
  Eigen::VectorXd position = Target();
  position[0] = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 150; ++k) {  // 1.5 s at 100 Hz
    sim_.HandleCommand(Command(position, now_), now_);
    now_ += 10 * kMs;
  }
  ASSERT_EQ(log_.size(), 2u);
  EXPECT_TRUE(Contains(log_[0], "rejected ROBOT_COMMAND"));
  EXPECT_TRUE(Contains(log_[1], "(99 more since the last report)"));
  EXPECT_EQ(sim_.Status(now_).commands_rejected, 150);
}

TEST_F(RobotSimTest, AnExpiredCommandIsStaleAndNotActedOn) {
  const CommandResult result = sim_.HandleCommand(Command(Target(), now_ - 150 * kMs), now_);
  EXPECT_EQ(result.outcome, CommandOutcome::kStale);
  EXPECT_TRUE(Contains(result.reason, "age 150.0 ms, expected at most 100.0 ms"));
  RunFor(&sim_, &now_, 100, Eigen::VectorXd());
  EXPECT_EQ(sim_.position(), test::A255HomePosition());
  const RobotStatus status = sim_.Status(now_);
  EXPECT_EQ(status.commands_stale, 1);
  EXPECT_EQ(status.fault_flags, kRobotFaultCommandStale);
  EXPECT_EQ(status.mode, RobotMode::kIdle);
  EXPECT_EQ(status.last_command_utime, 0);
}

TEST_F(RobotSimTest, ACommandFromTheFutureIsStale) {
  EXPECT_EQ(sim_.HandleCommand(Command(Target(), now_ + 500 * kMs), now_).outcome,
            CommandOutcome::kStale);
  // Within the expiry either way is fine (clocks a few ms apart).
  EXPECT_EQ(sim_.HandleCommand(Command(Target(), now_ + 50 * kMs), now_).outcome,
            CommandOutcome::kAccepted);
}

TEST_F(RobotSimTest, AnExpiredCommandWhileMovingStopsTheArmWhereItIs) {
  sim_.HandleCommand(Command(Target(), now_), now_);
  RunFor(&sim_, &now_, 200, Target());  // 0.2 s: under way, far from the target
  ASSERT_GT(sim_.velocity().cwiseAbs().maxCoeff(), 0.5);
  const Eigen::VectorXd q_then = sim_.position();
  EXPECT_EQ(sim_.HandleCommand(Command(Target(), now_ - 200 * kMs), now_).outcome,
            CommandOutcome::kStale);
  EXPECT_EQ(sim_.mode(), RobotMode::kHolding);
  RunFor(&sim_, &now_, 500, Eigen::VectorXd());
  EXPECT_TRUE(sim_.velocity().isZero(0.0));
  EXPECT_EQ(sim_.position(), sim_.commanded_position());
  // Braking from <= 1 rad/s at 5 rad/s^2 takes at most 0.1 rad; the target is further.
  EXPECT_LE((sim_.position() - q_then).cwiseAbs().maxCoeff(), 0.1 + 1e-9);
  EXPECT_GT((sim_.position() - Target()).cwiseAbs().maxCoeff(), 0.05);
}

TEST_F(RobotSimTest, ACommandOlderThanTheLastAcceptedIsSupersededWithoutStopping) {
  sim_.HandleCommand(Command(Target(), now_), now_);
  now_ += 20 * kMs;
  sim_.HandleCommand(Command(Target(), now_), now_);
  const CommandResult result =
      sim_.HandleCommand(Command(test::A255HomePosition(), now_ - 10 * kMs), now_);
  EXPECT_EQ(result.outcome, CommandOutcome::kStale);
  EXPECT_TRUE(Contains(result.reason, "older than the last accepted command"));
  EXPECT_EQ(sim_.commanded_position(), Target());
  EXPECT_EQ(sim_.mode(), RobotMode::kTracking);
}

TEST_F(RobotSimTest, NoFreshCommandWithinTheExpiryHoldsOnceAndResumesOnTheNext) {
  sim_.HandleCommand(Command(Target(), now_), now_);
  RunFor(&sim_, &now_, 100, Eigen::VectorXd());  // exactly the expiry: not yet
  EXPECT_EQ(sim_.mode(), RobotMode::kTracking);
  RunFor(&sim_, &now_, 400, Eigen::VectorXd());
  EXPECT_EQ(sim_.mode(), RobotMode::kHolding);
  RobotStatus status = sim_.Status(now_);
  EXPECT_EQ(status.commands_stale, 1);  // counted once, not on every step after
  EXPECT_EQ(status.fault_flags, kRobotFaultCommandStale);
  EXPECT_EQ(status.mode, RobotMode::kHolding);
  EXPECT_TRUE(sim_.velocity().isZero(0.0));
  EXPECT_EQ(sim_.position(), sim_.commanded_position());
  EXPECT_NE(sim_.position(), Target());

  EXPECT_EQ(sim_.HandleCommand(Command(Target(), now_), now_).outcome, CommandOutcome::kAccepted);
  EXPECT_EQ(sim_.mode(), RobotMode::kTracking);
  RunFor(&sim_, &now_, 2000, Target());
  EXPECT_EQ(sim_.position(), Target());
  EXPECT_EQ(sim_.Status(now_).commands_stale, 1);
}

TEST(RobotSimLimitsTest, ClampsTargetsIntoTheLimitsWithTheMargin) {
  RobotSimOptions options = Options();
  options.max_step = Eigen::VectorXd::Constant(5, 10.0);  // the limits alone, no step limit
  RobotSim sim(options);
  int64_t now = kT0;
  const SerialArmOptions arm = test::MakeA255ArmOptions();
  Eigen::VectorXd beyond = Target();
  beyond[1] = arm.joints[1].max_position + 0.5;
  beyond[2] = arm.joints[2].min_position + 0.5 * kMargin;  // inside the limit, not the margin
  const CommandResult result = sim.HandleCommand(Command(beyond, now), now);
  EXPECT_EQ(result.outcome, CommandOutcome::kClamped);
  EXPECT_TRUE(Contains(result.reason, "joint 'shoulder'"));
  EXPECT_TRUE(Contains(result.reason, "joint 'elbow'"));
  Eigen::VectorXd expected = beyond;
  expected[1] = arm.joints[1].max_position - kMargin;
  expected[2] = arm.joints[2].min_position + kMargin;
  EXPECT_EQ(sim.commanded_position(), expected);
  const RobotStatus status = sim.Status(now);
  EXPECT_EQ(status.fault_flags, kRobotFaultJointLimitClamped);
  EXPECT_EQ(status.commands_clamped, 1);
  EXPECT_EQ(status.commands_rejected, 0);
  EXPECT_EQ(status.commanded_position, expected);
  EXPECT_EQ(status.last_command_utime, now);  // a clamped command is accepted
  RunFor(&sim, &now, 3000, beyond);
  EXPECT_EQ(sim.position(), expected);
}

TEST_F(RobotSimTest, AJumpIsPulledToTheStepLimitFromTheMeasuredPositionAndStillReached) {
  // Derived: v T + v^2 / 2a = 2 * 0.1 + 4 / 10 = 0.6 rad for the 2 rad/s joints at 5 rad/s^2.
  Eigen::VectorXd far = test::A255HomePosition();
  far[0] += 1.5;
  const CommandResult result = sim_.HandleCommand(Command(far, now_), now_);
  EXPECT_EQ(result.outcome, CommandOutcome::kClamped);
  EXPECT_TRUE(Contains(result.reason, "max_step 0.6")) << result.reason;
  EXPECT_NEAR(sim_.commanded_position()[0], test::A255HomePosition()[0] + 0.6, kResolution);
  // Commands that keep coming step on from where the arm is, so the target is reached.
  RunFor(&sim_, &now_, 3000, far);
  EXPECT_NEAR(sim_.position()[0], far[0], 1e-12);
  EXPECT_GT(sim_.Status(now_).commands_clamped, 1);
}

TEST_F(RobotSimTest, ACommandStampedBeforeTheDriverStartedIsNeverActedOn) {
  RobotSim sim(Options(), {}, /*start_utime=*/now_);
  // Within the expiry, but from before the start: sent to an earlier driver, or buffered.
  const CommandResult result = sim.HandleCommand(Command(Target(), now_ - 20 * kMs), now_);
  EXPECT_EQ(result.outcome, CommandOutcome::kStale);
  EXPECT_TRUE(Contains(result.reason, "before this driver started")) << result.reason;
  EXPECT_EQ(sim.mode(), RobotMode::kIdle);
  EXPECT_EQ(sim.commanded_position(), test::A255HomePosition());
  EXPECT_EQ(sim.HandleCommand(Command(Target(), now_ + kMs), now_ + kMs).outcome,
            CommandOutcome::kAccepted);
}

TEST_F(RobotSimTest, StatusReportsEncodersCommandAndCountersAtTheReadTime) {
  // 0.3 s under way, commanded and read at 100 Hz like the real process.
  for (int ms = 0; ms < 300; ++ms) {
    if (ms % 10 == 0) {
      sim_.HandleCommand(Command(Target(), now_), now_);
      sim_.Status(now_);
    }
    now_ += kMs;
    sim_.Step(0.001, now_);
  }
  const RobotStatus status = sim_.Status(now_);
  const SimRobotTruth truth = sim_.Truth(now_);
  EXPECT_EQ(status.joints.utime, now_);
  EXPECT_EQ(truth.utime, now_);
  EXPECT_EQ(truth.position, sim_.position());
  ASSERT_EQ(status.joints.position.size(), 5);
  ASSERT_EQ(status.joints.velocity.size(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_LE(std::abs(status.joints.position[i] - truth.position[i]), 0.5 * kResolution + 1e-15);
    const double counts = status.joints.position[i] / kResolution;
    EXPECT_NEAR(counts, std::round(counts), 1e-6);
  }
  // The estimate lags the true velocity (by ~15 ms, the filter and the difference's
  // midpoint; 0.075 rad/s at 5 rad/s^2) and is quantised (0.01 rad/s).
  EXPECT_LT((status.joints.velocity - sim_.velocity()).cwiseAbs().maxCoeff(), 0.15);
  EXPECT_GT(status.joints.velocity.cwiseAbs().maxCoeff(), 0.5);
  EXPECT_EQ(status.commanded_position, Target());
  EXPECT_EQ(status.mode, RobotMode::kTracking);
  EXPECT_EQ(status.commands_received, 30);
  EXPECT_EQ(status.commands_rejected, 0);
  EXPECT_EQ(status.commands_clamped, 0);
  EXPECT_EQ(status.commands_stale, 0);
  EXPECT_EQ(status.last_command_utime, now_ - 10 * kMs);
}

TEST_F(RobotSimTest, StartsAtAConfiguredStartPosition) {
  RobotSimOptions options = Options();
  options.start_position = Target();
  RobotSim sim(options);
  EXPECT_EQ(sim.position(), Target());
  EXPECT_EQ(sim.commanded_position(), Target());
  EXPECT_EQ(sim.mode(), RobotMode::kIdle);
}

TEST(RobotSimOptionsTest, ValidateNamesTheBadValue) {
  RobotSimOptions margin = Options();
  margin.limit_margin = 2.0;  // the shoulder's range is +-1.92 rad
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { RobotSim sim(margin); }, {"limit_margin", "half of joint 'shoulder'", "received 2"});
  RobotSimOptions start = Options();
  start.start_position = Target();
  start.start_position[1] = 2.5;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { RobotSim sim(start); }, {"start position[1]", "joint 'shoulder'", "received 2.5"});
  RobotSimOptions expiry = Options();
  expiry.command_expiry_s = 0.0;
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { RobotSim sim(expiry); },
                                                      {"command_expiry_s", "> 0 s", "received 0"});
  RobotSimOptions rate = Options();
  rate.servo_rate_hz = 100.0;
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { RobotSim sim(rate); }, {"servo_rate_hz", ">= 1000 Hz", "received 100"});
}

}  // namespace
}  // namespace pbvs
