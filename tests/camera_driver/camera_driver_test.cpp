#include "camera_driver/camera_driver.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "config/yaml_reader.h"
#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

CameraIntrinsics Vga() {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  return k;
}

CapturedAt Frame(int width, int height, StampClock clock, int64_t stamp, int64_t bus_now,
                 int64_t monotonic_now) {
  CapturedAt at;
  at.frame.width = width;
  at.frame.height = height;
  at.frame.pixels.assign(static_cast<size_t>(width) * static_cast<size_t>(height), 7);
  at.frame.clock = clock;
  at.frame.stamp_us = stamp;
  at.frame.origin = "test camera";
  at.bus_utime = bus_now;
  at.monotonic_us = monotonic_now;
  return at;
}

constexpr int64_t kBus = 1797876137000000;
constexpr int64_t kMono = 4000000000;

TEST(CameraDriverTest, AFrameIsNumberedStampedAndPassedOn) {
  CameraDriverOptions options;
  options.clock.exposure_to_stamp_s = 0.005;
  CameraDriver driver(Vga(), options);
  std::string why;
  const std::optional<GrayImage> image =
      driver.Accept(Frame(640, 480, StampClock::kMonotonic, kMono - 2000, kBus, kMono), 17, &why);
  ASSERT_TRUE(image.has_value()) << why;
  EXPECT_EQ(image->seq, 17);
  EXPECT_EQ(image->utime, kBus - 2000 - 5000);
  EXPECT_EQ(image->width, 640);
  EXPECT_EQ(image->pixels.size(), 640u * 480u);
  EXPECT_EQ(driver.counters().accepted, 1);
  EXPECT_EQ(driver.counters().receipt_stamped, 0);
}

TEST(CameraDriverTest, AnImageOfAnotherSizeThanCameraYamlStopsWithBothSizes) {
  CameraDriver driver(Vga(), CameraDriverOptions{});
  std::string why;
  test::ExpectThrowWithMessage<CameraMismatch>(
      [&] { driver.Accept(Frame(1280, 720, StampClock::kNone, 0, kBus, kMono), 0, &why); },
      {"expected 640x480 images (camera.yaml's intrinsics)", "received 1280x720 from test camera"});
}

TEST(CameraDriverTest, AnExposureNotAfterThePreviousIsRefusedWithItsReason) {
  CameraDriver driver(Vga(), CameraDriverOptions{});
  std::string why;
  ASSERT_TRUE(driver.Accept(Frame(640, 480, StampClock::kBus, kBus, kBus, kMono), 0, &why));
  EXPECT_FALSE(driver.Accept(Frame(640, 480, StampClock::kBus, kBus, kBus + 10, kMono), 1, &why));
  EXPECT_NE(why.find("not after the previous frame's"), std::string::npos) << why;
  EXPECT_EQ(driver.counters().stamp_order, 1);
  EXPECT_TRUE(driver.Accept(Frame(640, 480, StampClock::kBus, kBus + 33333, kBus + 33400, kMono), 2, &why));
}

TEST(CameraDriverTest, TheShippedConfigLoadsAndBadKeysAreRefused) {
  const CameraDriverConfig config =
      LoadCameraDriverConfig(test::SourceConfigDir() + "/camera_driver.yaml");
  EXPECT_EQ(config.options.stall_timeout_s, 2.0);
  EXPECT_EQ(config.options.playback_rate_hz, 30.0);
  EXPECT_EQ(config.camera.intrinsics.width, 640);
  EXPECT_NE(config.camera_file.find("camera.yaml"), std::string::npos);
  const test::TempDir dir;
  const std::string bad = dir.Write("camera_driver.yaml",
                                    "camera: " + test::SourceConfigDir() + "/camera.yaml\n"
                                    "stall_timeout: 3\n");
  test::ExpectThrowWithMessage<ConfigError>([&] { LoadCameraDriverConfig(bad); },
                                            {"stall_timeout"});
  const std::string negative = dir.Write("negative.yaml",
                                         "camera: " + test::SourceConfigDir() + "/camera.yaml\n"
                                         "playback_rate_hz: -1\n");
  test::ExpectThrowWithMessage<ConfigError>([&] { LoadCameraDriverConfig(negative); },
                                            {"playback_rate_hz", "received -1"});
}

}  // namespace
}  // namespace pbvs
