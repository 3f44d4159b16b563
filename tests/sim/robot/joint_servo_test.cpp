#include "sim/robot/joint_servo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "test_support/test_checks.h"

namespace pbvs {
namespace {

constexpr double kMaxVelocity = 2.0;      // rad/s
constexpr double kMaxAcceleration = 5.0;  // rad/s^2
constexpr double kRate = 1000.0;          // Hz
constexpr double kH = 1.0 / kRate;        // s
// Slack for the limit checks: only rounding may exceed the limits.
constexpr double kSlack = 1e-12;

JointServoOptions Options(int num_joints) {
  JointServoOptions options;
  options.max_velocity = Eigen::VectorXd::Constant(num_joints, kMaxVelocity);
  options.max_acceleration = Eigen::VectorXd::Constant(num_joints, kMaxAcceleration);
  options.rate_hz = kRate;
  return options;
}

Eigen::VectorXd Scalar(double value) { return Eigen::VectorXd::Constant(1, value); }

// Ticks a one-joint servo towards `target` until it rests there; checks the limits and that
// the joint never passes the target on the way. Returns the ticks taken (-1 if it never
// settles within max_ticks).
int SettleOnTarget(JointServo* servo, double target, int max_ticks) {
  servo->SetSetpoint(Scalar(target));
  const double start = servo->position()[0];
  const double direction = target >= start ? 1.0 : -1.0;
  for (int k = 1; k <= max_ticks; ++k) {
    const double previous_velocity = servo->velocity()[0];
    servo->Tick();
    const double q = servo->position()[0];
    const double v = servo->velocity()[0];
    EXPECT_LE(std::abs(v), kMaxVelocity + kSlack) << "tick " << k;
    EXPECT_LE(std::abs(v - previous_velocity), kMaxAcceleration * kH * (1.0 + 1e-9))
        << "tick " << k;
    EXPECT_LE(direction * (q - target), 0.0) << "overshoot at tick " << k;
    EXPECT_GE(direction * v, 0.0) << "moved backwards at tick " << k;
    if (servo->AtSetpoint()) return k;
  }
  return -1;
}

TEST(JointServoTest, StartsAtRestOnItsInitialPosition) {
  const JointServo servo(Options(2), Eigen::Vector2d(0.1, -0.2));
  EXPECT_EQ(servo.position(), Eigen::VectorXd(Eigen::Vector2d(0.1, -0.2)));
  EXPECT_EQ(servo.setpoint(), servo.position());
  EXPECT_TRUE(servo.velocity().isZero(0.0));
  EXPECT_TRUE(servo.AtSetpoint());
  EXPECT_DOUBLE_EQ(servo.tick_period(), kH);
}

TEST(JointServoTest, TracksALongStepAtTheLimitsAndSettlesExactly) {
  JointServo servo(Options(1), Scalar(0.0));
  // Trapezoid: 0.4 s accelerating over 0.4 rad, 0.1 s cruising at 2 rad/s over 0.2 rad,
  // 0.4 s braking: 0.9 s in all, and the discrete profile needs at most a few ticks more.
  const int ticks = SettleOnTarget(&servo, 1.0, 2000);
  EXPECT_EQ(servo.position()[0], 1.0);  // exactly, not approximately
  EXPECT_EQ(servo.velocity()[0], 0.0);
  EXPECT_GE(ticks, 900);
  EXPECT_LE(ticks, 903);
}

TEST(JointServoTest, ReachesMaxVelocityOnALongStepButNotOnAShortOne) {
  JointServo long_move(Options(1), Scalar(0.0));
  long_move.SetSetpoint(Scalar(1.0));
  double peak = 0.0;
  for (int k = 0; k < 2000; ++k) {
    long_move.Tick();
    peak = std::max(peak, long_move.velocity()[0]);
  }
  EXPECT_DOUBLE_EQ(peak, kMaxVelocity);

  // Triangle: 0.01 rad at 5 rad/s^2 takes 2 sqrt(0.01 / 5) = 89.4 ms, peaking at 0.22 rad/s.
  JointServo short_move(Options(1), Scalar(0.0));
  const int ticks = SettleOnTarget(&short_move, -0.01, 1000);
  EXPECT_EQ(short_move.position()[0], -0.01);
  EXPECT_NEAR(ticks, 89.4, 2.0);
}

TEST(JointServoTest, SettlesExactlyWithoutOvershootFromAnyDistance) {
  for (const double target :
       {1e-9, 3e-6, 4.9e-6, 5e-6, 1.2345e-3, 0.1234567, -0.7654321, 2.5, -3.0}) {
    JointServo servo(Options(1), Scalar(0.0));
    const int ticks = SettleOnTarget(&servo, target, 5000);
    EXPECT_GT(ticks, 0) << "target " << target;
    EXPECT_EQ(servo.position()[0], target);
    // Once there it stays, bit for bit.
    for (int k = 0; k < 10; ++k) servo.Tick();
    EXPECT_EQ(servo.position()[0], target);
    EXPECT_EQ(servo.velocity()[0], 0.0);
  }
}

TEST(JointServoTest, RespectsPerJointLimitsWhenMovingSeveralJoints) {
  JointServoOptions options = Options(3);
  options.max_velocity << 1.0, 2.0, 3.0;
  options.max_acceleration << 2.0, 5.0, 20.0;
  JointServo servo(options, Eigen::Vector3d::Zero());
  const Eigen::Vector3d target(0.5, -1.5, 2.0);
  servo.SetSetpoint(target);
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(3);
  for (int k = 0; k < 5000 && !servo.AtSetpoint(); ++k) {
    const Eigen::VectorXd previous = servo.velocity();
    servo.Tick();
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(servo.velocity()[i]), options.max_velocity[i] + kSlack);
      EXPECT_LE(std::abs(servo.velocity()[i] - previous[i]),
                options.max_acceleration[i] * kH * (1.0 + 1e-9));
      peak[i] = std::max(peak[i], std::abs(servo.velocity()[i]));
    }
  }
  EXPECT_TRUE(servo.AtSetpoint());
  EXPECT_EQ(servo.position(), Eigen::VectorXd(target));
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(peak[i], options.max_velocity[i]);
}

