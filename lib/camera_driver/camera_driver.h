#pragma once
// pbvs_camera's logic, free of LCM, threads and the clock (docs/hardware.md, "The camera
// driver"): a captured frame is checked against camera.yaml, numbered and stamped with its
// exposure in the bus clock, or refused with a reason. app/camera_main.cpp moves frames from
// the source's capture thread (latest_frame.h) through it onto the bus (camera_bus.h).

#include <cstdint>
#include <optional>
#include <string>

#include "camera/pinhole_camera.h"
#include "config/bus_config.h"
#include "config/camera_config.h"
#include "camera_driver/exposure_clock.h"
#include "camera_driver/latest_frame.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct CameraDriverOptions {
  ExposureClockOptions clock;
  // A live source that delivers nothing for this long has stalled: the process exits,
  // saying so (a camera unplugged, a pipeline stuck).
  double stall_timeout_s = 2.0;
  // A recording (file, folder) is played at this rate; its frames are stamped with the
  // playback time.
  double playback_rate_hz = 30.0;
  bool loop = false;  // a recording starts again at its end instead of the process exiting
  // Throws std::invalid_argument naming the field, what was expected and what was received.
  void Validate() const;
};

// config/camera_driver.yaml: the driver's options, and the bus and camera files it names
// (paths relative to it; defaults bus.yaml's built-ins and camera.yaml beside it).
struct CameraDriverConfig {
  CameraDriverOptions options;
  BusConfig bus;
  std::string camera_file;
  CameraConfig camera;
};
// Every key optional. Throws ConfigError naming the file, the key, what was expected and
// what was received.
CameraDriverConfig LoadCameraDriverConfig(const std::string& path);

struct CameraDriverCounters {
  int64_t accepted = 0;          // frames stamped and handed to the bus
  int64_t stamp_order = 0;       // refused: exposure not after the previous frame's
  int64_t receipt_stamped = 0;   // stamped with the receipt (or playback) time, no driver stamp
  int64_t implausible_stamps = 0;  // a driver stamp too far from the receipt time: not used
};

// A frame whose size is not the one camera.yaml calibrates: the process must not publish
// images its intrinsics do not describe.
class CameraMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CameraDriver {
 public:
  CameraDriver(const CameraIntrinsics& expected, const CameraDriverOptions& options);

  // The image to publish, or nullopt with *why set. `sequence` is the source's frame number
  // (0, 1, ... as captured: a gap is a frame the camera delivered that never reached the
  // bus). Throws CameraMismatch when the size differs from camera.yaml's.
  std::optional<GrayImage> Accept(const CapturedAt& frame, int64_t sequence, std::string* why);

  const CameraDriverCounters& counters() const { return counters_; }
  const CameraDriverOptions& options() const { return options_; }

 private:
  CameraIntrinsics expected_;
  CameraDriverOptions options_;
  ExposureClock clock_;
  CameraDriverCounters counters_;
  std::optional<int64_t> last_utime_;
};

}  // namespace pbvs
