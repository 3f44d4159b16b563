#include "experiment/estimator_trial.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support/scenario_fixtures.h"

namespace pbvs {
namespace {

// paper_dekf, noise-free, `duration` s, with the given estimators (each with the shipped
// estimator options).
Scenario NoiseFreeWith(const std::vector<EstimatorMethod>& methods, double duration) {
  Scenario scenario = test::NoiseFreeScenario("paper_dekf", 1);
  scenario.duration = duration;
  scenario.evaluation.pose_error_after = duration / 2.0;
  scenario.estimators.clear();
  for (EstimatorMethod method : methods) {
    scenario.estimators.push_back({ToString(method), method, scenario.estimator});
  }
  return scenario;
}

TrialRecord RunOnce(const Scenario& scenario) {
  const ViewSimulator simulator(scenario);
  return RunEstimatorTrial(scenario, simulator, simulator.PlanEllipse(), scenario.seed);
}

TEST(EstimatorTrialTest, EveryEstimatorSeesTheSameFramesAndTheRecordsAreFilled) {
  const Scenario scenario =
      NoiseFreeWith({EstimatorMethod::kDecoupled, EstimatorMethod::kIdealModel}, 6.0);
  const TrialRecord trial = RunOnce(scenario);
  ASSERT_EQ(trial.estimators.size(), 2u);
  EXPECT_EQ(trial.views.size(), 181u);  // 6 s at 30 Hz, both ends
  EXPECT_EQ(trial.X_BC_true.size(), trial.views.size());
  EXPECT_EQ(PrimaryEstimatorIndex(scenario), 0);
  ASSERT_TRUE(trial.has_start);
  const EstimatorTrialRecord& dekf = trial.estimators[0];
  EXPECT_EQ(dekf.name, "dekf");
  EXPECT_TRUE(dekf.initialized);
  EXPECT_EQ(dekf.start_frame, 0);
  EXPECT_FALSE(dekf.diverged) << dekf.divergence_reason;
  // The paper's schedule: pairs (0, 60), (60, 120), (120, 180).
  EXPECT_EQ(dekf.model_updates, 3);
  EXPECT_EQ(dekf.consumed_frames, (std::vector<int>{0, 60, 120, 180}));
  EXPECT_LT(dekf.final_model_errors.maxCoeff(), 1e-4);
  EXPECT_TRUE(std::isfinite(dekf.final_nees));
  // A history sample every 0.5 s (15 frames) and an N-frame one every 60.
  EXPECT_EQ(dekf.history_rms.size(), 13u);
  EXPECT_EQ(dekf.update_errors.size(), 4u);
  EXPECT_GT(dekf.seconds_per_frame, 0.0);
  // The rough start is the primary's, and its pose is X_BE(0) X_EO(0).
  EXPECT_GT(dekf.start_model_errors.maxCoeff(), 0.01);
  const EstimatorTrialRecord& ideal = trial.estimators[1];
  EXPECT_TRUE(ideal.initialized);
  EXPECT_TRUE(ideal.consumed_frames.empty());  // no view-pair updates
  EXPECT_TRUE(std::isnan(ideal.final_nees));   // it has no model covariance
  EXPECT_LT(ideal.pose_errors.head<3>().maxCoeff(), 1e-4);
}

// Every feature hidden from 4 s to 6 s: the estimators see frames with nothing found and
// NaN pixels, LOST comes lost_timeout after the loss's start, the pose is re-acquired on the
// first frame back with the kept model, and the model is what it was.
TEST(EstimatorTrialTest, AFeatureLossIsHiddenFromTheEstimatorsAndJudged) {
  Scenario scenario = NoiseFreeWith({EstimatorMethod::kDecoupled}, 10.0);
  scenario.loss.at = 4.0;
  scenario.loss.duration = 2.0;
  scenario.loss.judge_after = 1.0;
  const TrialRecord trial = RunOnce(scenario);
  const View& hidden = trial.views[150];  // 5 s
  for (const bool found : hidden.found) EXPECT_FALSE(found);
  EXPECT_TRUE(hidden.uv_px.array().isNaN().all());
  EXPECT_TRUE(trial.views[100].found[0]);
  const EstimatorTrialRecord& dekf = trial.estimators[0];
  const double lost_timeout = scenario.estimators[0].options.lost_timeout;
  EXPECT_GE(dekf.loss_lost_after, lost_timeout - 1e-9);
  EXPECT_LE(dekf.loss_lost_after, lost_timeout + 1.0 / 30.0 + 1e-9);
  EXPECT_EQ(dekf.loss_reacquired_after, 0.0);
  ASSERT_TRUE(std::isfinite(dekf.loss_rms_before));
  EXPECT_NEAR(dekf.loss_rms_after, dekf.loss_rms_before, 0.2 * dekf.loss_rms_before);
  EXPECT_FALSE(dekf.diverged) << dekf.divergence_reason;
}

TEST(EstimatorTrialTest, TheBaselinesConsumeEveryFrameFromTheirStart) {
  const TrialRecord trial =
      RunOnce(NoiseFreeWith({EstimatorMethod::kAugmented, EstimatorMethod::kDual}, 1.0));
  for (const EstimatorTrialRecord& record : trial.estimators) {
    ASSERT_TRUE(record.initialized) << record.name;
    EXPECT_EQ(record.consumed_frames.size(), 31u) << record.name;  // frames 0..30
    EXPECT_EQ(record.consumed_frames.front(), record.start_frame) << record.name;
  }
}

TEST(EstimatorTrialTest, PerturbedTruthStartsEveryEstimatorFromTheSameStart) {
  Scenario scenario =
      NoiseFreeWith({EstimatorMethod::kDecoupled, EstimatorMethod::kAugmented}, 1.0);
  scenario.start.method = StartMethod::kPerturbedTruth;
  scenario.start.model_std = 0.004;
  const TrialRecord trial = RunOnce(scenario);
  const EstimatorTrialRecord& a = trial.estimators[0];
  const EstimatorTrialRecord& b = trial.estimators[1];
  EXPECT_EQ(a.start_frame, 0);
  EXPECT_EQ(b.start_frame, 0);
  EXPECT_EQ(a.start_model_errors, b.start_model_errors);
  EXPECT_EQ(a.start_pose_errors, b.start_pose_errors);
  // Errors of the size asked for: 4 mm per coordinate, not the rough start's 3 cm.
  EXPECT_GT(a.start_model_errors.maxCoeff(), 1e-4);
  EXPECT_LT(a.start_model_errors.maxCoeff(), 0.02);
}

TEST(EstimatorTrialTest, DivergenceIsFlaggedWithItsReason) {
  Scenario scenario = NoiseFreeWith({EstimatorMethod::kDecoupled}, 1.0);
  // After 1 s no model update has happened: the rough start's ~11 mm is above 5 mm.
  const EstimatorTrialRecord record = RunOnce(scenario).estimators[0];
  EXPECT_TRUE(record.diverged);
  EXPECT_EQ(record.divergence_reason, "final model RMS above divergence_rms");
  EXPECT_FALSE(record.converged);
}

}  // namespace
}  // namespace pbvs