TEST(JointServoTest, ReversingTheSetpointMidMotionStaysWithinLimitsAndSettles) {
  JointServo servo(Options(1), Scalar(0.0));
  servo.SetSetpoint(Scalar(1.0));
  for (int k = 0; k < 300; ++k) servo.Tick();  // 0.3 s: accelerating, at 1.5 rad/s
  ASSERT_GT(servo.velocity()[0], 1.0);
  servo.SetSetpoint(Scalar(0.1));  // behind the joint: it must brake, turn and come back
  int ticks = 0;
  for (; ticks < 5000 && !servo.AtSetpoint(); ++ticks) {
    const double previous = servo.velocity()[0];
    servo.Tick();
    EXPECT_LE(std::abs(servo.velocity()[0]), kMaxVelocity + kSlack);
    EXPECT_LE(std::abs(servo.velocity()[0] - previous), kMaxAcceleration * kH * (1.0 + 1e-9));
  }
  EXPECT_TRUE(servo.AtSetpoint());
  EXPECT_EQ(servo.position()[0], 0.1);
}

TEST(JointServoTest, StopBrakesAtTheLimitAndHoldsWhereItStops) {
  JointServo servo(Options(1), Scalar(0.0));
  servo.SetSetpoint(Scalar(2.0));
  for (int k = 0; k < 500; ++k) servo.Tick();  // cruising at 2 rad/s
  ASSERT_DOUBLE_EQ(servo.velocity()[0], kMaxVelocity);
  const double q_at_stop = servo.position()[0];
  servo.Stop();
  // Braking from 2 rad/s at 5 rad/s^2: v^2 / 2a = 0.4 rad in 0.4 s; in 1 ms ticks the
  // speeds are 1.995, 1.990, ..., 0.005 rad/s, 0.001 * 0.005 * (399 * 400 / 2) = 0.399 rad.
  EXPECT_NEAR(servo.setpoint()[0] - q_at_stop, 0.399, 1e-12);
  EXPECT_LT(servo.setpoint()[0], 2.0);
  const int ticks = SettleOnTarget(&servo, servo.setpoint()[0], 1000);
  EXPECT_NEAR(ticks, 400, 2);
  EXPECT_TRUE(servo.AtSetpoint());
}

