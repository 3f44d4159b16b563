#include "camera_driver/camera_driver.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "config/yaml_fields.h"
#include "config/yaml_reader.h"

namespace pbvs {

void CameraDriverOptions::Validate() const {
  clock.Validate();
  const auto positive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream msg;
      msg << "camera: " << name << ": expected a finite number > 0, received " << value;
      throw std::invalid_argument(msg.str());
    }
  };
  positive(stall_timeout_s, "stall_timeout_s");
  positive(playback_rate_hz, "playback_rate_hz");
}

// The driver's keys, declared once (config/yaml_fields.h); "bus" and "camera" are the
// loader's.
template <typename Archive>
void Serialize(Archive* a, CameraDriverOptions* o) {
  a->Visit("exposure_to_stamp_s", &o->clock.exposure_to_stamp_s);
  a->Visit("max_stamp_error_s", &o->clock.max_stamp_error_s);
  a->Visit("stall_timeout_s", &o->stall_timeout_s);
  a->Visit("playback_rate_hz", &o->playback_rate_hz);
  a->Visit("loop", &o->loop);
}

CameraDriverConfig LoadCameraDriverConfig(const std::string& path) {
  const YamlReader reader = YamlReader::FromFile(path);
  CameraDriverConfig config;
  ReadYamlFields(reader, &config.options, {"bus", "camera"});
  reader.Check("", "valid camera driver options", [&] { config.options.Validate(); });
  config.bus = BusConfigOf(reader);
  config.camera_file = reader.Has("camera")
                           ? reader.GetPath("camera")
                           : (std::filesystem::path(path).parent_path() / "camera.yaml").string();
  config.camera = LoadCameraConfig(config.camera_file);
  return config;
}

CameraDriver::CameraDriver(const CameraIntrinsics& expected, const CameraDriverOptions& options)
    : expected_(expected), options_(options), clock_(options.clock) {
  options_.Validate();
}

std::optional<GrayImage> CameraDriver::Accept(const CapturedAt& at, int64_t sequence,
                                              std::string* why) {
  const CapturedFrame& frame = at.frame;
  if (frame.width != expected_.width || frame.height != expected_.height) {
    std::ostringstream msg;
    msg << "expected " << expected_.width << "x" << expected_.height
        << " images (camera.yaml's intrinsics), received " << frame.width << "x" << frame.height
        << " from " << frame.origin
        << ": calibrate this camera mode (pbvs_calibrate_camera) or set the source to "
        << expected_.width << "x" << expected_.height;
    throw CameraMismatch(msg.str());
  }
  if (frame.pixels.size() != static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height)) {
    throw CameraMismatch("expected " + std::to_string(frame.width * frame.height) +
                         " GRAY8 bytes from " + frame.origin + ", received " +
                         std::to_string(frame.pixels.size()));
  }
  const int64_t implausible_before = clock_.implausible_stamps();
  const ExposureStamp stamp =
      clock_.Convert(frame.clock, frame.stamp_us, at.bus_utime, at.monotonic_us);
  counters_.implausible_stamps += clock_.implausible_stamps() - implausible_before;
  if (!stamp.from_driver) ++counters_.receipt_stamped;
  if (last_utime_ && stamp.utime <= *last_utime_) {
    ++counters_.stamp_order;
    *why = "frame " + std::to_string(sequence) + " exposed at utime " + std::to_string(stamp.utime) +
           ", not after the previous frame's " + std::to_string(*last_utime_) + ": not published";
    return std::nullopt;
  }
  last_utime_ = stamp.utime;
  GrayImage image;
  image.utime = stamp.utime;
  image.seq = sequence;
  image.width = frame.width;
  image.height = frame.height;
  image.pixels = frame.pixels;
  ++counters_.accepted;
  return image;
}

}  // namespace pbvs
