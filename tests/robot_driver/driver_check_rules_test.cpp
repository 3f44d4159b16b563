#include "robot_driver/driver_check_rules.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lcm_bridge/channels.h"
#include "robot/a255_test_arm.h"
#include "sim/robot/robot_sim.h"
#include "sim/robot/robot_sim_bus.h"
#include "test_support/bus_test_support.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

constexpr int64_t kT0 = 1700000000000000;  // us, the first servo tick
constexpr int64_t kMs = 1000;

DriverCheckOptions CheckOptions() {
  DriverCheckOptions options;
  options.joints = test::MakeA255ArmOptions().joints;
  return options;
}

RobotSimOptions SimOptions() {
  RobotSimOptions options;
  options.robot.arm = test::MakeA255ArmOptions();
  options.robot.home_position = test::A255HomePosition();
  options.robot.encoder_resolution = 1e-4;
  options.limit_margin = 0.01;
  return options;
}

// The script of pbvs_driver_check against the robot sim behind its DriverBus, in simulated
// time: 1 ms servo ticks, ROBOT_STATUS every 10 ms (received 0.2 ms later), PBVS_HEALTH
// every second, SIGINT answered by a clean exit 5 ms later. `stamp_lag` > 0 re-stamps every
// status with a read time that lags by up to that (the send-time flaw).
std::vector<RuleResult> RunCheck(const RobotSimOptions& sim_options, bool send_time_stamps = false) {
  const int64_t launch = kT0 - 300 * kMs;
  DriverCheckPlan plan(CheckOptions(), launch);
  RobotSim sim(sim_options, {}, kT0);
  BusEndpoint endpoint = test::TestEndpoint("pbvs_robot_sim");
  RobotSimBus bus(&sim, &endpoint);
  test::TestPublisher check("pbvs_driver_check pid 1", 5);
  RobotStatus polled;
  int64_t statuses = 0;
  for (int64_t now = kT0; !plan.done() && now < kT0 + 60000 * kMs; now += kMs) {
    sim.Step(0.001, now);
    for (const robot_command_t& message : plan.Advance(now)) {
      const std::vector<uint8_t> bytes = check.Bytes(kRobotCommandChannel, message);
      bus.OnMessage(kRobotCommandChannel, bytes.data(), bytes.size(), now);
    }
    if (plan.sigint_due()) plan.OnSigintSent(now);
    if (plan.trace().sigint_utime > 0 && now == plan.trace().sigint_utime + 5 * kMs) {
      plan.OnExit("exit code 0", true, now);
    }
    if ((now - kT0) % (10 * kMs) == 0) {
      RobotStatus status;
      if (send_time_stamps) {
        if (statuses % 3 == 0) polled = sim.Status(now);  // read every third time
        status = polled;
        status.joints.utime = now;  // stamped when sent
      } else {
        status = sim.Status(now);
      }
      ++statuses;
      plan.OnStatus(status, now + 200);
    }
    if ((now - kT0) % (1000 * kMs) == 0) plan.OnHealth(now);
  }
  EXPECT_TRUE(plan.done());
  return JudgeDriver(plan.trace(), CheckOptions());
}

const RuleResult& Find(const std::vector<RuleResult>& results, const std::string& rule) {
  for (const RuleResult& r : results) {
    if (Contains(r.rule, rule)) return r;
  }
  static const RuleResult missing{"missing", false, "no such rule"};
  ADD_FAILURE() << "no rule '" << rule << "'";
  return missing;
}

TEST(DriverCheckTest, TheRobotSimPassesEveryRule) {
  const std::vector<RuleResult> results = RunCheck(SimOptions());
  EXPECT_EQ(results.size(), 17u);
  for (const RuleResult& r : results) EXPECT_TRUE(r.pass) << r.rule << ": " << r.figure;
  EXPECT_TRUE(Contains(FormatRules(results), "driver check PASSED: 17 of 17 rules passed"));
  EXPECT_TRUE(Contains(Find(results, "HOLD within 130.0 ms when commands stop").figure,
                       "HOLDING 10"));  // 100 ms expiry, seen at the next 10 ms status
}

