#pragma once
// The tracker at the bus boundary, free of LCM's transport: raw CAMERA_IMAGE and
// FEATURE_PREDICTION bytes in, signed IMAGE_FEATURES and PBVS_HEALTH out. Inputs pass the
// endpoint's gate (bus/bus_gate.h: bounds against the camera's image size, authentication,
// stamps, one publisher) and the translator's checks; a refused image is counted and logged
// (rate-limited), never fatal, and produces no features. The app (app/tracker_main.cpp) only
// moves bytes between LCM and this class.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus_endpoint.h"
#include "runtime/rate_limited_log.h"
#include "tracking/feature_tracker.h"
#include "tracking/frame_timing.h"

namespace pbvs {

struct TrackerBusCounters {
  int64_t rejected_images = 0;       // refused by the gate or the translator
  int64_t rejected_predictions = 0;  // refused by the gate or the translator
  int64_t tracker_errors = 0;        // the front-end threw on an image
  int64_t predictions_used = 0;
  // Images the camera published and this tracker never received: gaps in the accepted images'
  // seq (a receive buffer that overflowed while the tracker was late, or the network).
  int64_t missed_images = 0;
};

class TrackerBus {
 public:
  // tracker, endpoint and log must outlive the bus (log may be null). clock: the bus clock,
  // read after tracking for the features' publish_utime and the per-frame timing (empty:
  // publish_utime = the image's now_utime, no timing; for tests and replays).
  TrackerBus(FeatureTracker* tracker, BusEndpoint* endpoint, RateLimitedLog* log,
             double prediction_max_age_s, std::function<int64_t()> clock = {});

  // now_utime: the bus clock (publish_utime of the features, the gate's reference).
  std::vector<BusEvent> OnMessage(const std::string& channel, const void* data,
                                  std::size_t size, int64_t now_utime);
  // PBVS_HEALTH when due.
  std::vector<BusEvent> OnTick(int64_t now_utime);

  const TrackerBusCounters& counters() const { return counters_; }
  FrameTiming& timing() { return timing_; }
  int last_found() const { return last_found_; }

 private:
  std::vector<BusEvent> OnImage(const void* data, std::size_t size, int64_t now_utime);
  void OnPrediction(const void* data, std::size_t size, int64_t now_utime);
  // Counts and reports gaps in the accepted images' seq.
  void NoteSequence(const GrayImage& image, int64_t now_utime);

  FeatureTracker* tracker_;
  BusEndpoint* endpoint_;
  RateLimitedLog* log_;
  double prediction_max_age_s_;
  std::function<int64_t()> clock_;
  std::optional<FeatureFrame> prediction_;
  FrameTiming timing_;
  TrackerBusCounters counters_;
  int last_found_ = 0;
  std::optional<int64_t> last_seq_;  // of the last accepted image
};

}  // namespace pbvs
