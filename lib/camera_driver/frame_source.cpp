#include "camera_driver/frame_source.h"

#include <sys/time.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <visp3/core/vpConfig.h>
#include <visp3/core/vpImage.h>
#if defined(VISP_HAVE_V4L2)
#include <visp3/sensor/vpV4l2Grabber.h>
#endif
#if defined(VISP_HAVE_DC1394)
#include <visp3/sensor/vp1394TwoGrabber.h>
#endif

namespace pbvs {
namespace {

// A cv::Mat of 1, 3 or 4 channels of 8 bits as a GRAY8 frame.
CapturedFrame FromMat(const cv::Mat& image, const std::string& origin) {
  cv::Mat gray;
  if (image.depth() != CV_8U) {
    throw std::runtime_error(origin + ": expected 8-bit pixels, received OpenCV depth " +
                             std::to_string(image.depth()));
  }
  if (image.channels() == 1) {
    gray = image;
  } else if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else {
    throw std::runtime_error(origin + ": expected 1, 3 or 4 channels, received " +
                             std::to_string(image.channels()));
  }
  CapturedFrame frame;
  frame.width = gray.cols;
  frame.height = gray.rows;
  frame.pixels.resize(static_cast<size_t>(gray.cols) * static_cast<size_t>(gray.rows));
  for (int v = 0; v < gray.rows; ++v) {
    std::copy(gray.ptr<uint8_t>(v), gray.ptr<uint8_t>(v) + gray.cols,
              frame.pixels.begin() + static_cast<std::ptrdiff_t>(v) * gray.cols);
  }
  frame.origin = origin;
  return frame;
}

CapturedFrame FromVisp(const vpImage<unsigned char>& image, const std::string& origin) {
  CapturedFrame frame;
  frame.width = static_cast<int>(image.getWidth());
  frame.height = static_cast<int>(image.getHeight());
  frame.pixels.assign(image.bitmap, image.bitmap + image.getSize());
  frame.origin = origin;
  return frame;
}

class FolderSource final : public FrameSource {
 public:
  explicit FolderSource(const std::string& folder) : folder_(folder), files_(ImageFilesIn(folder)) {
    if (files_.empty()) {
      throw std::runtime_error("folder source " + folder +
                               ": expected image files (png, pgm, ppm, jpg, bmp, tif), found none");
    }
  }
  std::optional<CapturedFrame> Next() override {
    if (next_ >= files_.size()) return std::nullopt;
    const std::string& file = files_[next_++];
    const cv::Mat image = cv::imread(file, cv::IMREAD_UNCHANGED);
    if (image.empty()) throw std::runtime_error("folder source: cannot read the image " + file);
    return FromMat(image, file);
  }
  std::string Describe() const override {
    return "image folder " + folder_ + " (" + std::to_string(files_.size()) + " images)";
  }

 private:
  std::string folder_;
  std::vector<std::string> files_;
  size_t next_ = 0;
};

class VideoCaptureSource final : public FrameSource {
 public:
  VideoCaptureSource(const std::string& where, int api, const std::string& what)
      : where_(where), what_(what) {
    if (!capture_.open(where, api) || !capture_.isOpened()) {
      throw std::runtime_error(what + " '" + where + "': OpenCV could not open it with its " +
                               (api == cv::CAP_GSTREAMER ? "GStreamer" : "FFmpeg") +
                               " backend (for a pipeline: does it end in appsink?)");
    }
    backend_ = capture_.getBackendName();
  }
  std::optional<CapturedFrame> Next() override {
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) return std::nullopt;
    return FromMat(image, what_ + " frame " + std::to_string(frames_++));
  }
  std::string Describe() const override {
    return what_ + " '" + where_ + "' (OpenCV " + backend_ + ")";
  }

