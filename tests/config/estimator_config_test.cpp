#include "config/estimator_config.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

constexpr char kSource[] = "estimator.yaml";

EstimatorOptions Load(const std::string& text) {
  return LoadEstimatorOptions(YamlReader::FromString(text, kSource));
}

std::string ErrorOf(const std::string& text) {
  return test::ErrorOf<ConfigError>([&] { Load(text); });
}

void ExpectMessage(const std::string& message, const std::string& where,
                   const std::string& expected, const std::string& received) {
  EXPECT_TRUE(Contains(message, std::string(kSource) + ": " + where + ": expected "));
  EXPECT_TRUE(Contains(message, expected));
  EXPECT_TRUE(Contains(message, ", received " + received));
}

// Every option the YAML can set, field by field.
void ExpectSameOptions(const EstimatorOptions& a, const EstimatorOptions& b) {
  EXPECT_EQ(a.initialization, b.initialization);
  EXPECT_EQ(a.target_plane_height, b.target_plane_height);
  EXPECT_EQ(a.model_update_interval, b.model_update_interval);
  EXPECT_EQ(a.min_parallax_deg, b.min_parallax_deg);
  EXPECT_EQ(a.init_min_parallax_deg, b.init_min_parallax_deg);
  EXPECT_EQ(a.rough_initial_model_std, b.rough_initial_model_std);
  EXPECT_EQ(a.midpoint_initial_model_std, b.midpoint_initial_model_std);
  EXPECT_EQ(a.model_converged_std, b.model_converged_std);
  EXPECT_EQ(a.lost_timeout, b.lost_timeout);
  EXPECT_EQ(a.midpoint_after_rough, b.midpoint_after_rough);
  EXPECT_EQ(a.rough.roll_step_deg, b.rough.roll_step_deg);
  EXPECT_EQ(a.rough.refine_roll, b.rough.refine_roll);
  EXPECT_EQ(a.pose_ekf.pixel_std, b.pose_ekf.pixel_std);
  EXPECT_EQ(a.pose_ekf.process_noise.linear_acceleration_psd,
            b.pose_ekf.process_noise.linear_acceleration_psd);
  EXPECT_EQ(a.pose_ekf.process_noise.angular_acceleration_psd,
            b.pose_ekf.process_noise.angular_acceleration_psd);
  EXPECT_EQ(a.pose_ekf.initial_position_std, b.pose_ekf.initial_position_std);
  EXPECT_EQ(a.pose_ekf.initial_angle_std, b.pose_ekf.initial_angle_std);
  EXPECT_EQ(a.pose_ekf.initial_linear_rate_std, b.pose_ekf.initial_linear_rate_std);
  EXPECT_EQ(a.pose_ekf.initial_angular_rate_std, b.pose_ekf.initial_angular_rate_std);
  EXPECT_EQ(a.pose_ekf.min_features, b.pose_ekf.min_features);
  EXPECT_EQ(a.pose_ekf.gate_chi2, b.pose_ekf.gate_chi2);
  EXPECT_EQ(a.model_ekf.measurement_noise_scale, b.model_ekf.measurement_noise_scale);
  EXPECT_EQ(a.model_ekf.frame_noise, b.model_ekf.frame_noise);
  EXPECT_EQ(a.model_update_pairs, b.model_update_pairs);
  EXPECT_EQ(a.overlapping_pairs_noise_scale, b.overlapping_pairs_noise_scale);
  EXPECT_EQ(a.retry_skipped_updates, b.retry_skipped_updates);
  EXPECT_EQ(a.model_ekf.estimate_target_pose, b.model_ekf.estimate_target_pose);
  EXPECT_EQ(a.model_ekf.initial_target_position_std, b.model_ekf.initial_target_position_std);
  EXPECT_EQ(a.model_ekf.initial_target_angle_std, b.model_ekf.initial_target_angle_std);
  EXPECT_EQ(a.model_ekf.relinearisation_window, b.model_ekf.relinearisation_window);
  EXPECT_EQ(a.model_ekf.noise_at_estimate, b.model_ekf.noise_at_estimate);
  EXPECT_EQ(a.nis_monitor.window, b.nis_monitor.window);
  EXPECT_EQ(a.nis_monitor.false_alarm, b.nis_monitor.false_alarm);
}

