#include "camera_driver/frame_source.h"

#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

// A 64x48 test pattern whose pixels depend on the frame k.
cv::Mat Pattern(int k, int type) {
  cv::Mat image(48, 64, type);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const uint8_t level = static_cast<uint8_t>((u * 4 + v + 10 * k) & 0xff);
      if (type == CV_8UC1) {
        image.at<uint8_t>(v, u) = level;
      } else {
        image.at<cv::Vec3b>(v, u) = cv::Vec3b(level, level, level);
      }
    }
  }
  return image;
}

TEST(FrameSourceTest, AFolderIsPlayedInNameOrderAsGray8AndThenEnds) {
  const test::TempDir dir;
  // Written out of order, one in colour, with a file that is not an image.
  cv::imwrite((dir.path() / "frame_0002.png").string(), Pattern(2, CV_8UC1));
  cv::imwrite((dir.path() / "frame_0000.png").string(), Pattern(0, CV_8UC1));
  cv::imwrite((dir.path() / "frame_0001.png").string(), Pattern(1, CV_8UC3));
  dir.Write("notes.txt", "not an image");
  const std::unique_ptr<FrameSource> source =
      OpenFrameSource(ParseSourceSpec("folder:" + dir.path().string()));
  EXPECT_NE(source->Describe().find("3 images"), std::string::npos) << source->Describe();
  for (int k = 0; k < 3; ++k) {
    const std::optional<CapturedFrame> frame = source->Next();
    ASSERT_TRUE(frame.has_value()) << k;
    EXPECT_EQ(frame->width, 64);
    EXPECT_EQ(frame->height, 48);
    EXPECT_EQ(frame->clock, StampClock::kNone);
    const cv::Mat expected = Pattern(k, CV_8UC1);
    EXPECT_EQ(frame->pixels[5 * 64 + 7], expected.at<uint8_t>(5, 7)) << k;
    EXPECT_NE(frame->origin.find("frame_000" + std::to_string(k)), std::string::npos);
  }
  EXPECT_FALSE(source->Next().has_value());
}

TEST(FrameSourceTest, AVideoFileIsReadFrameByFrame) {
  const test::TempDir dir;
  const std::string path = (dir.path() / "run.avi").string();
  // OpenCV's own MJPEG writer (no codec library needed; colour, which the source turns to
  // GRAY8); read back with FFmpeg.
  cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                         30.0, cv::Size(64, 48), /*isColor=*/true);
  ASSERT_TRUE(writer.isOpened());
  for (int k = 0; k < 12; ++k) writer.write(Pattern(k, CV_8UC3));
  writer.release();
  const std::unique_ptr<FrameSource> source = OpenFrameSource(ParseSourceSpec("file:" + path));
  int frames = 0;
  while (const std::optional<CapturedFrame> frame = source->Next()) {
    EXPECT_EQ(frame->width, 64);
    EXPECT_EQ(frame->height, 48);
    // JPEG is lossy: the pattern within a few grey levels.
    EXPECT_NEAR(frame->pixels[5 * 64 + 7], Pattern(frames, CV_8UC1).at<uint8_t>(5, 7), 8);
    ++frames;
  }
  EXPECT_EQ(frames, 12);
}

TEST(FrameSourceTest, AGStreamerPipelineDeliversItsFrames) {
  const std::unique_ptr<FrameSource> source = OpenFrameSource(ParseSourceSpec(
      "gstreamer:videotestsrc num-buffers=5 ! video/x-raw,width=64,height=48 ! videoconvert "
      "! video/x-raw,format=GRAY8 ! appsink"));
  int frames = 0;
  while (const std::optional<CapturedFrame> frame = source->Next()) {
    EXPECT_EQ(frame->width, 64);
    EXPECT_EQ(frame->pixels.size(), 64u * 48u);
    ++frames;
  }
  EXPECT_EQ(frames, 5);
}

TEST(FrameSourceTest, SourcesThatCannotOpenSayWhich) {
  const test::TempDir dir;
  ExpectThrowWithMessage<std::runtime_error>(
      [&] { OpenFrameSource(ParseSourceSpec("folder:" + dir.path().string())); },
      {"expected image files", "found none"});
  ExpectThrowWithMessage<std::runtime_error>(
      [&] { OpenFrameSource(ParseSourceSpec("folder:/nonexistent/frames")); },
      {"expected a folder", "received '/nonexistent/frames'"});
  ExpectThrowWithMessage<std::runtime_error>(
      [&] { OpenFrameSource(ParseSourceSpec("file:/nonexistent.avi")); },
      {"expected a file", "received '/nonexistent.avi'"});
  ExpectThrowWithMessage<std::runtime_error>(
      [&] { OpenFrameSource(ParseSourceSpec("v4l2:/dev/pbvs_no_such_camera")); },
      {"V4L2 device /dev/pbvs_no_such_camera", "could not open it"});
  ExpectThrowWithMessage<std::runtime_error>(
      [&] { OpenFrameSource(ParseSourceSpec("gstreamer:no_such_element ! appsink")); },
      {"GStreamer pipeline", "could not open it"});
}

}  // namespace
}  // namespace pbvs