 private:
  std::string where_, what_, backend_;
  cv::VideoCapture capture_;
  int64_t frames_ = 0;
};

#if defined(VISP_HAVE_V4L2)
class V4l2Source final : public FrameSource {
 public:
  explicit V4l2Source(const std::string& device) : device_(device) {
    try {
      grabber_.setDevice(device);
      grabber_.open(image_);
    } catch (const std::exception& e) {
      throw std::runtime_error("V4L2 device " + device + ": vpV4l2Grabber could not open it: " +
                               e.what());
    }
  }
  std::optional<CapturedFrame> Next() override {
    struct timeval stamp {};
    try {
      grabber_.acquire(image_, stamp);
    } catch (const std::exception& e) {
      throw std::runtime_error("V4L2 device " + device_ + ": acquisition failed: " + e.what());
    }
    CapturedFrame frame = FromVisp(image_, device_);
    // The kernel's V4L2 buffer stamp: CLOCK_MONOTONIC (exposure_clock.h).
    frame.clock = StampClock::kMonotonic;
    frame.stamp_us = static_cast<int64_t>(stamp.tv_sec) * 1000000 + stamp.tv_usec;
    return frame;
  }
  std::string Describe() const override {
    return "V4L2 device " + device_ + " (ViSP vpV4l2Grabber, " +
           std::to_string(image_.getWidth()) + "x" + std::to_string(image_.getHeight()) + ")";
  }

 private:
  std::string device_;
  vpV4l2Grabber grabber_;
  vpImage<unsigned char> image_;
};
#endif

#if defined(VISP_HAVE_DC1394)
class Dc1394Source final : public FrameSource {
 public:
  explicit Dc1394Source(const std::string& which) : which_(which) {
    try {
      // An index on the bus or a GUID (0x...): vp1394TwoGrabber::setCamera takes either.
      grabber_.setCamera(static_cast<uint64_t>(std::stoull(which, nullptr, 0)));
      grabber_.open(image_);
    } catch (const std::exception& e) {
      throw std::runtime_error("IEEE 1394 camera " + which + ": vp1394TwoGrabber could not open it: " +
                               e.what());
    }
  }
  std::optional<CapturedFrame> Next() override {
    uint64_t stamp = 0;
    uint32_t id = 0;
    try {
      grabber_.acquire(image_, stamp, id);
    } catch (const std::exception& e) {
      throw std::runtime_error("IEEE 1394 camera " + which_ + ": acquisition failed: " + e.what());
    }
    CapturedFrame frame = FromVisp(image_, "IEEE 1394 camera " + which_);
    // libdc1394 stamps frames with the wall clock in us (exposure_clock.h).
    frame.clock = StampClock::kBus;
    frame.stamp_us = static_cast<int64_t>(stamp);
    return frame;
  }
  std::string Describe() const override {
    return "IEEE 1394 camera " + which_ + " (ViSP vp1394TwoGrabber)";
  }

 private:
  std::string which_;
  vp1394TwoGrabber grabber_{false};
  vpImage<unsigned char> image_;
};
#endif

bool IsImageFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* known : {".png", ".pgm", ".ppm", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"}) {
    if (ext == known) return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> ImageFilesIn(const std::string& folder) {
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    throw std::runtime_error("folder source: expected a folder, received '" + folder + "'");
  }
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.is_regular_file() && IsImageFile(entry.path())) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::unique_ptr<FrameSource> OpenFrameSource(const SourceSpec& spec) {
  switch (spec.kind) {
    case SourceKind::kFolder:
      return std::make_unique<FolderSource>(spec.where);
    case SourceKind::kFile:
      if (!std::filesystem::is_regular_file(spec.where)) {
        throw std::runtime_error("video file source: expected a file, received '" + spec.where + "'");
      }
      return std::make_unique<VideoCaptureSource>(spec.where, cv::CAP_FFMPEG, "video file");
    case SourceKind::kGStreamer:
      return std::make_unique<VideoCaptureSource>(spec.where, cv::CAP_GSTREAMER,
                                                  "GStreamer pipeline");
    case SourceKind::kV4l2:
#if defined(VISP_HAVE_V4L2)
      return std::make_unique<V4l2Source>(spec.where);
#else
      throw std::runtime_error("v4l2 source: this ViSP was built without V4L2 support");
#endif
    case SourceKind::kDc1394:
#if defined(VISP_HAVE_DC1394)
      return std::make_unique<Dc1394Source>(spec.where);
#else
      throw std::runtime_error("dc1394 source: this ViSP was built without libdc1394 support");
#endif
  }
  throw std::runtime_error("unknown source kind");
}

}  // namespace pbvs
