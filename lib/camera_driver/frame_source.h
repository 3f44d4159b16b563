#pragma once
// A camera or a recording, one frame at a time (docs/hardware.md, "The camera driver"). The
// implementations wrap what ViSP and OpenCV already ship (vpV4l2Grabber, vp1394TwoGrabber,
// cv::VideoCapture's GStreamer and FFmpeg backends, cv::imread); this is only the glue.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera_driver/exposure_clock.h"
#include "camera_driver/source_spec.h"

namespace pbvs {

struct CapturedFrame {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // GRAY8, row-major, width * height (colour is converted)
  StampClock clock = StampClock::kNone;
  int64_t stamp_us = 0;         // the driver's stamp in `clock` (kNone: none)
  std::string origin;           // e.g. the image file's name, for messages
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame; blocks until the camera delivers one. nullopt: a recording has ended.
  // Throws std::runtime_error when the source fails (the message names it).
  virtual std::optional<CapturedFrame> Next() = 0;
  // "V4L2 device /dev/video0 (vpV4l2Grabber)", for the start-up line.
  virtual std::string Describe() const = 0;
};

// Opens the source. Throws std::runtime_error naming the source and what failed (no such
// device, no GStreamer support, an empty folder, ...).
std::unique_ptr<FrameSource> OpenFrameSource(const SourceSpec& spec);

// The image files of a folder in name order (png, pgm, ppm, jpg, jpeg, bmp, tif, tiff).
std::vector<std::string> ImageFilesIn(const std::string& folder);

}  // namespace pbvs
