#include "sim/closed_loop/closed_loop_sim.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sim/closed_loop/closed_loop_scenario.h"
#include "lcm_bridge/bus_names.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

// The shipped closed loop (config/scenarios/closed_loop.yaml: the launcher's configs) in
// process, 20 s at the dot tracker's precision.
ClosedLoopSetup ShippedSetup() {
  ClosedLoopScenario scenario =
      LoadClosedLoopScenario(std::string(PBVS_SOURCE_DIR) + "/config/scenarios/closed_loop.yaml");
  ClosedLoopSetup setup = TrialSetup(scenario, 0);
  setup.duration = 20.0;
  setup.feature_camera.pixel_noise_std = 0.05;
  return setup;
}

TEST(ClosedLoopSimTest, TheShippedLoopConvergesCloseToTheGoalAndSaysSo) {
  const ClosedLoopTrial trial = RunClosedLoop(ShippedSetup());
  EXPECT_TRUE(trial.goal_reachable) << trial.goal_check;
  ASSERT_TRUE(trial.converged) << trial.final_message;
  EXPECT_LT(trial.time_to_converged, 15.0);
  EXPECT_EQ(trial.final_mode, ServoMode::kConverged);
  EXPECT_EQ(trial.final_reason, "NONE");
  // Correctness, not the acceptance figures: within a millimetre and a few tenths of a
  // degree (the study measures the distribution).
  EXPECT_LT(trial.final_translation_error, 0.001);
  EXPECT_LT(trial.final_rotation_error, 0.3 * M_PI / 180.0);
  EXPECT_LT(trial.final_model_rmse, 0.0005);
  ASSERT_GE(trial.modes.size(), 4u);
  EXPECT_EQ(trial.modes[0].mode, ServoMode::kWait);
  EXPECT_EQ(trial.modes[1].mode, ServoMode::kExcite);
  EXPECT_GT(trial.estimator_counters.model_updates, 0);
  EXPECT_EQ(trial.estimator_counters.non_finite_skipped, 0);
  // A sample every 0.5 s, the true error falling to the end.
  EXPECT_EQ(trial.history.size(), 41u);
  EXPECT_GT(trial.history.front().translation_error, 0.05);
}

TEST(ClosedLoopSimTest, IsDeterministicForASeed) {
  ClosedLoopSetup setup = ShippedSetup();
  setup.duration = 6.0;
  const ClosedLoopTrial a = RunClosedLoop(setup);
  const ClosedLoopTrial b = RunClosedLoop(setup);
  EXPECT_EQ(a.final_translation_error, b.final_translation_error);
  EXPECT_EQ(a.final_message, b.final_message);
  setup.seed += 1;
  const ClosedLoopTrial c = RunClosedLoop(setup);
  EXPECT_NE(a.final_translation_error, c.final_translation_error);
}

TEST(ClosedLoopSimTest, AGoalOutOfReachIsRefusedWithTheReasonAndNoServo) {
  ClosedLoopSetup setup = ShippedSetup();
  setup.duration = 8.0;
  setup.controller.controller.X_EO_desired.translation().z() = 0.7;
  const ClosedLoopTrial trial = RunClosedLoop(setup);
  EXPECT_FALSE(trial.goal_reachable);
  EXPECT_FALSE(trial.converged);
  EXPECT_LT(trial.time_to_servo, 0.0);
  EXPECT_EQ(trial.final_reason, "GOAL_UNREACHABLE");
  EXPECT_TRUE(Contains(trial.final_message, "is out of the arm's reach")) << trial.final_message;
}

TEST(ClosedLoopSimTest, AWrongHandEyePoseIsRefinedFromTheTargetAndTheLoopConverges) {
  // camera.yaml's X_EC 5 mm and 2 deg off for the estimator and the controller, the camera
  // rendering with the true one: the refinement from the servo target is applied, and the
  // loop ends where the true goal is.
  ClosedLoopSetup setup = ShippedSetup();
  setup.duration = 25.0;
  const Pose error = MakePose(
      Eigen::AngleAxisd(2.0 * M_PI / 180.0, Vector3(1, -1, 0.5).normalized()).toRotationMatrix(),
      Vector3(0.003, 0.004, 0.0));
  setup.estimator.camera.X_EC = setup.camera.X_EC * error;
  setup.controller.camera.X_EC = setup.camera.X_EC * error;
  const ClosedLoopTrial trial = RunClosedLoop(setup);
  ASSERT_TRUE(trial.converged) << trial.final_message << " / " << trial.hand_eye_message;
  EXPECT_EQ(trial.hand_eye_state, "REFINED") << trial.hand_eye_message;
  EXPECT_GT(trial.time_hand_eye_refined, 0.0);
  EXPECT_NEAR(trial.told_X_EC_translation_error, 0.005, 1e-12);
  // Correctness, not the acceptance figures (the calibration study measures those).
  EXPECT_LT(trial.final_X_EC_translation_error, 0.0005) << trial.hand_eye_message;
  EXPECT_LT(trial.final_X_EC_rotation_error, 0.1 * M_PI / 180.0) << trial.hand_eye_message;
  EXPECT_LT(trial.final_translation_error, 0.001);
  EXPECT_TRUE(Contains(trial.final_message, "X_EC refined from the target")) << trial.final_message;
}

