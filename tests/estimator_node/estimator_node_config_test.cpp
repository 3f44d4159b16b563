#include "estimator_node/estimator_node_config.h"

#include <string>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

// A node config beside the shipped files, so the file keys resolve as in config/.
EstimatorNodeConfig LoadText(const std::string& text) {
  return LoadEstimatorNodeConfig(YamlReader::FromString(
      "camera: " + test::SourceConfigDir() + "/camera.yaml\n" + "robot: " +
          test::SourceConfigDir() + "/robot.yaml\n" + "target: " + test::SourceConfigDir() +
          "/target.yaml\n" + "estimator: " + test::SourceConfigDir() + "/estimator.yaml\n" + text,
      "estimator_node.yaml"));
}

std::string ErrorOf(const std::string& text) {
  return test::ErrorOf<ConfigError>([&] { LoadText(text); });
}

void ExpectSameOptions(const EstimatorNodeOptions& a, const EstimatorNodeOptions& b) {
  EXPECT_EQ(a.joint_history.span_s, b.joint_history.span_s);
  EXPECT_EQ(a.max_wait_s, b.max_wait_s);
  EXPECT_EQ(a.max_extrapolation_s, b.max_extrapolation_s);
  EXPECT_EQ(a.max_buffered_frames, b.max_buffered_frames);
  EXPECT_EQ(a.reinit_after_lost_s, b.reinit_after_lost_s);
  EXPECT_EQ(a.nominal_frame_rate_hz, b.nominal_frame_rate_hz);
  EXPECT_EQ(a.model_republish_interval_s, b.model_republish_interval_s);
  EXPECT_EQ(a.publish_predictions, b.publish_predictions);
  EXPECT_EQ(a.joint_velocity_window_s, b.joint_velocity_window_s);
  EXPECT_EQ(a.prediction.sigma_multiplier, b.prediction.sigma_multiplier);
  EXPECT_EQ(a.prediction.margin_px, b.prediction.margin_px);
  EXPECT_EQ(a.prediction.min_half_size_px, b.prediction.min_half_size_px);
  EXPECT_EQ(a.prediction.max_half_size_px, b.prediction.max_half_size_px);
  EXPECT_EQ(a.prediction.include_model_covariance, b.prediction.include_model_covariance);
}

TEST(EstimatorNodeConfigTest, ShippedConfigLoadsTheFilesItNames) {
  const EstimatorNodeConfig config =
      LoadEstimatorNodeConfig(test::SourceConfigDir() + "/estimator_node.yaml");
  EXPECT_TRUE(Contains(config.camera_file, "config/camera.yaml"));
  EXPECT_TRUE(Contains(config.robot_file, "config/robot.yaml"));
  EXPECT_TRUE(Contains(config.target_file, "config/target.yaml"));
  EXPECT_TRUE(Contains(config.estimator_file, "config/estimator.yaml"));
  EXPECT_EQ(config.target.labels, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(config.robot.arm.joints.size(), 5u);
  EXPECT_EQ(config.estimator.pose_ekf.gate_chi2, 13.8);
  EXPECT_EQ(config.node.joint_history.span_s, 2.0);
  EXPECT_EQ(config.node.max_wait_s, 0.05);
  EXPECT_EQ(config.node.max_extrapolation_s, 0.02);
  EXPECT_EQ(config.node.reinit_after_lost_s, 2.0);
  EXPECT_EQ(config.node.prediction.sigma_multiplier, 3.0);
  EXPECT_TRUE(config.node.publish_predictions);
  EXPECT_NO_THROW(MakeEstimatorNode(config));
}

TEST(EstimatorNodeConfigTest, FileKeysDefaultToTheFilesBesideIt) {
  test::TempDir dir;
  const std::string path = dir.Write("node.yaml", "max_wait_s: 0.1\n");
  const std::string error = test::ErrorOf<ConfigError>([&] { LoadEstimatorNodeConfig(path); });
  EXPECT_TRUE(Contains(error, (dir.path() / "camera.yaml").string())) << error;
}

TEST(EstimatorNodeConfigTest, ValuesAndDefaults) {
  const EstimatorNodeConfig config =
      LoadText("max_wait_s: 0.1\nprediction: {max_half_size_px: 40}\n");
  EXPECT_EQ(config.node.max_wait_s, 0.1);
  EXPECT_EQ(config.node.prediction.max_half_size_px, 40.0);
  EXPECT_EQ(config.node.prediction.min_half_size_px, FeaturePredictionOptions().min_half_size_px);
  EXPECT_EQ(config.node.max_buffered_frames, EstimatorNodeOptions().max_buffered_frames);
}

TEST(EstimatorNodeConfigTest, InvalidValuesAndUnknownKeysAreRejected) {
  std::string error = ErrorOf("max_wait_s: -0.5\n");
  EXPECT_TRUE(Contains(error,
                       "estimator_node.yaml: top level: expected valid estimator node "
                       "options"));
  EXPECT_TRUE(Contains(error, "max_wait_s: expected a finite number >= 0, received -0.5"));
  error = ErrorOf("max_wiat_s: 0.1\n");
  EXPECT_TRUE(Contains(error, "key 'max_wiat_s'"));
  EXPECT_TRUE(Contains(error, "the unknown key"));
  error = ErrorOf("prediction: {min_half_size_px: 30, max_half_size_px: 20}\n");
  EXPECT_TRUE(Contains(error, "key 'prediction'"));
  EXPECT_TRUE(Contains(error, "max_half_size_px"));
  error = ErrorOf("prediction: {sigma: 3}\n");
  EXPECT_TRUE(Contains(error, "key 'prediction.sigma'"));
  error = ErrorOf("max_buffered_frames: 0\n");
  EXPECT_TRUE(Contains(error, "max_buffered_frames: expected >= 1, received 0"));
  error = ErrorOf("joint_velocity_window_s: 0\n");
  EXPECT_TRUE(Contains(error, "joint_velocity_window_s: expected a finite number of seconds > 0"));
}

TEST(EstimatorNodeConfigTest, YamlEchoReloadsToTheSameOptions) {
  const EstimatorNodeConfig shipped =
      LoadEstimatorNodeConfig(test::SourceConfigDir() + "/estimator_node.yaml");
  ExpectSameOptions(LoadText(EstimatorNodeOptionsToYaml(shipped.node)).node, shipped.node);
  EstimatorNodeOptions o;
  o.joint_history.span_s = 1.0 / 3.0;
  o.max_wait_s = 0.07;
  o.max_extrapolation_s = 0.001;
  o.max_buffered_frames = 3;
  o.reinit_after_lost_s = 0.0;
  o.nominal_frame_rate_hz = 29.97;
  o.model_republish_interval_s = 0.0;
  o.publish_predictions = false;
  o.joint_velocity_window_s = 0.08;
  o.prediction.sigma_multiplier = 2.5;
  o.prediction.margin_px = 0.1 + 0.2;
  o.prediction.min_half_size_px = 4.0;
  o.prediction.max_half_size_px = 80.0;
  o.prediction.include_model_covariance = false;
  ExpectSameOptions(LoadText(EstimatorNodeOptionsToYaml(o)).node, o);
  EXPECT_TRUE(Contains(EstimatorNodeOptionsToYaml(shipped.node), "max_wait_s: 0.05\n"));
}

}  // namespace
}  // namespace pbvs
