#include "config/robot_config.h"

#include <string>

#include <gtest/gtest.h>

#include "robot/serial_arm.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::ReplaceOnce;

constexpr char kSource[] = "robot.yaml";

// A small valid two-joint arm; the error tests edit one value of it each.
constexpr char kTwoJointArm[] =
    "joints:\n"
    "  - {name: waist, a: 0.0, alpha: 1.5, d: 0.25, theta_offset: 0.0,\n"
    "     min_position: -3.0, max_position: 3.0, max_velocity: 2.0}\n"
    "  - {name: shoulder, a: 0.25, alpha: 0.0, d: 0.0, theta_offset: 0.0,\n"
    "     min_position: -1.5, max_position: 1.5, max_velocity: 2.5}\n"
    "home_position: [0.0, 0.5]\n"
    "encoder_resolution: 1.0e-4\n";

RobotConfig Load(const std::string& text) {
  return LoadRobotConfig(YamlReader::FromString(text, kSource));
}

std::string ErrorOf(const std::string& text) {
  return test::ErrorOf<ConfigError>([&] { Load(text); });
}

void ExpectMessage(const std::string& message, const std::string& key_path,
                   const std::string& expected, const std::string& received) {
  test::ExpectKeyMessage(message, kSource, key_path, expected, received);
}

TEST(RobotConfigTest, ShippedConfigLoads) {
  const RobotConfig config = LoadRobotConfig(test::SourceConfigDir() + "/robot.yaml");
  ASSERT_EQ(config.arm.joints.size(), 5u);
  EXPECT_EQ(config.arm.joints[0].name, "waist");
  EXPECT_EQ(config.arm.joints[4].name, "wrist_roll");
  EXPECT_DOUBLE_EQ(config.arm.joints[0].d, 0.254);
  EXPECT_DOUBLE_EQ(config.arm.joints[4].max_velocity, 3.0);
  EXPECT_DOUBLE_EQ(config.encoder_resolution, 1e-4);
  ASSERT_EQ(config.home_position.size(), 5);

  // The header comment's home pose: flange straight down, 0.376 m out, 0.305 m up.
  const SerialArm arm(config.arm);
  const Pose X_BE = arm.ForwardKinematics(config.home_position);
  EXPECT_NEAR((X_BE.translation() - Vector3(0.37589, 0.0, 0.30472)).norm(), 0.0, 1e-4)
      << X_BE.translation().transpose();
  EXPECT_TRUE(X_BE.linear().isApprox(Vector3(1.0, -1.0, -1.0).asDiagonal().toDenseMatrix(),
                                     1e-9))
      << X_BE.linear();
  EXPECT_TRUE(arm.WithinLimits(config.home_position));
}

TEST(RobotConfigTest, SmallArmLoadsWithDefaults) {
  // theta_offset, X_B0, X_NE and encoder_resolution are optional.
  std::string text = ReplaceOnce(kTwoJointArm, "encoder_resolution: 1.0e-4\n", "");
  text = ReplaceOnce(text, "d: 0.0, theta_offset: 0.0,", "d: 0.0,");
  const RobotConfig config = Load(text);
  ASSERT_EQ(config.arm.joints.size(), 2u);
  EXPECT_EQ(config.arm.joints[1].name, "shoulder");
  EXPECT_EQ(config.arm.joints[1].theta_offset, 0.0);
  EXPECT_EQ(config.arm.joints[1].min_position, -1.5);
  EXPECT_EQ(config.encoder_resolution, 0.0);
  EXPECT_TRUE(config.arm.X_B0.isApprox(Pose::Identity()));
  EXPECT_EQ(config.home_position[1], 0.5);
}

TEST(RobotConfigTest, BasePoseIsRead) {
  const RobotConfig config =
      Load(std::string(kTwoJointArm) + "X_B0: {translation: [0.1, 0.2, 0.3], rpy: [0, 0, 0]}\n");
  EXPECT_TRUE(config.arm.X_B0.translation().isApprox(Vector3(0.1, 0.2, 0.3)));
}

