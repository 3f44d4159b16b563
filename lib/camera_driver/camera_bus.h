#pragma once
// pbvs_camera at the bus boundary: a GrayImage out as a signed CAMERA_IMAGE, and its
// PBVS_HEALTH, which says what the camera is doing (frames captured, published, overwritten
// before they could be published, refused, and how they are stamped). No LCM transport: that
// stays in app/camera_main.cpp. The camera subscribes to nothing.

#include <cstdint>
#include <optional>
#include <string>

#include "bus/bus_endpoint.h"
#include "camera_driver/camera_driver.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct CameraBusCounters {
  int64_t captured = 0;     // frames the source delivered
  int64_t overwritten = 0;  // of those, replaced by a newer one before publication (live)
  int64_t published = 0;
  int64_t encode_failures = 0;  // images ToLcm refused (not published)
};

class CameraBus {
 public:
  // `endpoint` and `driver` must outlive the bus.
  CameraBus(BusEndpoint* endpoint, const CameraDriver* driver, std::string source);

  // CAMERA_IMAGE for the image (nullopt and *error if it cannot be encoded).
  std::optional<BusEvent> Encode(const GrayImage& image, std::string* error);
  // PBVS_HEALTH if one is due; `waiting`, if not empty, says what the camera waits for.
  std::optional<BusEvent> HealthIfDue(const std::string& waiting, int64_t now_utime);
  // The counters line of the health note and the periodic log.
  std::string Summary() const;

  CameraBusCounters& counters() { return counters_; }
  const CameraBusCounters& counters() const { return counters_; }

 private:
  BusEndpoint* endpoint_;
  const CameraDriver* driver_;
  std::string source_;
  CameraBusCounters counters_;
};

}  // namespace pbvs
