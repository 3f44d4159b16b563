#include "control/controller_config.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera/pinhole_camera.h"
#include "config/target_config.h"
#include "control/control_test_fixtures.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::Degrees;
using test::ErrorOf;
using test::ReadText;
using test::ReplaceOnce;
using test::SourceConfigDir;
using test::TempDir;

std::string ShippedPath() { return SourceConfigDir() + "/controller.yaml"; }

// The shipped file with robot and camera made absolute, so a copy loads from anywhere.
std::string ShippedTextWithAbsolutePaths() {
  std::string text = ReadText(ShippedPath());
  text = ReplaceOnce(text, "robot: robot.yaml", "robot: " + SourceConfigDir() + "/robot.yaml");
  text = ReplaceOnce(text, "camera: camera.yaml",
                     "camera: " + SourceConfigDir() + "/camera.yaml");
  text = ReplaceOnce(text, "target: target.yaml",
                     "target: " + SourceConfigDir() + "/target.yaml");
  text = ReplaceOnce(text, "bus: bus.yaml", "bus: " + SourceConfigDir() + "/bus.yaml");
  return text;
}

TEST(ControllerConfigTest, ShippedFileMatchesTheTestFixturesAndConstructsAController) {
  const ControllerConfig config = LoadControllerConfig(ShippedPath());
  const PbvsControllerOptions& o = config.controller;
  EXPECT_TRUE(o.X_EO_desired.isApprox(test::ShippedX_EO_desired(), 1e-12));
  EXPECT_TRUE(config.camera.X_EC.isApprox(test::ShippedX_EC(), 1e-12));
  const ExcitationOptions excitation = test::ShippedExcitation();
  EXPECT_EQ(o.excitation.motion.center_B, excitation.motion.center_B);
  EXPECT_EQ(o.excitation.motion.radii, excitation.motion.radii);
  EXPECT_EQ(o.excitation.motion.period, excitation.motion.period);
  EXPECT_EQ(o.excitation.approach_time, excitation.approach_time);
  EXPECT_DOUBLE_EQ(o.converged_translation, 0.0005);
  EXPECT_NEAR(o.converged_rotation, Degrees(0.5), 1e-15);
  EXPECT_DOUBLE_EQ(o.pose_timeout, 0.2);
  // The excitation ends on the model's covariance, planned around the target.
  EXPECT_EQ(o.model_convergence.min_updates, 0);
  EXPECT_TRUE(o.model_convergence.use_converged_flag);
  EXPECT_EQ(o.excitation_plan, ExcitationPlanKind::kTarget);
  EXPECT_EQ(o.priority, PbvsPriority::kTranslationFirst);
  EXPECT_NEAR(o.target_excitation.parallax.x(), Degrees(24.0), 1e-12);
  EXPECT_NEAR(o.target_excitation.parallax.y(), Degrees(16.0), 1e-12);
  // The dot sizes of target.yaml, by label, and the camera's intrinsics.
  ASSERT_EQ(o.dot_diameters.size(), 5u);
  EXPECT_DOUBLE_EQ(o.dot_diameters.at(3), 0.011);
  EXPECT_EQ(o.camera.width, config.camera.intrinsics.width);
  EXPECT_FALSE(o.gain.is_constant());
  EXPECT_EQ(config.command_rate_hz, 50.0);
  EXPECT_EQ(config.status_rate_hz, 10.0);
  // The same excitation as pbvs_excite's config.
  const std::string excite = ReadText(SourceConfigDir() + "/excite.yaml");
  EXPECT_TRUE(Contains(excite, "center: [0.379, -0.047, 0.27]"));
  EXPECT_TRUE(Contains(excite, "radii: [0.05, 0.03]"));

  const PbvsController controller(config.robot.arm, config.camera.X_EC,
                                  config.robot.home_position, o);
  EXPECT_TRUE(controller.startup_check().reachable) << controller.startup_check().message;
}

TEST(ControllerConfigTest, ShippedGoalKeepsEveryDotOfTheTargetInView) {
  const ControllerConfig config = LoadControllerConfig(ShippedPath());
  const TargetConfig target = LoadTargetConfig(SourceConfigDir() + "/target.yaml");
  const PinholeCamera camera(config.camera.intrinsics);
  // The target in the camera at the goal: X_CO* = X_EC^-1 * X_E*O.
  const Pose X_CO = config.camera.X_EC.inverse(Eigen::Isometry) * config.controller.X_EO_desired;
  Eigen::Vector2d low(1e9, 1e9), high(-1e9, -1e9);
  for (int i = 0; i < target.points_O.cols(); ++i) {
    const Vector3 p_C = X_CO * Vector3(target.points_O.col(i));
    ASSERT_GT(p_C.z(), 0.05) << "feature " << target.labels[i];
    const Vector2 uv = camera.Project(p_C);
    low = low.cwiseMin(uv);
    high = high.cwiseMax(uv);
  }
  // At least 80 px from every edge, so the tracker's windows stay in the image, and centred.
  EXPECT_GT(low.minCoeff(), 80.0);
  EXPECT_LT(high.x(), config.camera.intrinsics.width - 80.0);
  EXPECT_LT(high.y(), config.camera.intrinsics.height - 80.0);
  EXPECT_NEAR(0.5 * (low.x() + high.x()), config.camera.intrinsics.u0, 5.0);
  EXPECT_NEAR(0.5 * (low.y() + high.y()), config.camera.intrinsics.v0, 5.0);
}