TEST(DriverCheckTest, ADriverThatIgnoresTheExpiryFailsTheHoldRules) {
  RobotSimOptions options = SimOptions();
  options.command_expiry_s = 1e6;
  const std::vector<RuleResult> results = RunCheck(options);
  EXPECT_FALSE(Find(results, "stale commands").pass);
  EXPECT_FALSE(Find(results, "when commands stop").pass);
  EXPECT_TRUE(Find(results, "NaN angle rejected").pass);
  EXPECT_TRUE(Find(results, "start guard").pass);
  EXPECT_TRUE(Contains(FormatRules(results), "driver check FAILED: 15 of 17"));
}

TEST(DriverCheckTest, SendTimeStampsFailTheReadTimeRule) {
  const std::vector<RuleResult> results = RunCheck(SimOptions(), /*send_time_stamps=*/true);
  const RuleResult& stamps = Find(results, "encoder stamps are read times");
  EXPECT_FALSE(stamps.pass) << stamps.figure;
  EXPECT_TRUE(Find(results, "stale commands").pass);
  EXPECT_TRUE(Find(results, "NaN angle rejected").pass);
}

TEST(DriverCheckTest, ADriverThatNeverSpeaksFailsTheFirstRuleAndNothingElseIsJudged) {
  DriverCheckPlan plan(CheckOptions(), kT0);
  for (int64_t now = kT0; !plan.done(); now += 100 * kMs) plan.Advance(now);
  const std::vector<RuleResult> results = JudgeDriver(plan.trace(), CheckOptions());
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].pass);
  EXPECT_EQ(results[0].figure, "none received");
}

TEST(DriverCheckTest, ADriverThatDiesIsNamedInTheRulesItCouldNotMeet) {
  DriverCheckPlan plan(CheckOptions(), kT0);
  RobotStatus status;
  status.joints = {kT0, test::A255HomePosition(), Eigen::VectorXd::Zero(5)};
  status.commanded_position = test::A255HomePosition();
  plan.OnStatus(status, kT0);
  plan.Advance(kT0 + 1500 * kMs);  // into the NaN phase
  plan.OnExit("killed by signal 11 (Segmentation fault)", false, kT0 + 1500 * kMs);
  const std::vector<RuleResult> results = JudgeDriver(plan.trace(), CheckOptions());
  const RuleResult& nan = Find(results, "NaN angle rejected");
  EXPECT_FALSE(nan.pass);
  EXPECT_TRUE(Contains(nan.figure, "killed by signal 11")) << nan.figure;
  EXPECT_TRUE(Contains(Find(results, "clean exit on SIGINT").figure, "before SIGINT"));
}

TEST(StampErrorsInMotionTest, ExactOnAQuadraticAndLargeOnAStaircase) {
  std::vector<double> t, q, stairs;
  for (int k = 0; k < 40; ++k) {
    t.push_back(0.01 * k);
    q.push_back(0.1 + 0.5 * t.back() + 2.0 * t.back() * t.back());
    stairs.push_back(q[static_cast<size_t>(3 * (k / 3))]);  // refreshed every third sample
  }
  for (double e : StampErrorsInMotion(t, q, 0.1)) EXPECT_LT(e, 1e-9);
  EXPECT_EQ(StampErrorsInMotion(t, q, 0.1).size(), 36u);
  double worst = 0.0;
  for (double e : StampErrorsInMotion(t, stairs, 0.1)) worst = std::max(worst, e);
  EXPECT_GT(worst, 0.005);  // s: a 10-20 ms old reading
  EXPECT_TRUE(StampErrorsInMotion(t, std::vector<double>(40, 1.0), 0.1).empty());  // at rest
}

TEST(DriverCheckOptionsTest, ValidateNamesWhatIsWrong) {
  DriverCheckOptions options = CheckOptions();
  options.stale_age_s = 0.05;
  EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "stale_age_s: expected an age above command_expiry_s, received 0.05"));
  options = CheckOptions();
  options.command_rate_hz = 5.0;
  EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "more than one command per command_expiry_s"));
  options = CheckOptions();
  options.joint = 7;
  EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([&] { options.Validate(); }),
                       "joint: expected a joint index in [0, 5)"));
}

}  // namespace
}  // namespace pbvs
