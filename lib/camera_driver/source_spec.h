#pragma once
// Which camera pbvs_camera reads (docs/hardware.md): --source KIND:WHERE.
//   v4l2:/dev/video0          a V4L2 device (ViSP's vpV4l2Grabber)
//   dc1394:0                  an IEEE 1394 camera by index on the bus, or dc1394:0x<GUID>
//                             (ViSP's vp1394TwoGrabber)
//   gstreamer:PIPELINE        a GStreamer pipeline ending in appsink (OpenCV's backend)
//   file:PATH                 a video file (OpenCV's FFmpeg backend), played at --rate
//   folder:DIR                the images of a folder in name order, played at --rate

#include <cstdint>
#include <string>

namespace pbvs {

enum class SourceKind { kV4l2, kDc1394, kGStreamer, kFile, kFolder };
const char* ToString(SourceKind kind);

struct SourceSpec {
  SourceKind kind = SourceKind::kV4l2;
  std::string where;  // the device, index or GUID, pipeline, file or folder
  // A live camera: frames come at the camera's pace and only the newest counts; a recording
  // (file, folder) is played at a rate of our choosing and every frame counts.
  bool live() const { return kind == SourceKind::kV4l2 || kind == SourceKind::kDc1394 ||
                             kind == SourceKind::kGStreamer; }
};

// Parses "KIND:WHERE". Throws std::invalid_argument naming what was expected and received.
SourceSpec ParseSourceSpec(const std::string& text);

}  // namespace pbvs