TEST(JointServoTest, StopAtRestKeepsThePosition) {
  JointServo servo(Options(2), Eigen::Vector2d(0.3, -0.3));
  servo.Stop();
  EXPECT_EQ(servo.setpoint(), servo.position());
  servo.Advance(0.1);
  EXPECT_EQ(servo.position(), Eigen::VectorXd(Eigen::Vector2d(0.3, -0.3)));
}

TEST(JointServoTest, IsDeterministic) {
  JointServo a(Options(2), Eigen::Vector2d(0.0, 0.5));
  JointServo b(Options(2), Eigen::Vector2d(0.0, 0.5));
  for (int k = 0; k < 1500; ++k) {
    if (k == 0 || k == 700) {
      const Eigen::Vector2d target =
          k == 0 ? Eigen::Vector2d(0.77, -0.2) : Eigen::Vector2d(-0.3, 0.9);
      a.SetSetpoint(target);
      b.SetSetpoint(target);
    }
    a.Tick();
    b.Tick();
    ASSERT_EQ(a.position(), b.position()) << "tick " << k;
    ASSERT_EQ(a.velocity(), b.velocity()) << "tick " << k;
  }
}

TEST(JointServoTest, AdvanceRunsWholeTicksAndCarriesTheRemainder) {
  JointServo servo(Options(1), Scalar(0.0));
  EXPECT_EQ(servo.Advance(0.0), 0);
  EXPECT_EQ(servo.Advance(0.0104), 10);
  int ticks = 0;
  for (int k = 0; k < 10; ++k) ticks += servo.Advance(0.0005);
  EXPECT_EQ(ticks, 5);  // the 0.4 ms carried plus 5 ms: 5 ticks, 0.4 ms carried again
  // Ten 1 ms steps are ten ticks although 0.001 is not exact in binary.
  ticks = 0;
  for (int k = 0; k < 10; ++k) ticks += servo.Advance(0.001);
  EXPECT_EQ(ticks, 10);
}

TEST(JointServoTest, AdvanceMatchesTicking) {
  JointServo ticked(Options(1), Scalar(0.0));
  JointServo advanced(Options(1), Scalar(0.0));
  ticked.SetSetpoint(Scalar(0.6));
  advanced.SetSetpoint(Scalar(0.6));
  for (int k = 0; k < 250; ++k) ticked.Tick();
  advanced.Advance(0.25);
  EXPECT_EQ(ticked.position(), advanced.position());
  EXPECT_EQ(ticked.velocity(), advanced.velocity());
}

TEST(JointServoTest, RejectsBadOptionsAndSetpoints) {
  JointServoOptions slow = Options(1);
  slow.rate_hz = 500.0;
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { JointServo(slow, Scalar(0.0)); },
                                                      {"rate_hz", "expected", ">= 1000", "500"});
  JointServoOptions no_accel = Options(1);
  no_accel.max_acceleration[0] = 0.0;
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { JointServo(no_accel, Scalar(0.0)); },
                                                      {"max_acceleration[0]", "> 0", "received 0"});
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { JointServo(Options(2), Scalar(0.0)); },
                                                      {"max_velocity", "1 entries", "received 2"});

  JointServo servo(Options(2), Eigen::Vector2d::Zero());
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { servo.SetSetpoint(Scalar(0.0)); }, {"SetSetpoint", "2 joint angles", "received 1"});
  test::ExpectThrowWithMessage<std::invalid_argument>(
      [&] { servo.SetSetpoint(Eigen::Vector2d(0.0, std::numeric_limits<double>::quiet_NaN())); },
      {"SetSetpoint[1]", "finite", "nan"});
  EXPECT_EQ(servo.setpoint(), Eigen::VectorXd(Eigen::Vector2d::Zero()));
  test::ExpectThrowWithMessage<std::invalid_argument>([&] { servo.Advance(-0.001); },
                                                      {"Advance", "received -0.001"});
}

}  // namespace
}  // namespace pbvs