TEST(RobotConfigTest, FileErrorsNameTheFile) {
  const test::TempDir dir;
  const std::string file = dir.Write(
      "arm.yaml", ReplaceOnce(kTwoJointArm, "max_velocity: 2.5", "max_velocity: .nan"));
  const std::string message = test::ErrorOf<ConfigError>([&] { LoadRobotConfig(file); });
  EXPECT_TRUE(Contains(message, file + ": key 'joints[1].max_velocity': expected "));
  EXPECT_TRUE(Contains(message, "received .nan"));

  const std::string missing = (dir.path() / "none.yaml").string();
  EXPECT_TRUE(Contains(test::ErrorOf<ConfigError>([&] { LoadRobotConfig(missing); }), missing));
}

TEST(RobotConfigTest, MissingKey) {
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, ", max_velocity: 2.5", "")),
                "joints[1].max_velocity", "a value", "nothing (key missing)");
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "home_position: [0.0, 0.5]\n", "")),
                "home_position", "a value", "nothing (key missing)");
  ExpectMessage(ErrorOf("home_position: [0.0]\n"), "joints", "a value", "nothing (key missing)");
}

TEST(RobotConfigTest, HomePositionOfTheWrongSize) {
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "[0.0, 0.5]", "[0.0, 0.5, 0.1]")),
                "home_position", "a list of 2 numbers", "a list of 3");
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "[0.0, 0.5]", "0.5")), "home_position",
                "a list of 2 numbers", "0.5");
}

TEST(RobotConfigTest, NotANumber) {
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "max_velocity: 2.5", "max_velocity: .nan")),
                "joints[1].max_velocity", "a finite number", ".nan");
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "a: 0.25", "a: .inf")), "joints[1].a",
                "a finite number", ".inf");
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "[0.0, 0.5]", "[0.0, .nan]")),
                "home_position[1]", "a finite number", ".nan");
}

TEST(RobotConfigTest, MinimumNotBelowMaximum) {
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "max_position: 1.5", "max_position: -1.5")),
                "joints[1].min_position", "min_position < max_position", "min -1.5 >= max -1.5");
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "max_position: 3.0", "max_position: -4.0")),
                "joints[0].min_position", "min_position < max_position", "min -3 >= max -4");
}

TEST(RobotConfigTest, NonPositiveSpeed) {
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "max_velocity: 2.0", "max_velocity: 0")),
                "joints[0].max_velocity", "a speed > 0 rad/s", "0");
}

TEST(RobotConfigTest, HomeOutsideLimits) {
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "[0.0, 0.5]", "[0.0, 1.6]")),
                "home_position", "joint 'shoulder' within [-1.5, 1.5] rad", "1.6");
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "[0.0, 0.5]", "[-3.1, 0.5]")),
                "home_position", "joint 'waist' within [-3, 3] rad", "-3.1");
}

TEST(RobotConfigTest, NegativeEncoderResolution) {
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "1.0e-4", "-1.0e-4")), "encoder_resolution",
                "a step >= 0 rad", "-0.0001");
}

TEST(RobotConfigTest, UnknownKey) {
  const std::string top =
      ErrorOf(ReplaceOnce(kTwoJointArm, "encoder_resolution:", "encoder_resolutoin:"));
  ExpectMessage(top, "encoder_resolutoin", "one of the known keys {joints, ", "the unknown key");
  const std::string joint = ErrorOf(ReplaceOnce(kTwoJointArm, "max_velocity: 2.5", "max_vel: 2"));
  ExpectMessage(joint, "joints[1].max_vel", "one of the known keys {name, a, alpha",
                "the unknown key 'max_vel'");
}

TEST(RobotConfigTest, NoJoints) {
  ExpectMessage(ErrorOf("joints: []\nhome_position: []\n"), "joints", "at least one joint",
                "an empty list");
}

TEST(RobotConfigTest, DuplicateJointNames) {
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "name: shoulder", "name: waist")),
                "joints[1].name", "a name no other joint has", "'waist' a second time");
}

TEST(RobotConfigTest, ArmValidationErrorsAreConfigErrors) {
  // SerialArmOptions::Validate's own checks (here an empty joint name) must surface as a
  // ConfigError naming the file, not as a bare std::invalid_argument.
  ExpectMessage(ErrorOf(ReplaceOnce(kTwoJointArm, "name: shoulder", "name: ''")), "joints",
                "a valid arm", "joint 1: name: expected a non-empty string");
}

}  // namespace
}  // namespace pbvs
