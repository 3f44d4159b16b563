#include "experiment/scene_study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <stdexcept>

#include "test_support/json_parser.h"
#include "test_support/scenario_fixtures.h"

namespace pbvs {
namespace {

// Noise-free pixels and exact encoders read at the exposures: every figure of the study is
// then exact, so the bundle adjustment over every image recovers the model to numerical
// precision and the report says so.
TEST(SceneStudyTest, NoiseFreeScenesAreRecoveredByTheBundleAdjustment) {
  Scenario scenario = test::ShippedScenario("random_scenes");
  scenario.pixel_noise_std = 0.0;
  scenario.scene_distribution->min_encoder_bits = scenario.scene_distribution->max_encoder_bits = 0;
  scenario.scene_distribution->min_status_rate = scenario.scene_distribution->max_status_rate = 1e6;
  scenario.duration = 25.0;
  scenario.trials = 2;
  const SceneStudyResults results = RunSceneStudy(scenario);
  ASSERT_EQ(results.scenes.size(), 2u);
  for (const SceneRecord& scene : results.scenes) {
    SCOPED_TRACE(scene.description);
    EXPECT_GE(scene.features, 4);
    EXPECT_EQ(scene.dof, 3 * scene.features - 6);
    EXPECT_LT(scene.ba_rmse, 1e-6);
    EXPECT_TRUE(std::isfinite(scene.rmse));
  }
  std::ostringstream markdown, csv, json;
  WriteSceneStudyMarkdown(results, markdown);
  WriteSceneStudyCsv(results, csv);
  WriteSceneStudyJson(results, json);
  EXPECT_NE(markdown.str().find("| ratio to the bundle adjustment |"), std::string::npos);
  const std::string rows = csv.str();
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 3);  // the header and two scenes
  test::JsonValue parsed;
  std::string error;
  ASSERT_TRUE(test::JsonParser(json.str()).Parse(&parsed, &error)) << error << "\n" << json.str();
  EXPECT_EQ(parsed["scenes"].number, 2);
}

TEST(SceneStudyTest, RefusesAScenarioWithoutADistribution) {
  const Scenario scenario = test::ShippedScenario("paper_dekf");
  EXPECT_THROW(RunSceneStudy(scenario), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
