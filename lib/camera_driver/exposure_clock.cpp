#include "camera_driver/exposure_clock.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace pbvs {

void ExposureClockOptions::Validate() const {
  if (!(exposure_to_stamp_s >= 0.0) || !std::isfinite(exposure_to_stamp_s)) {
    std::ostringstream msg;
    msg << "camera: exposure_to_stamp_s: expected a finite number of seconds >= 0, received "
        << exposure_to_stamp_s;
    throw std::invalid_argument(msg.str());
  }
  if (!(max_stamp_error_s > 0.0) || !std::isfinite(max_stamp_error_s)) {
    std::ostringstream msg;
    msg << "camera: max_stamp_error_s: expected a finite number of seconds > 0, received "
        << max_stamp_error_s;
    throw std::invalid_argument(msg.str());
  }
}

ExposureClock::ExposureClock(const ExposureClockOptions& options) : options_(options) {
  options_.Validate();
}

ExposureStamp ExposureClock::Convert(StampClock clock, int64_t driver_stamp_us,
                                     int64_t bus_now_utime, int64_t monotonic_now_us) {
  const int64_t back = std::llround(1e6 * options_.exposure_to_stamp_s);
  ExposureStamp stamp;
  int64_t at = bus_now_utime;
  switch (clock) {
    case StampClock::kMonotonic:
      at = driver_stamp_us + (bus_now_utime - monotonic_now_us);
      break;
    case StampClock::kBus:
      at = driver_stamp_us;
      break;
    case StampClock::kNone:
      stamp.from_driver = false;
      break;
  }
  if (stamp.from_driver &&
      std::llabs(at - bus_now_utime) > std::llround(1e6 * options_.max_stamp_error_s)) {
    ++implausible_;
    at = bus_now_utime;
    stamp.from_driver = false;
  }
  stamp.utime = at - back;
  return stamp;
}

}  // namespace pbvs
