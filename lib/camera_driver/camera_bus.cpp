#include "camera_driver/camera_bus.h"

#include <sstream>
#include <stdexcept>

#include "lcm_bridge/channels.h"
#include "lcm_bridge/image_translators.h"

namespace pbvs {

CameraBus::CameraBus(BusEndpoint* endpoint, const CameraDriver* driver, std::string source)
    : endpoint_(endpoint), driver_(driver), source_(std::move(source)) {}

std::optional<BusEvent> CameraBus::Encode(const GrayImage& image, std::string* error) {
  try {
    BusEvent event = endpoint_->Encode(kCameraImageChannel, ToLcm(image));
    ++counters_.published;
    return event;
  } catch (const std::exception& e) {
    ++counters_.encode_failures;
    *error = std::string("CAMERA_IMAGE not published: ") + e.what();
    return std::nullopt;
  }
}

std::string CameraBus::Summary() const {
  const CameraDriverCounters& d = driver_->counters();
  std::ostringstream out;
  out << source_ << ": " << counters_.captured << " frames captured, " << counters_.published
      << " published, " << counters_.overwritten
      << " overwritten by a newer frame before publication, " << d.stamp_order
      << " refused (exposure not after the previous), " << d.receipt_stamped
      << " stamped on receipt (no driver stamp), " << d.implausible_stamps
      << " driver stamps implausible, " << counters_.encode_failures << " encode failures";
  return out.str();
}

std::optional<BusEvent> CameraBus::HealthIfDue(const std::string& waiting, int64_t now_utime) {
  std::string note = Summary();
  if (!waiting.empty()) note = waiting + "; " + note;
  if (!endpoint_->has_key()) note = endpoint_->gate().no_key_reason() + "; " + note;
  return endpoint_->HealthIfDue(note, now_utime);
}

}  // namespace pbvs
