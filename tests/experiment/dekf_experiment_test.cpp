#include "experiment/dekf_experiment.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "metrics/error_metrics.h"
#include "test_support/scenario_fixtures.h"

namespace pbvs {
namespace {

const MethodTrials& Method(const ExperimentResults& results, const std::string& name) {
  for (const MethodTrials& m : results.methods) {
    if (m.name == name) return m;
  }
  ADD_FAILURE() << "no method '" << name << "'";
  static const MethodTrials kNone("none");
  return kNone;
}

// The paper's dekf scenario, noise-free, shortened to `duration` s with the pose errors
// averaged over its second half.
Scenario ShortNoiseFreeDekf(int trials, double duration) {
  Scenario scenario = test::NoiseFreeScenario("paper_dekf", trials);
  scenario.duration = duration;
  scenario.evaluation.pose_error_after = duration / 2.0;
  return scenario;
}

TEST(DekfExperimentTest, NoiseFreeModelConverges) {
  // The whole 60 s: with exact measurements the model EKF averages them against its rough
  // prior, so the error falls like 1/(number of updates) and is ~1.7e-6 m at the end (R_k is
  // doubled for the paper schedule's shared views, which doubles the prior's weight).
  const Scenario scenario = test::NoiseFreeScenario("paper_dekf", 2);
  int calls = 0;
  const ExperimentResults results =
      RunDecoupledEkfExperiment(scenario, [&](int, int total) {
        ++calls;
        EXPECT_EQ(total, 2);
      });
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(results.scenario, "paper_dekf");
  EXPECT_EQ(results.trials, 2);
  EXPECT_DOUBLE_EQ(results.simulated_seconds, 120.0);
  ASSERT_EQ(results.methods.size(), 3u);
  EXPECT_EQ(results.methods[0].name, "rough");
  EXPECT_EQ(results.methods[1].name, "dekf");
  EXPECT_EQ(results.methods[2].name, "ideal_model");
  EXPECT_FALSE(results.methods[2].has_model);

  const MethodTrials& dekf = Method(results, "dekf");
  EXPECT_EQ(dekf.failures, 0);
  ASSERT_EQ(dekf.model_errors.size(), 2u);
  ASSERT_EQ(dekf.converged.size(), 2u);
  for (int t = 0; t < 2; ++t) {
    EXPECT_LT(dekf.model_errors[t].maxCoeff(), 3e-6) << "trial " << t;
    EXPECT_TRUE(dekf.converged[t]) << "trial " << t;
    EXPECT_TRUE(std::isfinite(dekf.time_to_converge[t]));
    EXPECT_LE(dekf.time_to_converge[t], scenario.evaluation.converge_within);
    EXPECT_TRUE(dekf.pose_errors[t].allFinite());
    EXPECT_LT(dekf.pose_errors[t].head<3>().maxCoeff(), 1e-4);  // m, over t >= 20 s
  }
  // The rough start misses the non-planar coordinates by centimetres.
  const MethodTrials& rough = Method(results, "rough");
  ASSERT_EQ(rough.model_errors.size(), 2u);
  EXPECT_GT(rough.model_errors[0].maxCoeff(), 0.01);
  // The ideal-model filter tracks the exact pose.
  const MethodTrials& ideal = Method(results, "ideal_model");
  ASSERT_EQ(ideal.pose_errors.size(), 2u);
  EXPECT_LT(ideal.pose_errors[0].head<3>().maxCoeff(), 1e-4);

  // History at every model update (N = 60 frames = 2 s), falling to ~0.
  ASSERT_FALSE(results.history.times.empty());
  EXPECT_EQ(results.history.times.front(), 0.0);
  for (size_t k = 1; k < results.history.times.size(); ++k) {
    EXPECT_NEAR(results.history.times[k] - results.history.times[k - 1], 2.0, 1e-12);
  }
  EXPECT_EQ(results.history.mean_rms.size(), results.history.times.size());
  EXPECT_NEAR(results.history.times.back(), 60.0, 1e-9);
  EXPECT_GT(results.history.mean_rms.front(), 1e-3);
  for (size_t k = 1; k < results.history.times.size(); ++k) {
    const double t = results.history.times[k];
    EXPECT_LE(results.history.mean_rms[k], results.history.mean_rms[k - 1]) << "t = " << t;
    if (t >= 10.0) {
      EXPECT_LT(results.history.mean_rms[k], 1e-5) << "t = " << t;
    }
  }
  EXPECT_LT(results.history.mean_rms.back(), 1e-6);
}

TEST(DekfExperimentTest, ShortNoiseFreeRunConvergesWithinItsWindow) {
  const ExperimentResults results = RunDecoupledEkfExperiment(ShortNoiseFreeDekf(1, 10.0));
  const MethodTrials& dekf = Method(results, "dekf");
  ASSERT_EQ(dekf.converged.size(), 1u);
  EXPECT_TRUE(dekf.converged[0]);
  EXPECT_LT(dekf.model_errors[0].maxCoeff(), 1e-5);
  EXPECT_TRUE(dekf.pose_errors[0].allFinite());
}

TEST(DekfExperimentTest, SameSeedSameResultsOtherSeedOtherResults) {
  Scenario scenario = test::ShippedScenario("paper_dekf");
  scenario.trials = 1;
  scenario.duration = 4.5;
  scenario.evaluation.pose_error_after = 2.0;
  const ExperimentResults a = RunDecoupledEkfExperiment(scenario);
  const ExperimentResults b = RunDecoupledEkfExperiment(scenario);
  scenario.seed = 9;
  const ExperimentResults c = RunDecoupledEkfExperiment(scenario);
  for (const char* name : {"rough", "dekf"}) {
    ASSERT_EQ(Method(a, name).model_errors.size(), 1u) << name;
    ASSERT_EQ(Method(c, name).model_errors.size(), 1u) << name;
    EXPECT_EQ(Method(a, name).model_errors[0], Method(b, name).model_errors[0]) << name;
    EXPECT_EQ(Method(a, name).pose_errors[0], Method(b, name).pose_errors[0]) << name;
    EXPECT_NE(Method(a, name).model_errors[0], Method(c, name).model_errors[0]) << name;
  }
  EXPECT_EQ(a.history.mean_rms, b.history.mean_rms);
}

TEST(DekfExperimentTest, BundleAdjustmentRowsUseThePrimarysViewsAndAllImages) {
  Scenario scenario = ShortNoiseFreeDekf(1, 6.0);
  scenario.pixel_noise_std = 0.5;  // the batch covariance needs a pixel noise
  scenario.bundle_adjustment_consumed = true;
  scenario.bundle_adjustment_all = true;
  const ExperimentResults results = RunDecoupledEkfExperiment(scenario);
  const MethodTrials& consumed = Method(results, kBundleAdjustmentConsumedViews);
  const MethodTrials& all = Method(results, kBundleAdjustmentAllImages);
  EXPECT_TRUE(consumed.offline);
  EXPECT_EQ(consumed.consumed_frames, (std::vector<int>{0, 60, 120, 180}));
  EXPECT_EQ(all.consumed_frames.size(), 181u);
  ASSERT_EQ(consumed.model_errors.size(), 1u);
  ASSERT_EQ(all.model_errors.size(), 1u);
  EXPECT_EQ(consumed.failures, 0);
  // Four views against 181: the batch over all images is the better one, and both are
  // within a few sigma of their bounds.
  EXPECT_LT(RootMeanSquare(all.model_errors[0]), RootMeanSquare(consumed.model_errors[0]));
  EXPECT_LT(RootMeanSquare(all.model_errors[0]), 4.0 * RootMeanSquare(results.crlb_std_all_images));
  EXPECT_EQ(consumed.crlb_std_consumed, results.crlb_std_consumed_views);
  ASSERT_EQ(all.nees.size(), 1u);
  EXPECT_TRUE(std::isfinite(all.nees[0]));
}

}  // namespace
}  // namespace pbvs
