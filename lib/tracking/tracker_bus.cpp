#include "tracking/tracker_bus.h"

#include <stdexcept>

#include "bus/process_health.h"
#include "lcm_bridge/channels.h"
#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/image_translators.h"

namespace pbvs {

TrackerBus::TrackerBus(FeatureTracker* tracker, BusEndpoint* endpoint, RateLimitedLog* log,
                       double prediction_max_age_s, std::function<int64_t()> clock)
    : tracker_(tracker),
      endpoint_(endpoint),
      log_(log),
      prediction_max_age_s_(prediction_max_age_s),
      clock_(std::move(clock)) {
  endpoint_->gate().Watch(kCameraImageChannel);
  endpoint_->gate().Watch(kFeaturePredictionChannel);
}

std::vector<BusEvent> TrackerBus::OnMessage(const std::string& channel, const void* data,
                                            std::size_t size, int64_t now_utime) {
  std::vector<BusEvent> events;
  if (channel == kCameraImageChannel) events = OnImage(data, size, now_utime);
  if (channel == kFeaturePredictionChannel) OnPrediction(data, size, now_utime);
  std::vector<BusEvent> tick = OnTick(now_utime);
  for (BusEvent& event : tick) events.push_back(std::move(event));
  return events;
}

std::vector<BusEvent> TrackerBus::OnTick(int64_t now_utime) {
  std::vector<BusEvent> events;
  std::string note = std::to_string(last_found_) + "/" + std::to_string(tracker_->labels().size()) +
                     " features found in the last image";
  if (counters_.missed_images > 0) {
    note += "; " + MissedImagesNote(counters_.missed_images);
  }
  if (!endpoint_->has_key()) note = endpoint_->gate().no_key_reason() + "; " + note;
  if (std::optional<BusEvent> health = endpoint_->HealthIfDue(note, now_utime)) {
    events.push_back(std::move(*health));
  }
  return events;
}

std::vector<BusEvent> TrackerBus::OnImage(const void* data, std::size_t size, int64_t now_utime) {
  BusGate& gate = endpoint_->gate();
  const Admission<image_t> admission = gate.Admit<image_t>(kCameraImageChannel, data, size, now_utime);
  if (!admission.note.empty() && log_ != nullptr) log_->Note(admission.note);
  GrayImage image;
  try {
    if (!admission) throw std::invalid_argument(admission.reason);
    image = FromLcm(*admission.message);
  } catch (const std::invalid_argument& e) {
    if (admission) gate.CountInvalid(kCameraImageChannel, std::string(kCameraImageChannel) + ": " + e.what());
    ++counters_.rejected_images;
    if (log_ != nullptr) {
      log_->Log(std::string("image_") +
                       ToString(admission ? BusRefusal::kInvalid : admission.refusal),
                   std::string("rejected a CAMERA_IMAGE: ") + e.what(), now_utime);
    }
    return {};
  }
  NoteSequence(image, now_utime);
  const FeatureFrame* prediction = nullptr;
  if (prediction_ && IsPredictionFresh(*prediction_, image, prediction_max_age_s_)) {
    prediction = &*prediction_;
    ++counters_.predictions_used;
  }
  const int64_t start_utime = clock_ ? clock_() : now_utime;
  std::vector<ImageFeature> features;
  try {
    features = tracker_->Track(image, prediction);
  } catch (const std::exception& e) {
    ++counters_.tracker_errors;
    if (log_ != nullptr) {
      log_->Log("tracker_error",
                   "tracking failed on image " + std::to_string(image.seq) + ": " + e.what(),
                   now_utime);
    }
    return {};
  }
  const int64_t done_utime = clock_ ? clock_() : now_utime;
  if (clock_) timing_.Add(static_cast<double>(done_utime - start_utime) * 1e-3);
  last_found_ = 0;
  for (const ImageFeature& feature : features) last_found_ += feature.found ? 1 : 0;
  std::vector<BusEvent> events;
  events.push_back(endpoint_->Encode(
      kImageFeaturesChannel, ToLcm(MakeFeatureFrame(image, std::move(features), done_utime))));
  return events;
}

void TrackerBus::NoteSequence(const GrayImage& image, int64_t now_utime) {
  // The gate has already refused a stream that goes backwards; a seq at or below the last is
  // a new camera stream (a restarted camera), which starts counting afresh.
  if (last_seq_ && image.seq > *last_seq_ + 1) {
    const int64_t missed = image.seq - *last_seq_ - 1;
    counters_.missed_images += missed;
    if (log_ != nullptr) {
      log_->Log("image_gap",
                   "never received " + std::to_string(missed) + " image(s) (seq " +
                       std::to_string(*last_seq_ + 1) + ".." + std::to_string(image.seq - 1) +
                       "): the receive buffer overflowed while the tracker was late, or the "
                       "network lost them; " + std::to_string(counters_.missed_images) +
                       " since the start",
                   now_utime);
    }
  }
  last_seq_ = image.seq;
}

void TrackerBus::OnPrediction(const void* data, std::size_t size, int64_t now_utime) {
  BusGate& gate = endpoint_->gate();
  const Admission<image_features_t> admission =
      gate.Admit<image_features_t>(kFeaturePredictionChannel, data, size, now_utime);
  if (!admission.note.empty() && log_ != nullptr) log_->Note(admission.note);
  try {
    if (!admission) throw std::invalid_argument(admission.reason);
    prediction_ = FromLcm(*admission.message);
  } catch (const std::invalid_argument& e) {
    if (admission) {
      gate.CountInvalid(kFeaturePredictionChannel, std::string(kFeaturePredictionChannel) + ": " + e.what());
    }
    ++counters_.rejected_predictions;
    if (log_ != nullptr) {
      log_->Log(std::string("prediction_") +
                       ToString(admission ? BusRefusal::kInvalid : admission.refusal),
                   std::string("rejected a FEATURE_PREDICTION: ") + e.what(), now_utime);
    }
  }
}

}  // namespace pbvs