TEST(EstimatorConfigTest, ShippedConfigLoads) {
  const EstimatorOptions o =
      LoadEstimatorOptions(test::SourceConfigDir() + "/estimator.yaml");
  EXPECT_EQ(o.initialization, InitializationMethod::kRough);
  EXPECT_EQ(o.model_update_interval, 60);
  EXPECT_EQ(o.min_parallax_deg, 2.0);
  EXPECT_EQ(o.init_min_parallax_deg, 5.0);
  EXPECT_EQ(o.rough_initial_model_std, 0.02);
  EXPECT_EQ(o.model_converged_std, 0.0005);
  EXPECT_EQ(o.rough.roll_step_deg, 1.0);
  EXPECT_TRUE(o.rough.refine_roll);
  EXPECT_EQ(o.pose_ekf.pixel_std, 0.5);
  EXPECT_EQ(o.pose_ekf.initial_angle_std, 0.7);
  EXPECT_EQ(o.pose_ekf.min_features, 3);
  EXPECT_EQ(o.pose_ekf.gate_chi2, 13.8);
  EXPECT_FALSE(o.midpoint_after_rough);
  // No fitted factor: every view in one pair, R_k at the estimate, the pairs re-linearised.
  EXPECT_EQ(o.model_ekf.measurement_noise_scale, 1.0);
  EXPECT_TRUE(o.model_ekf.frame_noise);
  EXPECT_EQ(o.model_update_pairs, ModelUpdatePairs::kDisjoint);
  EXPECT_TRUE(o.model_ekf.estimate_target_pose);  // ours; estimator_paper.yaml is the paper's
  EXPECT_TRUE(o.model_ekf.noise_at_estimate);
  EXPECT_EQ(o.model_ekf.relinearisation_window, 30);
  EXPECT_EQ(o.nis_monitor.window, 30);
  EXPECT_EQ(o.nis_monitor.false_alarm, 0.001);
}

TEST(EstimatorConfigTest, EveryShippedVariantLoads) {
  for (const char* name : {"estimator_paper.yaml", "estimator_paper_pairs.yaml",
                           "estimator_all_images.yaml", "estimator_disjoint.yaml",
                           "estimator_every_frame.yaml", "estimator_ego_motion.yaml",
                           "estimator_ego_motion_tight.yaml"}) {
    EXPECT_NO_THROW(LoadEstimatorOptions(test::SourceConfigDir() + "/" + name)) << name;
  }
  const EstimatorOptions before =
      LoadEstimatorOptions(test::SourceConfigDir() + "/estimator_paper_pairs.yaml");
  EXPECT_EQ(before.model_update_pairs, ModelUpdatePairs::kPaper);
  EXPECT_EQ(before.model_ekf.measurement_noise_scale, 2.0);
}

TEST(EstimatorConfigTest, TheNisMonitorIsReadAndChecked) {
  const EstimatorOptions o = Load("nis_monitor: {window: 12, false_alarm: 0.01}\n");
  EXPECT_EQ(o.nis_monitor.window, 12);
  EXPECT_EQ(o.nis_monitor.false_alarm, 0.01);
  try {
    Load("nis_monitor: {window: -2}\n");
    ADD_FAILURE() << "a negative window was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("received -2"), std::string::npos) << e.what();
  }
}

TEST(EstimatorConfigTest, EmptyFileGivesTheDefaults) {
  ExpectSameOptions(Load(""), EstimatorOptions());
}

TEST(EstimatorConfigTest, ValuesAreRead) {
  const EstimatorOptions o = Load(
      "initialization: midpoint\n"
      "target_plane_height: 0.015\n"
      "model_update_interval: 30\n"
      "rough: {roll_step_deg: 2.0, refine_roll: false}\n"
      "pose_ekf: {pixel_std: 1.5, min_features: 4, linear_acceleration_psd: 0.2}\n"
      "model_ekf: {frame_noise: false, measurement_noise_scale: 2.0}\n");
  EXPECT_EQ(o.initialization, InitializationMethod::kMidpoint);
  EXPECT_EQ(o.target_plane_height, 0.015);
  EXPECT_EQ(o.model_update_interval, 30);
  EXPECT_EQ(o.rough.roll_step_deg, 2.0);
  EXPECT_FALSE(o.rough.refine_roll);
  EXPECT_EQ(o.pose_ekf.pixel_std, 1.5);
  EXPECT_EQ(o.pose_ekf.min_features, 4);
  EXPECT_EQ(o.pose_ekf.process_noise.linear_acceleration_psd, 0.2);
  EXPECT_FALSE(o.model_ekf.frame_noise);
  EXPECT_EQ(o.model_ekf.measurement_noise_scale, 2.0);
  // Keys left out keep their defaults.
  EXPECT_EQ(o.lost_timeout, EstimatorOptions().lost_timeout);
  EXPECT_FALSE(o.midpoint_after_rough);
  EXPECT_TRUE(Load("midpoint_after_rough: true\n").midpoint_after_rough);
}

