#include "experiment/scenario.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::ReplaceOnce;

std::string ScenarioPath(const std::string& name) {
  return test::SourceConfigDir() + "/scenarios/" + name + ".yaml";
}

// The file references of a scenario written outside the source tree.
std::string ConfigReferences() {
  const std::string dir = test::SourceConfigDir();
  return "camera: " + dir + "/camera.yaml\n" + "robot: " + dir + "/robot.yaml\n" +
         "target: " + dir + "/target.yaml\n" + "estimator: " + dir + "/estimator.yaml\n";
}

std::string TwoViewText() {
  return "name: two\n"
         "kind: two_view\n" +
         ConfigReferences() +
         "world:\n"
         "  X_BO: {translation: [0.35, -0.07, 0.015], rpy_deg: [20.0, 0.0, 0.0]}\n"
         "two_view:\n"
         "  views:\n"
         "    - {camera_position: [0.33, -0.06, 0.27]}\n"
         "    - {camera_position: [0.43, -0.035, 0.27], yaw_deg: 10.0}\n";
}

std::string DekfText() {
  return "name: moving\n"
         "kind: dekf\n" +
         ConfigReferences() +
         "world:\n"
         "  X_BO: {translation: [0.35, -0.07, 0.015], rpy: [0.0, 0.0, 0.0]}\n"
         "dekf:\n"
         "  duration: 30.0\n"
         "  motion: {center: [0.38, -0.05, 0.27], radii: [0.05, 0.03], period: 4.0}\n";
}

// Writes `text` as a scenario file in `dir` and returns its load error.
std::string ErrorOf(const test::TempDir& dir, const std::string& text) {
  const std::string file = dir.Write("scenario.yaml", text);
  return test::ErrorOf<ConfigError>([&] { LoadScenario(file); });
}

void ExpectMessage(const test::TempDir& dir, const std::string& message,
                   const std::string& key_path, const std::string& expected,
                   const std::string& received) {
  const std::string file = (dir.path() / "scenario.yaml").string();
  EXPECT_TRUE(Contains(message, file + ": key '" + key_path + "': expected "));
  EXPECT_TRUE(Contains(message, expected));
  EXPECT_TRUE(Contains(message, ", received " + received));
}

TEST(ScenarioTest, PaperTable1) {
  const Scenario s = LoadScenario(ScenarioPath("paper_table1"));
  EXPECT_EQ(s.name, "paper_table1");
  EXPECT_EQ(s.kind, ScenarioKind::kTwoView);
  EXPECT_EQ(s.file, ScenarioPath("paper_table1"));
  EXPECT_FALSE(s.description.empty());
  EXPECT_EQ(s.trials, 100);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.pixel_noise_std, 0.5);
  EXPECT_EQ(s.encoder_resolution, 1e-4);
  ASSERT_EQ(s.views.size(), 2u);
  EXPECT_TRUE(s.views[0].camera_position_B.isApprox(Vector3(0.33, -0.06, 0.27)));
  EXPECT_TRUE(s.views[1].camera_position_B.isApprox(Vector3(0.43, -0.035, 0.27)));
  EXPECT_EQ(s.views[0].yaw, 0.0);
  EXPECT_EQ(s.views[1].yaw, 0.0);
  // The referenced configs, relative to the scenario file.
  EXPECT_EQ(s.camera.intrinsics.px, 800.0);
  EXPECT_EQ(s.robot.arm.joints.size(), 5u);
  EXPECT_EQ(s.target.layout().num_free(), 9);
  EXPECT_EQ(s.estimator.model_update_interval, 60);
  EXPECT_TRUE(s.X_BO.translation().isApprox(Vector3(0.35, -0.07, 0.015)));
  EXPECT_TRUE(
      s.X_BO.linear().isApprox(RotationFromRpy(Vector3(20.0 * M_PI / 180.0, 0.0, 0.0)), 1e-12));
}

