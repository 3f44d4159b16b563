#include "camera_driver/video_export.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <stdexcept>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

TEST(VideoExportTest, FramesComeBackBitForBitFromAnFfv1File) {
  test::TempDir dir;
  const std::filesystem::path frames = dir.path() / "frames";
  std::filesystem::create_directories(frames);
  cv::RNG random(7);
  for (int k = 0; k < 12; ++k) {
    cv::Mat image(48, 64, CV_8UC1);
    random.fill(image, cv::RNG::UNIFORM, 0, 256);  // noise: nothing for a codec to smooth
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.png", k);
    ASSERT_TRUE(cv::imwrite((frames / name).string(), image));
  }
  const VideoExportResult r =
      ExportFramesToVideo(frames.string(), (dir.path() / "footage.mkv").string());
  EXPECT_EQ(r.frames, 12);
  EXPECT_EQ(r.read_back, 12);
  EXPECT_EQ(r.identical, 12);
  EXPECT_EQ(r.max_abs_difference, 0);
}

TEST(VideoExportTest, ALossyCodecIsMeasuredAsSuch) {
  test::TempDir dir;
  const std::filesystem::path frames = dir.path() / "frames";
  std::filesystem::create_directories(frames);
  cv::RNG random(8);
  for (int k = 0; k < 4; ++k) {
    cv::Mat image(48, 64, CV_8UC1);
    random.fill(image, cv::RNG::UNIFORM, 0, 256);
    ASSERT_TRUE(cv::imwrite((frames / ("f" + std::to_string(k) + ".png")).string(), image));
  }
  const VideoExportResult r =
      ExportFramesToVideo(frames.string(), (dir.path() / "footage.avi").string(), "MJPG");
  EXPECT_EQ(r.read_back, 4);
  EXPECT_LT(r.identical, 4);
  EXPECT_GT(r.max_abs_difference, 0);
}

TEST(VideoExportTest, BadInputIsAClearError) {
  test::TempDir dir;
  EXPECT_TRUE(Contains(test::ErrorOf<std::runtime_error>([&] {
                         ExportFramesToVideo(dir.path().string(), (dir.path() / "x.mkv").string());
                       }),
                       "no images in the folder"));
  EXPECT_TRUE(Contains(test::ErrorOf<std::runtime_error>([&] {
                         ExportFramesToVideo(dir.path().string(), "x.mkv", "FFV");
                       }),
                       "expected a four-character code"));
}

}  // namespace
}  // namespace pbvs
