#include "experiment/two_view_experiment.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

double LargestModelError(const MethodTrials& m) {
  double largest = 0.0;
  for (const Eigen::VectorXd& errors : m.model_errors) {
    largest = std::max(largest, errors.maxCoeff());
  }
  return largest;
}

double LargestPoseError(const MethodTrials& m) {
  double largest = 0.0;
  for (const PoseVector& errors : m.pose_errors) largest = std::max(largest, errors.maxCoeff());
  return largest;
}

class TwoViewExperimentTest : public ::testing::TestWithParam<const char*> {};

TEST_P(TwoViewExperimentTest, NoiseFreeMidpointIsExact) {
  const Scenario scenario = test::NoiseFreeScenario(GetParam(), 3);
  std::vector<int> progress;
  const ExperimentResults results =
      RunTwoViewExperiment(scenario, [&](int done, int total) {
        EXPECT_EQ(total, 3);
        progress.push_back(done);
      });
  EXPECT_EQ(progress, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(results.scenario, GetParam());
  EXPECT_EQ(results.trials, 3);
  EXPECT_EQ(results.seed, 1u);
  EXPECT_EQ(results.coordinate_names,
            (std::vector<std::string>{"X1", "X2", "Y2", "Z2", "X3", "Y3", "Z3", "X4", "Y4"}));
  ASSERT_EQ(results.methods.size(), 2u);
  EXPECT_EQ(results.methods[0].name, "midpoint");
  EXPECT_EQ(results.methods[1].name, "rough");
  EXPECT_TRUE(results.history.times.empty());

  const MethodTrials& midpoint = Method(results, "midpoint");
  EXPECT_EQ(midpoint.failures, 0);
  ASSERT_EQ(midpoint.model_errors.size(), 3u);
  ASSERT_EQ(midpoint.pose_errors.size(), 3u);
  EXPECT_EQ(midpoint.model_errors[0].size(), 9);
  EXPECT_LT(LargestModelError(midpoint), 1e-9);
  EXPECT_LT(LargestPoseError(midpoint), 1e-9);

  // The rough method assumes a planar target, so it misses Z2 and Z3 (11.7 mm, 30.8 mm) even
  // without noise.
  const MethodTrials& rough = Method(results, "rough");
  EXPECT_EQ(rough.failures, 0);
  ASSERT_EQ(rough.model_errors.size(), 3u);
  EXPECT_NEAR(rough.model_errors[0][3], 0.01171, 1e-3);
  EXPECT_GT(LargestModelError(rough), 0.01);
  // Noise-free trials are all alike.
  EXPECT_EQ(rough.model_errors[0], rough.model_errors[2]);
}

INSTANTIATE_TEST_SUITE_P(PaperTables, TwoViewExperimentTest,
                         ::testing::Values("paper_table1", "paper_table2"));

TEST(TwoViewExperimentSeedTest, SameSeedSameResultsOtherSeedOtherResults) {
  Scenario scenario = test::ShippedScenario("paper_table1");
  scenario.trials = 3;
  const ExperimentResults a = RunTwoViewExperiment(scenario);
  const ExperimentResults b = RunTwoViewExperiment(scenario);
  scenario.seed = 7;
  const ExperimentResults c = RunTwoViewExperiment(scenario);
  for (size_t k = 0; k < a.methods.size(); ++k) {
    ASSERT_EQ(a.methods[k].model_errors.size(), 3u);
    ASSERT_EQ(c.methods[k].model_errors.size(), 3u);
    for (size_t t = 0; t < 3; ++t) {
      EXPECT_EQ(a.methods[k].model_errors[t], b.methods[k].model_errors[t]);
      EXPECT_EQ(a.methods[k].pose_errors[t], b.methods[k].pose_errors[t]);
      EXPECT_NE(a.methods[k].model_errors[t], c.methods[k].model_errors[t]);
    }
  }
  // Trials differ from each other (seed + trial), and noise makes the midpoint inexact.
  EXPECT_NE(a.methods[0].model_errors[0], a.methods[0].model_errors[1]);
  EXPECT_GT(LargestModelError(a.methods[0]), 1e-6);
}

TEST(TwoViewExperimentSeedTest, TrialSeedsAreSeedPlusTrial) {
  // Trial 1 of seed 1 is trial 0 of seed 2.
  Scenario scenario = test::ShippedScenario("paper_table1");
  scenario.trials = 2;
  const ExperimentResults from_1 = RunTwoViewExperiment(scenario);
  scenario.seed = 2;
  scenario.trials = 1;
  const ExperimentResults from_2 = RunTwoViewExperiment(scenario);
  EXPECT_EQ(from_1.methods[0].model_errors[1], from_2.methods[0].model_errors[0]);
}

}  // namespace
}  // namespace pbvs