TEST(ScenarioTest, PaperTable2) {
  const Scenario s = LoadScenario(ScenarioPath("paper_table2"));
  EXPECT_EQ(s.name, "paper_table2");
  EXPECT_EQ(s.kind, ScenarioKind::kTwoView);
  EXPECT_EQ(s.trials, 100);
  ASSERT_EQ(s.views.size(), 2u);
  EXPECT_TRUE(s.views[0].camera_position_B.isApprox(Vector3(0.37, -0.05, 0.27)));
  EXPECT_TRUE(s.views[1].camera_position_B.isApprox(Vector3(0.36847, -0.03835, 0.27)));
  EXPECT_NEAR(s.views[1].yaw, 15.0 * M_PI / 180.0, 1e-15);
}

TEST(ScenarioTest, PaperDekf) {
  const Scenario s = LoadScenario(ScenarioPath("paper_dekf"));
  EXPECT_EQ(s.name, "paper_dekf");
  EXPECT_EQ(s.kind, ScenarioKind::kDecoupledEkf);
  EXPECT_EQ(s.trials, 100);
  EXPECT_TRUE(s.views.empty());
  EXPECT_EQ(s.duration, 60.0);
  EXPECT_EQ(s.camera_rate, 30.0);
  EXPECT_TRUE(s.motion.center_B.isApprox(Vector3(0.379, -0.047, 0.27)));
  EXPECT_TRUE(s.motion.radii.isApprox(Eigen::Vector2d(0.05, 0.03)));
  EXPECT_EQ(s.motion.period, 4.0);
  EXPECT_EQ(s.motion.yaw, 0.0);
  EXPECT_EQ(s.evaluation.converge_rms, 0.001);
  EXPECT_EQ(s.evaluation.converge_within, 20.0);
  EXPECT_EQ(s.evaluation.final_rms, 0.0005);
  EXPECT_EQ(s.evaluation.pose_error_after, 20.0);
}

TEST(ScenarioTest, DefaultsOfAWrittenScenario) {
  const test::TempDir dir;
  const Scenario two = LoadScenario(dir.Write("two.yaml", TwoViewText()));
  EXPECT_EQ(two.trials, 1);
  EXPECT_EQ(two.seed, 1u);
  EXPECT_EQ(two.description, "");
  // Without a noise section the camera's and the robot's own noise apply.
  EXPECT_EQ(two.pixel_noise_std, two.camera.pixel_noise_std);
  EXPECT_EQ(two.encoder_resolution, two.robot.encoder_resolution);
  EXPECT_NEAR(two.views[1].yaw, 10.0 * M_PI / 180.0, 1e-15);

  const Scenario moving = LoadScenario(dir.Write("moving.yaml", DekfText()));
  EXPECT_EQ(moving.kind, ScenarioKind::kDecoupledEkf);
  EXPECT_EQ(moving.duration, 30.0);
  EXPECT_EQ(moving.camera_rate, 30.0);
  EXPECT_EQ(moving.evaluation.pose_error_after, ScenarioEvaluation().pose_error_after);
}

TEST(ScenarioTest, RelativeReferencesResolveAgainstTheScenarioFile) {
  const test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "scenarios");
  for (const char* name : {"camera.yaml", "robot.yaml", "target.yaml", "estimator.yaml"}) {
    std::filesystem::copy_file(test::SourceConfigDir() + "/" + name, dir.path() / name);
  }
  std::string text = TwoViewText();
  text = ReplaceOnce(text, test::SourceConfigDir() + "/camera.yaml", "../camera.yaml");
  text = ReplaceOnce(text, test::SourceConfigDir() + "/robot.yaml", "../robot.yaml");
  const Scenario s = LoadScenario(dir.Write("scenarios/s.yaml", text));
  EXPECT_EQ(s.robot.arm.joints.size(), 5u);
}

TEST(ScenarioTest, CameraViewLooksStraightDown) {
  CameraView view;
  view.camera_position_B = Vector3(0.3, -0.1, 0.27);
  view.yaw = 0.0;
  const Pose X_BC = view.X_BC();
  EXPECT_TRUE(X_BC.translation().isApprox(view.camera_position_B));
  EXPECT_TRUE(X_BC.linear().isApprox(Vector3(1.0, -1.0, -1.0).asDiagonal().toDenseMatrix(),
                                     1e-12));
  view.yaw = M_PI / 2.0;
  const Matrix3 R = view.X_BC().linear();
  EXPECT_TRUE(R.col(2).isApprox(-Vector3::UnitZ(), 1e-12));  // optical axis down
  EXPECT_TRUE(R.col(0).isApprox(Vector3::UnitY(), 1e-12));   // image x turned by the yaw
}

