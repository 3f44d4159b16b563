#include "sim/camera/camera_sim_config.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "image_test_support.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;
using test::ReplaceOnce;

// The shipped file with edits, written to a temp dir; its camera, robot and target paths are
// made absolute so they still find config/.
class EditedConfig {
 public:
  explicit EditedConfig(const std::vector<std::pair<std::string, std::string>>& edits) {
    std::string text = test::ReadText(test::ShippedCameraSimConfig());
    for (const char* key : {"camera", "robot", "target", "bus"}) {
      const std::string name = std::string(key) + ".yaml";
      text = ReplaceOnce(text, std::string(key) + ": " + name,
                         std::string(key) + ": " + test::SourceConfigDir() + "/" + name);
    }
    for (const auto& [from, to] : edits) text = ReplaceOnce(text, from, to);
    path_ = dir_.Write("camera_sim_edited.yaml", text);
  }
  CameraSimConfig Load() const { return LoadCameraSimConfig(path_); }

 private:
  test::TempDir dir_;
  std::string path_;
};

CameraSimConfig LoadEdited(const std::vector<std::pair<std::string, std::string>>& edits) {
  return EditedConfig(edits).Load();
}

TEST(CameraSimConfigTest, LoadsTheShippedFile) {
  const CameraSimConfig config = LoadCameraSimConfig(test::ShippedCameraSimConfig());
  EXPECT_EQ(config.scene.mode, MarkerMode::kDots);
  EXPECT_EQ(config.renderer.supersampling, 3);
  EXPECT_DOUBLE_EQ(config.frame_rate, 30.0);
  EXPECT_DOUBLE_EQ(config.sensor.noise_std, 2.0);
  EXPECT_DOUBLE_EQ(config.sensor.blur_sigma, 0.0);
  EXPECT_DOUBLE_EQ(config.scene.table_height, 0.0);
  EXPECT_DOUBLE_EQ(config.scene.tag_size, 0.008);
  EXPECT_EQ(config.scene.target.labels.size(), 5u);
  EXPECT_EQ(config.robot.arm.joints.size(), 5u);
  EXPECT_EQ(config.camera.intrinsics.width, 640);
  // The world of config/scenarios/paper_dekf.yaml.
  EXPECT_TRUE(config.scene.X_BO.translation().isApprox(Vector3(0.35, -0.07, 0.015)));
  EXPECT_NEAR(std::atan2(config.scene.X_BO.linear()(1, 0), config.scene.X_BO.linear()(0, 0)),
              20.0 * M_PI / 180.0, 1e-12);
  const std::string echo = CameraSimConfigToYaml(config);
  EXPECT_TRUE(test::Contains(echo, "mode: dots"));
  EXPECT_TRUE(test::Contains(echo, "supersampling: 3"));
  EXPECT_TRUE(test::Contains(echo, "noise_std: 2"));
}

TEST(CameraSimConfigTest, ReadsEditedValues) {
  const CameraSimConfig config =
      LoadEdited({{"mode: dots", "mode: apriltag"}, {"blur_sigma: 0.0", "blur_sigma: 0.7"},
                  {"plate_gray: 0.85", "plate_gray: 0.8"}});
  EXPECT_EQ(config.scene.mode, MarkerMode::kAprilTag);
  EXPECT_DOUBLE_EQ(config.sensor.blur_sigma, 0.7);
  EXPECT_DOUBLE_EQ(config.scene.appearance.plate_gray, 0.8);
}

TEST(CameraSimConfigTest, RejectsBadValuesNamingTheKey) {
  ExpectThrowWithMessage<ConfigError>([] { LoadEdited({{"mode: dots", "mode: blobs"}}); },
                                      {"'mode'", "'dots', 'apriltag' or 'chessboard'", "'blobs'"});
  ExpectThrowWithMessage<ConfigError>(
      [] { LoadEdited({{"supersampling: 3", "supersampling: 9"}}); },
      {"supersampling", "[1, 8]", "9"});
  ExpectThrowWithMessage<ConfigError>(
      [] { LoadEdited({{"truth_timeout: 0.02", "truth_timeout: 0.05"}}); },
      {"truth_timeout", "1/frame_rate"});
  ExpectThrowWithMessage<ConfigError>(
      [] { LoadEdited({{"frame_rate: 30.0", "frame_rate: 30.0\nframe_rte: 10"}}); },
      {"frame_rte"});
  ExpectThrowWithMessage<ConfigError>(
      [] { LoadEdited({{"dot_gray: 0.06", "dot_gray: 1.2"}}); }, {"dot_gray", "1.2"});
  ExpectThrowWithMessage<ConfigError>(
      [] { LoadEdited({{"noise_std: 2.0", "noise_std: -2.0"}}); }, {"noise_std"});
}

TEST(CameraSimConfigTest, RefusesOverlappingTagsAtLoad) {
  ExpectThrowWithMessage<ConfigError>(
      [] {
        LoadEdited({{"mode: dots", "mode: apriltag"}, {"tag_size: 0.008", "tag_size: 0.012"}});
      },
      {"camera_sim_edited.yaml", "features 1 and 2", "would overlap"});
}

}  // namespace
}  // namespace pbvs
