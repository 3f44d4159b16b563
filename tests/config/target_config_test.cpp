#include "config/target_config.h"

#include <string>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"
#include "test_support/paper_target.h"

namespace pbvs {
namespace {

using test::Contains;
using test::ReplaceOnce;

constexpr char kSource[] = "target.yaml";

// A valid four-feature target (origin 5, axis 1, plane 4); the error tests edit it.
constexpr char kFourFeatures[] =
    "features:\n"
    "  - {label: 1, position: [0.06, 0.0, 0.0], dot_diameter: 0.006}\n"
    "  - {label: 2, position: [0.05, 0.01, -0.012]}\n"
    "  - {label: 4, position: [0.025, 0.035, 0.0], dot_diameter: 0.009}\n"
    "  - {label: 5, position: [0.0, 0.0, 0.0], dot_diameter: 0.010}\n"
    "frame: {origin: 5, axis: 1, plane: 4}\n";

TargetConfig Load(const std::string& text) {
  return LoadTargetConfig(YamlReader::FromString(text, kSource));
}

std::string ErrorOf(const std::string& text) {
  return test::ErrorOf<ConfigError>([&] { Load(text); });
}

void ExpectMessage(const std::string& message, const std::string& key_path,
                   const std::string& expected, const std::string& received) {
  test::ExpectKeyMessage(message, kSource, key_path, expected, received);
}

TEST(TargetConfigTest, ShippedConfigIsThePapersTarget) {
  const TargetConfig config = LoadTargetConfig(test::SourceConfigDir() + "/target.yaml");
  EXPECT_EQ(config.labels, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(config.origin_label, 5);
  EXPECT_EQ(config.axis_label, 1);
  EXPECT_EQ(config.plane_label, 4);
  ASSERT_EQ(config.points_O.cols(), 5);
  EXPECT_TRUE(config.points_O.isApprox(test::PaperPointsO(), 1e-12)) << config.points_O;
  ASSERT_EQ(config.dot_diameters.size(), 5u);
  EXPECT_DOUBLE_EQ(config.dot_diameters[0], 0.006);
  EXPECT_DOUBLE_EQ(config.dot_diameters[2], 0.011);
  EXPECT_DOUBLE_EQ(config.dot_diameters[4], 0.009);
  const TargetLayout layout = config.layout();
  EXPECT_EQ(layout.num_points(), 5);
  EXPECT_EQ(layout.num_free(), 9);
  EXPECT_EQ(layout.origin_index(), 4);
  EXPECT_EQ(layout.axis_index(), 0);
  EXPECT_EQ(layout.plane_index(), 3);
  EXPECT_TRUE(layout.ModelVectorFromPoints(config.points_O)
                  .isApprox(test::PaperModelVector(), 1e-12));
}

TEST(TargetConfigTest, SmallTargetLoadsWithDefaultDiameter) {
  const TargetConfig config = Load(kFourFeatures);
  EXPECT_EQ(config.labels, (std::vector<int>{1, 2, 4, 5}));
  EXPECT_EQ(config.layout().num_free(), 6);
  EXPECT_EQ(config.dot_diameters[1], 0.006);
  EXPECT_EQ(config.dot_diameters[2], 0.009);
  EXPECT_EQ(config.points_O(2, 1), -0.012);
}

TEST(TargetConfigTest, FileErrorsNameTheFile) {
  const test::TempDir dir;
  const std::string file =
      dir.Write("target.yaml", ReplaceOnce(kFourFeatures, "axis: 1", "axis: 7"));
  const std::string message = test::ErrorOf<ConfigError>([&] { LoadTargetConfig(file); });
  EXPECT_TRUE(Contains(message, file + ": key 'frame.axis': expected "));
}

TEST(TargetConfigTest, FewerThanThreeFeatures) {
  ExpectMessage(ErrorOf("features:\n"
                        "  - {label: 1, position: [0.06, 0.0, 0.0]}\n"
                        "  - {label: 5, position: [0.0, 0.0, 0.0]}\n"
                        "frame: {origin: 5, axis: 1, plane: 4}\n"),
                "features", "at least 3 features", "2");
}

TEST(TargetConfigTest, DuplicateLabels) {
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "label: 2", "label: 1")), "features[1].label",
                "a label no other feature has", "1, the label of features[0]");
}

TEST(TargetConfigTest, FrameLabelNotAFeature) {
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "axis: 1", "axis: 7")), "frame.axis",
                "one of the feature labels {1, 2, 4, 5}", "7");
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "origin: 5", "origin: 3")), "frame.origin",
                "one of the feature labels", "3");
}

TEST(TargetConfigTest, FrameLabelsNotDistinct) {
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "plane: 4", "plane: 1")), "frame",
                "three distinct feature labels (origin, axis, plane)", "5, 1, 1");
}

TEST(TargetConfigTest, CollinearFrameFeatures) {
  // The plane feature on the line through the origin and axis features.
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "[0.025, 0.035, 0.0]", "[0.025, 0.0, 0.0]")),
                "features", "frame features that are neither coincident nor collinear",
                "target frame: expected the plane feature 4 off the line");
  // The axis feature on the origin.
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "[0.06, 0.0, 0.0]", "[0.0, 0.0, 0.0]")),
                "features", "neither coincident nor collinear",
                "target frame: expected the origin");
}

TEST(TargetConfigTest, PointsNotInTheirOwnFrame) {
  const std::string expected = "a position in the target frame of the frame features";
  // The axis feature off the x axis.
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "[0.06, 0.0, 0.0]", "[0.06, 0.001, 0.0]")),
                "features[0].position", expected, "[0.06, 0.001, 0]");
  // The plane feature out of the xy-plane.
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "[0.025, 0.035, 0.0]", "[0.025, 0.035, 0.002]")),
                "features[2].position", expected, "[0.025, 0.035, 0.002]");
  // The plane feature on the -y side.
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "[0.025, 0.035, 0.0]", "[0.025, -0.035, 0.0]")),
                "features[2].position", expected, "[0.025, -0.035, 0]");
  // The origin feature away from zero.
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "[0.0, 0.0, 0.0]", "[0.001, 0.0, 0.0]")),
                "features[3].position", expected, "[0.001, 0, 0]");
}

TEST(TargetConfigTest, OtherValueErrors) {
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "dot_diameter: 0.009", "dot_diameter: 0")),
                "features[2].dot_diameter", "a size > 0 m", "0");
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "[0.05, 0.01, -0.012]", "[0.05, 0.01]")),
                "features[1].position", "a list of 3 numbers", "a list of 2");
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "label: 2", "label: two")), "features[1].label",
                "an integer", "two");
  const std::string no_frame =
      ReplaceOnce(kFourFeatures, "frame: {origin: 5, axis: 1, plane: 4}\n", "");
  ExpectMessage(ErrorOf(no_frame), "frame", "a value", "nothing (key missing)");
}

TEST(TargetConfigTest, UnknownKeys) {
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "dot_diameter: 0.009", "diameter: 0.009")),
                "features[2].diameter", "one of the known keys {label, position, dot_diameter}",
                "the unknown key 'diameter'");
  ExpectMessage(ErrorOf(ReplaceOnce(kFourFeatures, "plane: 4", "plane: 4, up: 2")), "frame.up",
                "one of the known keys {origin, axis, plane}", "the unknown key 'up'");
  ExpectMessage(ErrorOf(std::string(kFourFeatures) + "scale: 1\n"), "scale",
                "one of the known keys {features, frame}", "the unknown key 'scale'");
}

}  // namespace
}  // namespace pbvs