TEST(ScenarioTest, MissingScenarioFile) {
  const test::TempDir dir;
  const std::string file = (dir.path() / "absent.yaml").string();
  const std::string message = test::ErrorOf<ConfigError>([&] { LoadScenario(file); });
  EXPECT_TRUE(Contains(message, file));
  EXPECT_TRUE(Contains(message, "no such file"));
}

TEST(ScenarioTest, MissingReferencedFileIsNamed) {
  const test::TempDir dir;
  const std::string text = ReplaceOnce(TwoViewText(), test::SourceConfigDir() + "/robot.yaml",
                                       "missing_robot.yaml");
  const std::string message = ErrorOf(dir, text);
  const std::string missing = (dir.path() / "missing_robot.yaml").string();
  ExpectMessage(dir, message, "robot", "an existing config file", "'" + missing + "'");
}

TEST(ScenarioTest, ErrorsInAReferencedFileNameThatFile) {
  const test::TempDir dir;
  const std::string target =
      dir.Write("target.yaml", "features: []\nframe: {origin: 1, axis: 2, plane: 3}\n");
  const std::string text =
      ReplaceOnce(TwoViewText(), test::SourceConfigDir() + "/target.yaml", target);
  EXPECT_TRUE(Contains(ErrorOf(dir, text), target + ": key 'features': expected at least 3"));
}

TEST(ScenarioTest, WrongNumberOfViews) {
  const test::TempDir dir;
  const std::string three = ReplaceOnce(TwoViewText(), "  views:\n",
                                        "  views:\n    - {camera_position: [0.4, 0.0, 0.27]}\n");
  ExpectMessage(dir, ErrorOf(dir, three), "two_view.views", "exactly 2 views", "3");
  const std::string one =
      ReplaceOnce(TwoViewText(), "    - {camera_position: [0.33, -0.06, 0.27]}\n", "");
  ExpectMessage(dir, ErrorOf(dir, one), "two_view.views", "exactly 2 views", "1");
  const std::string bad_view =
      ReplaceOnce(TwoViewText(), "[0.33, -0.06, 0.27]", "[0.33, -0.06]");
  ExpectMessage(dir, ErrorOf(dir, bad_view), "two_view.views[0].camera_position",
                "a list of 3 numbers", "a list of 2");
}

TEST(ScenarioTest, BadKind) {
  const test::TempDir dir;
  ExpectMessage(dir, ErrorOf(dir, ReplaceOnce(TwoViewText(), "two_view\n", "three_view\n")),
                "kind", "'two_view' or 'dekf'", "'three_view'");
  // A kind whose section is missing.
  ExpectMessage(dir, ErrorOf(dir, ReplaceOnce(TwoViewText(), "kind: two_view", "kind: dekf")),
                "dekf", "a value", "nothing (key missing)");
}

TEST(ScenarioTest, OtherValueErrors) {
  const test::TempDir dir;
  ExpectMessage(dir, ErrorOf(dir, TwoViewText() + "trials: 0\n"), "trials", "at least 1", "0");
  ExpectMessage(dir, ErrorOf(dir, TwoViewText() + "seed: -2\n"), "seed", "an integer >= 0",
                "-2");
  ExpectMessage(dir, ErrorOf(dir, TwoViewText() + "noise: {pixel_std: -0.5}\n"),
                "noise.pixel_std", "a std >= 0 px", "-0.5");
  ExpectMessage(dir, ErrorOf(dir, TwoViewText() + "noise: {encoder_resolution: -1}\n"),
                "noise.encoder_resolution", "a step >= 0 rad", "-1");
  ExpectMessage(dir, ErrorOf(dir, ReplaceOnce(DekfText(), "period: 4.0", "period: 0")),
                "dekf.motion.period", "> 0", "0");
  ExpectMessage(dir, ErrorOf(dir, ReplaceOnce(DekfText(), "duration: 30.0", "duration: -1")),
                "dekf.duration", "a number > 0", "-1");
  ExpectMessage(dir, ErrorOf(dir, ReplaceOnce(DekfText(), "name: moving\n", "")), "name",
                "a value", "nothing (key missing)");
}