TEST(ClosedLoopSimTest, ATiltedTargetIsReachedWithTheRotationTheArmLacksReleased) {
  ClosedLoopSetup setup = ShippedSetup();
  // 6 deg about the base's x axis: across the arm's plane at the shipped placement.
  setup.X_BO.linear() =
      Eigen::AngleAxisd(6.0 * M_PI / 180.0, Vector3::UnitX()).toRotationMatrix() *
      setup.X_BO.linear();
  const ClosedLoopTrial trial = RunClosedLoop(setup);
  ASSERT_TRUE(trial.goal_reachable) << trial.goal_check;
  EXPECT_GT(trial.released_rotation, 0.5 * M_PI / 180.0) << trial.goal_check;
  ASSERT_TRUE(trial.converged) << trial.final_message;
  EXPECT_LT(trial.final_translation_error, 0.001);
  EXPECT_LT(trial.final_rotation_error, 0.3 * M_PI / 180.0);
}

TEST(ClosedLoopScenarioTest, RandomPlacementsKeepTheWholeTargetInTheHomeView) {
  ClosedLoopScenario scenario =
      LoadClosedLoopScenario(std::string(PBVS_SOURCE_DIR) + "/config/scenarios/closed_loop.yaml");
  scenario.random_placement = true;
  scenario.random_target = true;
  for (int trial = 0; trial < 20; ++trial) {
    const ClosedLoopSetup setup = TrialSetup(scenario, trial);
    const SerialArm arm(setup.robot_sim.options.robot.arm);
    const FeatureCamera camera(setup.camera.intrinsics, setup.camera.X_EC, setup.target,
                               setup.X_BO, setup.feature_camera, 0);
    const FeatureVisibility seen =
        camera.See(arm.ForwardKinematics(setup.robot_sim.options.StartPosition()));
    for (size_t j = 0; j < seen.found.size(); ++j) EXPECT_TRUE(seen.found[j]) << trial;
    // The estimator and the controller are told the target's features, not its points.
    EXPECT_EQ(setup.estimator.target.labels, setup.target.labels);
    EXPECT_EQ(setup.controller.controller.dot_diameters.size(), setup.target.labels.size());
    // The lowest feature stands above the table.
    const double lowest = (setup.X_BO * setup.target.points_O).row(2).minCoeff();
    EXPECT_GT(lowest, 0.0);
  }
  // The same trial, the same scene.
  EXPECT_TRUE(TrialSetup(scenario, 3).X_BO.isApprox(TrialSetup(scenario, 3).X_BO, 0.0));
}

TEST(ClosedLoopScenarioTest, TheInProcessSectionIsCheckedKeyByKey) {
  test::TempDir dir;
  const std::string config = std::string(PBVS_SOURCE_DIR) + "/config/";
  const std::string head = "name: t\nkind: closed_loop\nrobot_sim: " + config +
                           "robot_sim.yaml\ncamera_sim: " + config +
                           "camera_sim.yaml\ntracker: " + config +
                           "tracker.yaml\nestimator: " + config +
                           "estimator_node.yaml\ncontroller: " + config + "controller.yaml\n";
  const auto error_for = [&](const std::string& in_process) {
    const std::string path = dir.Write("s.yaml", head + "in_process: " + in_process + "\n");
    return test::ErrorOf<ConfigError>([&] { LoadClosedLoopScenario(path); });
  };
  EXPECT_TRUE(Contains(error_for("{trails: 3}"), "trails"));
  EXPECT_TRUE(Contains(error_for("{trials: 0}"), "key 'in_process.trials': expected an integer >= 1"));
  EXPECT_TRUE(Contains(error_for("{pixel_noise_std: -1}"), "pixel_noise_std"));
  EXPECT_TRUE(Contains(error_for("{placement: {yaw_deg: [10, -10]}}"), "lo <= hi"));
  EXPECT_TRUE(Contains(error_for("{target: {features: [4]}}"), "[min, max] feature counts"));
  EXPECT_TRUE(Contains(error_for("{placement: {tilt_deg: 95}}"), "a number in [0, 90) deg"));
  EXPECT_TRUE(Contains(error_for("{hand_eye_error: {translation: -0.001}}"), "a number >= 0 m"));
  EXPECT_TRUE(Contains(error_for("{hand_eye_error: {rotation_deg: 200}}"), "[0, 180] deg"));
  EXPECT_TRUE(Contains(error_for("{hand_eye_error: {translaton: 0.001}}"), "translaton"));
  const ClosedLoopScenario ok = LoadClosedLoopScenario(dir.Write(
      "ok.yaml", head + "in_process: {trials: 3, seed: 9, X_BO: {translation: [0.4, 0, 0.015], "
                        "rpy_deg: [45, 0, 0]}, pixel_noise_std: 0.1}\n"));
  EXPECT_EQ(ok.trials, 3);
  EXPECT_EQ(TrialSetup(ok, 2).seed, 11u);
  EXPECT_NEAR(ok.setup.X_BO.translation().x(), 0.4, 1e-15);
  EXPECT_EQ(ok.setup.feature_camera.pixel_noise_std, 0.1);
  // The told X_EC is off the true one by exactly the configured error, per trial.
  const ClosedLoopScenario told = LoadClosedLoopScenario(dir.Write(
      "told.yaml", head + "in_process: {hand_eye_error: {translation: 0.002, rotation_deg: 0.4}}\n"));
  for (int trial = 0; trial < 3; ++trial) {
    const ClosedLoopSetup setup = TrialSetup(told, trial);
    const Pose X_CC = setup.camera.X_EC.inverse(Eigen::Isometry) * setup.estimator.camera.X_EC;
    EXPECT_NEAR(X_CC.translation().norm(), 0.002, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(X_CC.linear()).angle(), 0.4 * M_PI / 180.0, 1e-12);
    EXPECT_TRUE(setup.controller.camera.X_EC.isApprox(setup.estimator.camera.X_EC, 0.0));
  }
}

}  // namespace
}  // namespace pbvs