TEST(EstimatorConfigTest, ModelUpdatePairsAndTargetPoseAreRead) {
  const EstimatorOptions o = Load(
      "model_update_pairs: every_frame\n"
      "overlapping_pairs_noise_scale: 3.5\n"
      "model_ekf: {estimate_target_pose: true, initial_target_position_std: 0.1,\n"
      "            initial_target_angle_std: 0.25}\n");
  EXPECT_EQ(o.model_update_pairs, ModelUpdatePairs::kEveryFrame);
  EXPECT_EQ(o.overlapping_pairs_noise_scale, 3.5);
  EXPECT_TRUE(o.model_ekf.estimate_target_pose);
  EXPECT_EQ(o.model_ekf.initial_target_position_std, 0.1);
  EXPECT_EQ(o.model_ekf.initial_target_angle_std, 0.25);
  EXPECT_EQ(Load("model_update_pairs: disjoint\n").model_update_pairs, ModelUpdatePairs::kDisjoint);
  EXPECT_EQ(Load("model_update_pairs: paper\n").model_update_pairs, ModelUpdatePairs::kPaper);
}

TEST(EstimatorConfigTest, BadModelUpdatePairsAndTargetPoseValues) {
  ExpectMessage(ErrorOf("model_update_pairs: sometimes\n"), "key 'model_update_pairs'",
                "'paper', 'every_frame' or 'disjoint'", "'sometimes'");
  ExpectMessage(ErrorOf("overlapping_pairs_noise_scale: 0.5\n"), "top level",
                "valid estimator options",
                "estimator: overlapping_pairs_noise_scale: expected a finite number "
                ">= 1, received 0.5");
  ExpectMessage(ErrorOf("model_ekf: {initial_target_angle_std: -0.1}\n"), "key 'model_ekf'",
                "valid model EKF options",
                "model EKF: initial_target_angle_std: expected a finite number > 0, received -0.1");
  ExpectMessage(ErrorOf("model_ekf: {estimate_target_pose: yes please}\n"),
                "key 'model_ekf.estimate_target_pose'", "true or false", "yes please");
}

TEST(EstimatorConfigTest, ShippedVariantsLoad) {
  const EstimatorOptions every =
      LoadEstimatorOptions(test::SourceConfigDir() + "/estimator_every_frame.yaml");
  EXPECT_EQ(every.model_update_pairs, ModelUpdatePairs::kEveryFrame);
  const EstimatorOptions disjoint =
      LoadEstimatorOptions(test::SourceConfigDir() + "/estimator_disjoint.yaml");
  EXPECT_EQ(disjoint.model_update_pairs, ModelUpdatePairs::kDisjoint);
  const EstimatorOptions all =
      LoadEstimatorOptions(test::SourceConfigDir() + "/estimator_all_images.yaml");
  EXPECT_EQ(all.model_update_pairs, ModelUpdatePairs::kDisjoint);
  EXPECT_TRUE(all.model_ekf.estimate_target_pose);
  const EstimatorOptions paper =
      LoadEstimatorOptions(test::SourceConfigDir() + "/estimator_paper.yaml");
  EXPECT_EQ(paper.model_update_pairs, ModelUpdatePairs::kPaper);
  EXPECT_FALSE(paper.model_ekf.estimate_target_pose);
}

TEST(EstimatorConfigTest, UnknownInitialization) {
  ExpectMessage(ErrorOf("initialization: kalman\n"), "key 'initialization'",
                "'rough' or 'midpoint'", "'kalman'");
}

TEST(EstimatorConfigTest, NegativePixelStd) {
  ExpectMessage(ErrorOf("pose_ekf: {pixel_std: -1.0}\n"), "key 'pose_ekf'",
                "valid pose EKF options", "pose EKF: pixel_std: expected");
  EXPECT_TRUE(Contains(ErrorOf("pose_ekf: {pixel_std: -1.0}\n"), "-1"));
}