TEST(ScenarioTest, PoseErrorWindowMustFallInsideTheRun) {
  const test::TempDir dir;
  const std::string late =
      DekfText() + "  evaluation: {pose_error_after: 30.0}\n";
  ExpectMessage(dir, ErrorOf(dir, late), "dekf.evaluation.pose_error_after",
                "a time before the end of the run", "30");
  // Also when the window starts at its default (20 s).
  ExpectMessage(dir, ErrorOf(dir, ReplaceOnce(DekfText(), "duration: 30.0", "duration: 10.0")),
                "dekf.duration", "a run longer than evaluation.pose_error_after", "10");
}

TEST(ScenarioTest, EstimatorsStartAndBundleAdjustment) {
  const test::TempDir dir;
  // Without a list: the decoupled EKF and the ideal-model filter, no batch solution.
  const Scenario plain = LoadScenario(dir.Write("plain.yaml", DekfText()));
  ASSERT_EQ(plain.estimators.size(), 2u);
  EXPECT_EQ(plain.estimators[0].name, "dekf");
  EXPECT_EQ(plain.estimators[1].name, "ideal_model");
  EXPECT_EQ(plain.start.method, StartMethod::kEstimatorConfig);
  EXPECT_FALSE(plain.bundle_adjustment_consumed);
  EXPECT_FALSE(plain.bundle_adjustment_all);

  const std::string text =
      DekfText() +
      "  start: {method: perturbed_truth, model_std: 0.004, position_std: 0.02, "
      "angle_std_deg: 3}\n"
      "  bundle_adjustment: {consumed_views: true, all_images: true}\n"
      "  estimators:\n"
      "    - {method: dekf}\n"
      "    - {name: dekf_ego, method: dekf, estimator: " +
      test::SourceConfigDir() + "/estimator_ego_motion.yaml}\n";
  const Scenario s = LoadScenario(dir.Write("full.yaml", text));
  EXPECT_EQ(s.start.method, StartMethod::kPerturbedTruth);
  EXPECT_EQ(s.start.model_std, 0.004);
  EXPECT_EQ(s.start.position_std, 0.02);
  EXPECT_NEAR(s.start.angle_std, 3.0 * M_PI / 180.0, 1e-15);
  EXPECT_TRUE(s.bundle_adjustment_consumed);
  EXPECT_TRUE(s.bundle_adjustment_all);
  ASSERT_EQ(s.estimators.size(), 2u);
  EXPECT_EQ(s.estimators[0].name, "dekf");  // the method names an unnamed entry
  EXPECT_FALSE(s.estimators[0].options.pose_ekf.ego_motion);
  EXPECT_EQ(s.estimators[1].name, "dekf_ego");
  EXPECT_TRUE(s.estimators[1].options.pose_ekf.ego_motion);  // its own estimator file
}

TEST(ScenarioTest, EstimatorAndStartErrors) {
  const test::TempDir dir;
  ExpectMessage(dir, ErrorOf(dir, DekfText() + "  estimators: [{method: kalman}]\n"),
                "dekf.estimators[0].method", "an estimator method", "\"kalman\"");
  ExpectMessage(dir,
                ErrorOf(dir, DekfText() + "  estimators: [{method: dekf}, {method: dekf}]\n"),
                "dekf.estimators[1].name", "a name no other estimator", "'dekf' twice");
  ExpectMessage(dir, ErrorOf(dir, DekfText() + "  estimators: []\n"), "dekf.estimators",
                "at least one estimator", "none");
  ExpectMessage(dir, ErrorOf(dir, DekfText() + "  start: {method: oracle}\n"),
                "dekf.start.method", "'estimator', 'rough', 'midpoint' or 'perturbed_truth'",
                "'oracle'");
  ExpectMessage(dir, ErrorOf(dir, DekfText() + "  start: {method: rough, model_std: 0}\n"),
                "dekf.start.model_std", "a number > 0", "0");
  ExpectMessage(dir, ErrorOf(dir, DekfText() + "  bundle_adjustment: {views: all}\n"),
                "dekf.bundle_adjustment.views", "one of the known keys",
                "the unknown key 'views'");
  ExpectMessage(dir, ErrorOf(dir, DekfText() + "  evaluation: {divergence_rms: -1}\n"),
                "dekf.evaluation.divergence_rms", "a number > 0", "-1");
}

