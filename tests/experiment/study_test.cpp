#include "experiment/study.h"

#include <gtest/gtest.h>

#include <string>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

std::string BaseScenario() {
  const std::string dir = test::SourceConfigDir();
  return "name: base\n"
         "kind: dekf\n"
         "camera: " +
         dir +
         "/camera.yaml\n"
         "robot: " +
         dir +
         "/robot.yaml\n"
         "target: " +
         dir +
         "/target.yaml\n"
         "estimator: " +
         dir +
         "/estimator.yaml\n"
         "world:\n"
         "  X_BO: {translation: [0.35, -0.07, 0.015], rpy_deg: [20.0, 0.0, 0.0]}\n"
         "noise: {pixel_std: 0.5}\n"
         "trials: 7\n"
         "dekf:\n"
         "  duration: 30.0\n"
         "  motion: {center: [0.379, -0.047, 0.27], radii: [0.05, 0.03], period: 4.0}\n"
         "  estimators: [{method: dekf}]\n";
}

std::string StudyText(const std::string& variants) {
  return "name: s\ndescription: a study\nbase: base.yaml\nvariants:\n" + variants;
}

std::string ErrorOf(const test::TempDir& dir, const std::string& text) {
  dir.Write("base.yaml", BaseScenario());
  const std::string file = dir.Write("study.yaml", text);
  return test::ErrorOf<ConfigError>([&] { LoadStudy(file); });
}

TEST(StudyTest, VariantsAreTheBaseWithTheirOverrides) {
  const test::TempDir dir;
  dir.Write("base.yaml", BaseScenario());
  const Study study = LoadStudy(dir.Write(
      "study.yaml",
      StudyText("  - {name: plain}\n"
                "  - name: noisy\n"
                "    description: one pixel\n"
                "    overrides: {noise: {pixel_std: 1.0}, dekf: {motion: {period: 8.0}}}\n")));
  EXPECT_EQ(study.name, "s");
  EXPECT_EQ(study.description, "a study");
  ASSERT_EQ(study.variants.size(), 2u);
  const Scenario& plain = study.variants[0].scenario;
  const Scenario& noisy = study.variants[1].scenario;
  EXPECT_EQ(plain.name, "plain");
  EXPECT_EQ(plain.pixel_noise_std, 0.5);
  EXPECT_EQ(plain.motion.period, 4.0);
  EXPECT_EQ(noisy.name, "noisy");
  EXPECT_EQ(noisy.description, "one pixel");
  EXPECT_EQ(noisy.pixel_noise_std, 1.0);
  EXPECT_EQ(noisy.motion.period, 8.0);
  // Merged mappings keep the base's other keys.
  EXPECT_EQ(noisy.motion.radii, plain.motion.radii);
  EXPECT_EQ(noisy.trials, 7);
  EXPECT_TRUE(Contains(noisy.file, "(variant noisy of "));
}

TEST(StudyTest, StudyTrialsApplyToEveryVariant) {
  const test::TempDir dir;
  dir.Write("base.yaml", BaseScenario());
  const Study study = LoadStudy(dir.Write("study.yaml",
                                          "name: s\nbase: base.yaml\ntrials: 3\n"
                                          "variants: [{name: a}, {name: b}]\n"));
  for (const StudyVariant& v : study.variants) EXPECT_EQ(v.scenario.trials, 3);
}

TEST(StudyTest, ErrorsNameTheStudyOrTheVariant) {
  const test::TempDir dir;
  const std::string study = (dir.path() / "study.yaml").string();
  std::string message = ErrorOf(dir, StudyText("  - {name: a}\n  - {name: a}\n"));
  EXPECT_TRUE(Contains(message, study + ": key 'variants[1].name'")) << message;
  EXPECT_TRUE(Contains(message, "'a' twice"));
  message = ErrorOf(dir, StudyText("  - {name: 'a b'}\n"));
  EXPECT_TRUE(Contains(message, "it names output files")) << message;
  message = ErrorOf(dir, "name: s\nbase: nowhere.yaml\nvariants: [{name: a}]\n");
  EXPECT_TRUE(Contains(message, "key 'base': expected the path of an existing scenario file"))
      << message;
  message = ErrorOf(dir, "name: s\nbase: base.yaml\nvariants: []\n");
  EXPECT_TRUE(Contains(message, "expected at least one variant")) << message;
  // A bad override is reported in the merged scenario, naming the variant.
  message = ErrorOf(dir, StudyText("  - {name: bad, overrides: {noise: {pixel_std: -1}}}\n"));
  EXPECT_TRUE(Contains(message, "(variant bad of " + study + "): key 'noise.pixel_std'"))
      << message;
  message = ErrorOf(dir, StudyText("  - {name: typo, overrides: {nosie: {pixel_std: 1}}}\n"));
  EXPECT_TRUE(Contains(message, "the unknown key 'nosie'")) << message;
}

}  // namespace
}  // namespace pbvs