TEST(ControllerConfigTest, EchoReloadsToTheSameOptions) {
  TempDir dir;
  const ControllerConfig config =
      LoadControllerConfig(dir.Write("controller.yaml", ShippedTextWithAbsolutePaths()));
  const std::string echo = ControllerConfigToYaml(config);
  const ControllerConfig again = LoadControllerConfig(dir.Write("echo.yaml", echo));
  EXPECT_EQ(ControllerConfigToYaml(again), echo);
  EXPECT_TRUE(again.controller.X_EO_desired.isApprox(config.controller.X_EO_desired, 1e-12));
  EXPECT_EQ(again.controller.gain.slope_at_zero, config.controller.gain.slope_at_zero);
  EXPECT_TRUE(Contains(echo, "gain: {at_zero: 4, at_infinity: 2, slope_at_zero: 10}"));
  EXPECT_TRUE(Contains(echo, "rpy_deg: [90, 0, 180]"));
}

TEST(ControllerConfigTest, ConstantGainAndDefaults) {
  TempDir dir;
  const std::string path = dir.Write("c.yaml",
      "robot: " + SourceConfigDir() + "/robot.yaml\n"
      "camera: " + SourceConfigDir() + "/camera.yaml\n"
      "desired: {X_EO: {translation: [0, 0, 0.15], rpy_deg: [90, 0, 180]}}\n"
      "gain: {constant: 0.5}\n"
      "excite: {motion: {center: [0.379, -0.047, 0.27], radii: [0.05, 0.03], period: 4}}\n");
  const ControllerConfig config = LoadControllerConfig(path);
  EXPECT_TRUE(config.controller.gain.is_constant());
  EXPECT_EQ(config.controller.gain.at_zero, 0.5);
  EXPECT_EQ(config.controller.velocity_limit_factor, PbvsControllerOptions().velocity_limit_factor);
  EXPECT_TRUE(Contains(ControllerConfigToYaml(config), "gain: {constant: 0.5}"));
}

TEST(ControllerConfigTest, ErrorsNameTheKeyAndWhatWasExpected) {
  TempDir dir;
  const std::string shipped = ShippedTextWithAbsolutePaths();
  const auto error_for = [&](const std::string& from, const std::string& to) {
    const std::string path = dir.Write("bad.yaml", ReplaceOnce(shipped, from, to));
    return ErrorOf<ConfigError>([&] { LoadControllerConfig(path); });
  };
  EXPECT_TRUE(Contains(error_for("status_rate_hz: 10", "status_rate_hz: 2"),
                       "key 'status_rate_hz': expected a rate in [10, 1000] Hz"));
  EXPECT_TRUE(Contains(error_for("gain: {at_zero: 4.0,", "gain: {constant: 1, at_zero: 4.0,"),
                       "either 'constant' or the adaptive"));
  EXPECT_TRUE(Contains(error_for("gain: {at_zero: 4.0,", "gain: {at_zero: 0.1,"),
                       "at_zero: expected a finite number >= at_infinity"));
  EXPECT_TRUE(Contains(error_for("timeouts: {pose: 0.2,", "timeouts: {pose: -1,"),
                       "pose_timeout: expected a number > 0 s, received -1"));
  EXPECT_TRUE(Contains(error_for("limits: {velocity_factor: 0.5", "limits: {velocity_factr: 0.5"),
                       "velocity_factr"));
  EXPECT_TRUE(Contains(error_for("period: 4.0                     # s", "period: 0.0 # s"),
                       "period"));
  EXPECT_TRUE(Contains(error_for("period: 4.0                  # s: the", "period: 0 # s: the"),
                       "target excitation period: expected a time > 0 s, received 0"));
  EXPECT_TRUE(Contains(error_for("  plan: target\n", "  plan: spiral\n"),
                       "key 'excite.plan': expected 'target' or 'base_ellipse', received 'spiral'"));
  EXPECT_TRUE(Contains(error_for("task_priority: translation_first", "task_priority: first"),
                       "expected 'translation_first' or 'none', received 'first'"));
}

}  // namespace
}  // namespace pbvs