TEST(ScenarioTest, UnknownKeys) {
  const test::TempDir dir;
  ExpectMessage(dir, ErrorOf(dir, TwoViewText() + "trails: 3\n"), "trails",
                "one of the known keys {name, ", "the unknown key 'trails'");
  ExpectMessage(dir, ErrorOf(dir, ReplaceOnce(TwoViewText(), "yaw_deg: 10.0", "yaw: 10.0")),
                "two_view.views[1].yaw", "{camera_position, yaw_deg}", "the unknown key 'yaw'");
  ExpectMessage(dir, ErrorOf(dir, ReplaceOnce(DekfText(), "period: 4.0", "period: 4.0, phase: 1")),
                "dekf.motion.phase", "one of the known keys", "the unknown key 'phase'");
}

}  // namespace
}  // namespace pbvs

namespace pbvs {
namespace {

TEST(ScenarioTest, SceneDistributionBlock) {
  const test::TempDir dir;
  const std::string base = DekfText() + "  scene_distribution:\n";
  const Scenario s = LoadScenario(dir.Write("scenes.yaml", base +
                                                "    features: [5, 6]\n"
                                                "    families: \"cone, joint_sines\"\n"));
  ASSERT_TRUE(s.scene_distribution.has_value());
  EXPECT_EQ(s.scene_distribution->min_features, 5);
  EXPECT_EQ(s.scene_distribution->max_features, 6);
  ASSERT_EQ(s.scene_distribution->families.size(), 2u);
  EXPECT_EQ(s.scene_distribution->families[1], SceneMotionFamily::kJointSines);
  EXPECT_FALSE(LoadScenario(dir.Write("plain.yaml", DekfText())).scene_distribution.has_value());

  EXPECT_TRUE(Contains(ErrorOf(dir, base + "    families: \"ellipse, spiral\"\n"), "'spiral'"));
  EXPECT_TRUE(Contains(ErrorOf(dir, base + "    featurs: [4, 8]\n"), "featurs"));
  EXPECT_TRUE(Contains(ErrorOf(dir, base + "    features: [3, 8]\n"), "min_features"));
  EXPECT_TRUE(Contains(ErrorOf(dir, base + "    extent: [0.1]\n"), "extent"));
}

TEST(ScenarioTest, FeatureLossBlock) {
  const test::TempDir dir;
  const Scenario s = LoadScenario(
      dir.Write("loss.yaml", DekfText() + "  loss: {at: 10.0, duration: 5.0, judge_after: 2.0}\n"));
  EXPECT_TRUE(s.loss.active());
  EXPECT_TRUE(s.loss.Hides(10.0));
  EXPECT_TRUE(s.loss.Hides(14.9));
  EXPECT_FALSE(s.loss.Hides(15.0));
  EXPECT_FALSE(s.loss.Hides(9.9));
  EXPECT_FALSE(LoadScenario(dir.Write("plain.yaml", DekfText())).loss.active());
  // 30 s runs: the loss and its judgement must end before the end.
  EXPECT_TRUE(Contains(ErrorOf(dir, DekfText() + "  loss: {at: 26.0, duration: 5.0}\n"),
                       "ends before the end of the run"));
  EXPECT_TRUE(Contains(ErrorOf(dir, DekfText() + "  loss: {at: 10.0, duration: 0.0}\n"),
                       "duration"));
  EXPECT_TRUE(Contains(ErrorOf(dir, DekfText() + "  loss: {at: 10.0, lenght: 1.0}\n"),
                       "lenght"));
}

}  // namespace
}  // namespace pbvs
