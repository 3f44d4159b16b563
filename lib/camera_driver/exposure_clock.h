#pragma once
// A driver's frame stamp converted to the bus clock (wall-clock us since the epoch, the
// clock of every utime on the bus: docs/DESIGN.md "Time").
//
// - V4L2 stamps its buffers with CLOCK_MONOTONIC at the end of the frame's transfer
//   (V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC, the only kind the kernel's drivers set today). The
//   offset of the bus clock to the monotonic one is read at every frame (two clock reads back
//   to back), so a wall-clock step (NTP) moves the converted stamps with it.
// - libdc1394 stamps with the wall clock already: taken as it is.
// - A pipeline, video file or folder has no capture stamp we can trust: the frame's receipt
//   time is used (a live pipeline), or the playback time (a recording).
// Either way the exposure is then taken `exposure_to_stamp_s` (config: the sensor's readout
// and transfer after the middle of the exposure, which no driver reports) before the stamp.

#include <cstdint>
#include <optional>

namespace pbvs {

enum class StampClock {
  kMonotonic,  // CLOCK_MONOTONIC us
  kBus,        // wall-clock us (the bus clock)
  kNone,       // no stamp from the driver: the receipt time
};

struct ExposureClockOptions {
  double exposure_to_stamp_s = 0.0;  // s from the middle of the exposure to the stamp, >= 0
  // A converted exposure further than this from the receipt time is not trusted (a driver
  // on another clock): the receipt time is used instead and the frame counted.
  double max_stamp_error_s = 1.0;
  void Validate() const;
};

struct ExposureStamp {
  int64_t utime = 0;        // us, bus clock: the exposure
  bool from_driver = true;  // false: the receipt time stood in
};

class ExposureClock {
 public:
  explicit ExposureClock(const ExposureClockOptions& options);

  // driver_stamp_us in `clock` (ignored for kNone); bus_now_utime and monotonic_now_us read
  // back to back when the frame was received.
  ExposureStamp Convert(StampClock clock, int64_t driver_stamp_us, int64_t bus_now_utime,
                        int64_t monotonic_now_us);
  int64_t implausible_stamps() const { return implausible_; }

 private:
  ExposureClockOptions options_;
  int64_t implausible_ = 0;
};

}  // namespace pbvs
