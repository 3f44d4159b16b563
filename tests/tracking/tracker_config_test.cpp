#include "tracking/tracker_config.h"

#include <gtest/gtest.h>

#include <string>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

std::string ShippedTracker() { return test::SourceConfigDir() + "/tracker.yaml"; }
std::string ShippedTarget() { return test::SourceConfigDir() + "/target.yaml"; }

// A tracker config in a temp dir next to a copy of the shipped target.
class TrackerConfigTest : public ::testing::Test {
 protected:
  TrackerConfig Load(const std::string& tracker_text,
                     const std::string& target_text = test::ReadText(ShippedTarget())) {
    dir_.Write("target.yaml", target_text);
    return LoadTrackerConfig(dir_.Write("tracker.yaml", tracker_text));
  }
  std::string ErrorOf(const std::string& tracker_text,
                      const std::string& target_text = test::ReadText(ShippedTarget())) {
    return test::ErrorOf<ConfigError>([&] { Load(tracker_text, target_text); });
  }
  test::TempDir dir_;
};

TEST_F(TrackerConfigTest, ShippedConfigLoadsWithTheDefaults) {
  const TrackerConfig config = LoadTrackerConfig(ShippedTracker());
  EXPECT_EQ(config.mode, TrackerMode::kDots);
  EXPECT_EQ(config.labels, (std::vector<int>{1, 2, 3, 4, 5}));
  ASSERT_EQ(config.dot_diameters.size(), 5u);
  EXPECT_DOUBLE_EQ(config.dot_diameters[0], 0.006);
  EXPECT_DOUBLE_EQ(config.prediction_max_age_s, 0.1);
  // The shipped file states the defaults, so it and an empty section agree.
  const DotTrackerOptions defaults;
  EXPECT_EQ(config.dots.threshold, defaults.threshold);
  EXPECT_EQ(config.dots.area_ratio_threshold, defaults.area_ratio_threshold);
  EXPECT_EQ(config.dots.max_area_change, defaults.max_area_change);
  EXPECT_EQ(config.dots.subpixel_refinement, defaults.subpixel_refinement);
  EXPECT_EQ(config.apriltag.quad_decimate, AprilTagTrackerOptions().quad_decimate);
  EXPECT_EQ(config.apriltag.centre, TagCentreMethod::kDiagonals);
  EXPECT_EQ(MakeFeatureTracker(config)->name(), "dots");
}

TEST_F(TrackerConfigTest, EchoReadsBackToTheSameConfig) {
  const TrackerConfig a = Load(
      "mode: apriltag\ntarget: target.yaml\nprediction_max_age_s: 0.25\n"
      "dots: {threshold: 90, max_motion_px: 12.5, subpixel_refinement: false}\n"
      "apriltag: {quad_decimate: 2, num_threads: 2, centre: detector}\n");
  EXPECT_EQ(a.dots.threshold, 90);
  const std::string echo = TrackerConfigToYaml(a);
  const TrackerConfig b = LoadTrackerConfig(YamlReader::FromString(echo, "echo"));
  EXPECT_EQ(TrackerConfigToYaml(b), echo);
  EXPECT_EQ(b.mode, TrackerMode::kAprilTag);
  EXPECT_EQ(b.dots.threshold, 90);
  EXPECT_EQ(b.dots.max_motion_px, 12.5);
  EXPECT_FALSE(b.dots.subpixel_refinement);
  EXPECT_EQ(b.apriltag.num_threads, 2);
  EXPECT_EQ(b.apriltag.centre, TagCentreMethod::kDetector);
  EXPECT_EQ(MakeFeatureTracker(b)->name(), "apriltag");
}

TEST_F(TrackerConfigTest, ErrorsNameTheKey) {
  EXPECT_TRUE(Contains(ErrorOf("mode: blobs\ntarget: target.yaml\n"),
                       "key 'mode': expected 'dots' or 'apriltag', received 'blobs'"));
  EXPECT_TRUE(Contains(ErrorOf("target: target.yaml\ndots: {treshold: 3}\n"), "treshold"));
  EXPECT_TRUE(Contains(ErrorOf("target: target.yaml\ndots: {threshold: 300}\n"),
                       "'auto' or a gray level in [0, 254]"));
  EXPECT_TRUE(Contains(ErrorOf("target: target.yaml\ndots: {max_area_change: 1.2}\n"),
                       "DotTrackerOptions.max_area_change: expected a ratio in (1, "
                       "area_ratio_threshold = 1.12), received 1.2"));
  EXPECT_TRUE(Contains(ErrorOf("target: target.yaml\napriltag: {centre: middle}\n"),
                       "'diagonals' or 'detector'"));
  EXPECT_TRUE(
      Contains(ErrorOf("target: target.yaml\nprediction_max_age_s: 0\n"), "expected an age > 0 s"));
  EXPECT_TRUE(Contains(ErrorOf("mode: dots\n"), "target"));
}

TEST_F(TrackerConfigTest, DotsModeNeedsDiametersThatLabel) {
  const std::string target = test::ReplaceOnce(test::ReadText(ShippedTarget()),
                                               "dot_diameter: 0.0070", "dot_diameter: 0.0061");
  EXPECT_TRUE(Contains(ErrorOf("mode: dots\ntarget: target.yaml\n", target),
                       "labelling by area needs an area ratio >= area_ratio_threshold"));
  // Tags do not care about dot sizes.
  EXPECT_EQ(Load("mode: apriltag\ntarget: target.yaml\n", target).mode, TrackerMode::kAprilTag);
}

TEST(TrackerModeTest, ParseAndPrint) {
  EXPECT_EQ(ParseTrackerMode("dots"), TrackerMode::kDots);
  EXPECT_EQ(ParseTrackerMode("apriltag"), TrackerMode::kAprilTag);
  EXPECT_EQ(ToString(TrackerMode::kAprilTag), "apriltag");
  try {
    ParseTrackerMode("tags");
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tracker mode: expected 'dots' or 'apriltag', received 'tags'");
  }
}

}  // namespace
}  // namespace pbvs
