#include "sim/robot/robot_sim_config.h"

#include <gtest/gtest.h>

#include <string>

#include "robot/a255_test_arm.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::ReplaceOnce;

std::string ShippedConfig() { return test::SourceConfigDir() + "/robot_sim.yaml"; }

// The shipped file, with its robot path made absolute so the copy loads from a temp dir.
std::string ShippedText() {
  const std::string text = ReplaceOnce(test::ReadText(ShippedConfig()), "robot: robot.yaml",
                                       "robot: " + test::SourceConfigDir() + "/robot.yaml");
  return ReplaceOnce(text, "bus: bus.yaml", "bus: " + test::SourceConfigDir() + "/bus.yaml");
}

class RobotSimConfigTest : public ::testing::Test {
 protected:
  RobotSimConfig Load(const std::string& text) {
    return LoadRobotSimConfig(dir_.Write("robot_sim.yaml", text));
  }
  // The message of the ConfigError that loading `text` throws.
  std::string ErrorOf(const std::string& text) {
    return test::ErrorOf<ConfigError>([&] { Load(text); });
  }
  // The shipped text with `from` (occurring once) replaced by `to`.
  std::string Edited(const std::string& from, const std::string& to) {
    return ReplaceOnce(ShippedText(), from, to);
  }

  test::TempDir dir_;
};

TEST_F(RobotSimConfigTest, LoadsTheShippedConfig) {
  const RobotSimConfig config = LoadRobotSimConfig(ShippedConfig());
  EXPECT_EQ(config.file, ShippedConfig());
  EXPECT_TRUE(Contains(config.robot_file, "config/robot.yaml"));
  EXPECT_EQ(config.status_rate_hz, 100.0);
  EXPECT_EQ(config.truth_rate_hz, 100.0);
  EXPECT_TRUE(config.start_at_home);
  const RobotSimOptions& o = config.options;
  EXPECT_EQ(o.servo_rate_hz, 1000.0);
  EXPECT_EQ(o.command_expiry_s, 0.1);
  EXPECT_EQ(o.encoder_noise_std, 0.0);
  EXPECT_GT(o.max_acceleration, 0.0);
  EXPECT_GT(o.limit_margin, 0.0);
  ASSERT_EQ(o.robot.arm.joints.size(), 5u);
  EXPECT_EQ(o.robot.encoder_resolution, 1e-4);
  EXPECT_TRUE(o.StartPosition().isApprox(test::A255HomePosition(), 1e-12));
  EXPECT_NO_THROW(RobotSim sim(o));
  const std::string echo = DescribeRobotSimConfig(config);
  EXPECT_TRUE(Contains(echo, "servo 1000 Hz, status 100 Hz, truth 100 Hz"));
  EXPECT_TRUE(Contains(echo, "start home"));
}

TEST_F(RobotSimConfigTest, TruthRateDefaultsToTheStatusRate) {
  const std::string text = Edited("truth_rate_hz: 100 ", "# no truth rate ");
  const RobotSimConfig config =
      Load(ReplaceOnce(text, "status_rate_hz: 100 ", "status_rate_hz: 250 "));
  EXPECT_EQ(config.status_rate_hz, 250.0);
  EXPECT_EQ(config.truth_rate_hz, 250.0);
}

TEST_F(RobotSimConfigTest, StartMayBeAListOfJointAngles) {
  const RobotSimConfig config = Load(Edited("start: home ", "start: [0.1, 0.2, 0.3, 0.4, 0.5] "));
  EXPECT_FALSE(config.start_at_home);
  EXPECT_EQ(config.options.StartPosition(), test::JointVectorOf({0.1, 0.2, 0.3, 0.4, 0.5}));
}

TEST_F(RobotSimConfigTest, ErrorsNameTheFileTheKeyAndWhatWasExpected) {
  struct Case {
    const char* from;
    const char* to;
    const char* key;
    const char* expected;
    const char* received;
  };
  const Case cases[] = {
      {"status_rate_hz: 100 ", "status_rate_hz: 0 ", "status_rate_hz", "[1, 1000] Hz", "0"},
      {"status_rate_hz: 100 ", "status_rate_hz: 2000 ", "status_rate_hz", "[1, 1000] Hz", "2000"},
      {"truth_rate_hz: 100 ", "truth_rate_hz: -5 ", "truth_rate_hz", "[1, 1000] Hz", "-5"},
      {"servo_rate_hz: 1000 ", "servo_rate_hz: 500 ", "servo_rate_hz", "[1000, 10000] Hz", "500"},
      {"servo_rate_hz: 1000 ", "servo_rate_hz: 50000 ", "servo_rate_hz", "[1000, 10000] Hz",
       "50000"},
      {"max_acceleration: 5.0 ", "max_acceleration: 0 ", "max_acceleration", "> 0 rad/s^2", "0"},
      {"command_expiry_s: 0.1 ", "command_expiry_s: -0.1 ", "command_expiry_s", "> 0 s", "-0.1"},
      {"limit_margin: 0.01 ", "limit_margin: 2.5 ", "limit_margin", "half of joint 'shoulder'",
       "2.5"},
      {"encoder_noise_std: 0.0 ", "encoder_noise_std: -1 ", "encoder_noise_std", ">= 0 rad", "-1"},
      {"seed: 0 ", "seed: -3 ", "seed", "an integer >= 0", "-3"},
      {"start: home ", "start: away ", "start", "'home' or a list of 5 joint angles", "'away'"},
      {"start: home ", "start: [0, 2.5, 0, 0, 0] ", "start", "joint 'shoulder' within", "2.5"},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(Edited(c.from, c.to));
    EXPECT_TRUE(Contains(message, "robot_sim.yaml: key '" + std::string(c.key) + "': expected"))
        << c.to;
    EXPECT_TRUE(Contains(message, c.expected)) << c.to;
    EXPECT_TRUE(Contains(message, std::string("received ") + c.received)) << c.to;
  }
}

TEST_F(RobotSimConfigTest, RejectsUnknownKeysAndAMissingRobotFile) {
  EXPECT_TRUE(Contains(ErrorOf(ShippedText() + "status_rate: 100\n"), "status_rate"));
  const std::string missing = ErrorOf(
      ReplaceOnce(ShippedText(), test::SourceConfigDir() + "/robot.yaml", "no_such_robot.yaml"));
  EXPECT_TRUE(Contains(missing, "no_such_robot.yaml"));
}

TEST_F(RobotSimConfigTest, MaxStepIsDerivedOrAListOfPositiveDistances) {
  EXPECT_EQ(LoadRobotSimConfig(ShippedConfig()).options.max_step.size(), 0);  // derived
  const RobotSimConfig listed =
      Load(Edited("max_step: derived", "max_step: [0.1, 0.2, 0.3, 0.4, 0.5]"));
  EXPECT_EQ(listed.options.max_step.size(), 5);
  EXPECT_EQ(listed.options.max_step[4], 0.5);
  EXPECT_TRUE(Contains(ErrorOf(Edited("max_step: derived", "max_step: big")),
                       "'derived' or a list of 5 distances > 0 rad, received 'big'"));
  EXPECT_TRUE(Contains(ErrorOf(Edited("max_step: derived", "max_step: [0.1, 0.2, 0, 0.4, 0.5]")),
                       "max_step"));
  EXPECT_TRUE(Contains(ErrorOf(Edited("max_step: derived", "max_step: [0.1, 0.2]")), "max_step"));
}

}  // namespace
}  // namespace pbvs