TEST(EstimatorConfigTest, OtherInvalidValues) {
  ExpectMessage(ErrorOf("model_update_interval: 0\n"), "top level", "valid estimator options",
                "estimator: model_update_interval: expected >= 1 frame, received 0");
  EXPECT_TRUE(Contains(ErrorOf("lost_timeout: -0.5\n"), "lost_timeout"));
  EXPECT_TRUE(Contains(ErrorOf("rough: {roll_step_deg: 0}\n"), "key 'rough': expected "));
  EXPECT_TRUE(
      Contains(ErrorOf("model_ekf: {measurement_noise_scale: -1}\n"), "key 'model_ekf': "));
  ExpectMessage(ErrorOf("model_update_interval: 2.5\n"), "key 'model_update_interval'",
                "an integer", "2.5");
  ExpectMessage(ErrorOf("rough: {refine_roll: sometimes}\n"), "key 'rough.refine_roll'",
                "true or false", "sometimes");
  ExpectMessage(ErrorOf("target_plane_height: .nan\n"), "key 'target_plane_height'",
                "a finite number", ".nan");
}

TEST(EstimatorConfigTest, UnknownKeysAreRejected) {
  ExpectMessage(ErrorOf("model_update_intervall: 60\n"), "key 'model_update_intervall'",
                "one of the known keys {initialization, ", "the unknown key");
  ExpectMessage(ErrorOf("pose_ekf: {pixel_sd: 0.5}\n"), "key 'pose_ekf.pixel_sd'",
                "one of the known keys {pixel_std, ", "the unknown key 'pixel_sd'");
  ExpectMessage(ErrorOf("rough: {roll_step: 1}\n"), "key 'rough.roll_step'", "roll_step_deg",
                "the unknown key 'roll_step'");
  ExpectMessage(ErrorOf("model_ekf: {noise_scale: 1}\n"), "key 'model_ekf.noise_scale'",
                "measurement_noise_scale", "the unknown key 'noise_scale'");
}

TEST(EstimatorConfigTest, YamlEchoReloadsToTheSameOptions) {
  const EstimatorOptions shipped =
      LoadEstimatorOptions(test::SourceConfigDir() + "/estimator.yaml");
  ExpectSameOptions(Load(EstimatorOptionsToYaml(shipped)), shipped);

  // Values that need all 17 significant digits, and the non-default enum and bools.
  EstimatorOptions o;
  o.initialization = InitializationMethod::kMidpoint;
  o.target_plane_height = 0.1 + 0.2;
  o.model_update_interval = 17;
  o.min_parallax_deg = M_PI;
  o.init_min_parallax_deg = 5.0 / 3.0;
  o.rough_initial_model_std = 1.0 / 7.0;
  o.midpoint_initial_model_std = 1e-3 / 3.0;
  o.model_converged_std = 2.0 / 3.0 * 1e-3;
  o.lost_timeout = std::sqrt(2.0);
  o.midpoint_after_rough = true;
  o.rough.roll_step_deg = 0.7;
  o.rough.refine_roll = false;
  o.pose_ekf.pixel_std = 0.123456789012345678;
  o.pose_ekf.process_noise.linear_acceleration_psd = 1.0 / 9.0;
  o.pose_ekf.process_noise.angular_acceleration_psd = 1e-7 / 3.0;
  o.pose_ekf.initial_position_std = 0.0301;
  o.pose_ekf.initial_angle_std = M_PI / 5.0;
  o.pose_ekf.initial_linear_rate_std = 0.051;
  o.pose_ekf.initial_angular_rate_std = 0.31;
  o.pose_ekf.min_features = 4;
  o.pose_ekf.gate_chi2 = 9.21034037;
  o.model_ekf.measurement_noise_scale = 4.0 / 3.0;
  o.model_ekf.frame_noise = false;
  o.model_update_pairs = ModelUpdatePairs::kDisjoint;
  o.overlapping_pairs_noise_scale = 1.0 + 1.0 / 3.0;
  o.retry_skipped_updates = false;
  o.model_ekf.estimate_target_pose = true;
  o.model_ekf.initial_target_position_std = 0.1 / 3.0;
  o.model_ekf.initial_target_angle_std = M_PI / 7.0;
  const std::string yaml = EstimatorOptionsToYaml(o);
  ExpectSameOptions(LoadEstimatorOptions(YamlReader::FromString(yaml, "echo")), o);
  // The echo is for people too: short values stay short.
  EXPECT_TRUE(Contains(EstimatorOptionsToYaml(shipped), "pose_ekf:\n  pixel_std: 0.5\n"));
  EXPECT_TRUE(Contains(EstimatorOptionsToYaml(shipped), "model_converged_std: 0.0005\n"));
}

}  // namespace
}  // namespace pbvs
