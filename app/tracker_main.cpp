// pbvs_tracker: camera images to labelled image features. Subscribes CAMERA_IMAGE and
// FEATURE_PREDICTION, publishes IMAGE_FEATURES for every image; the front-ends are in
// lib/tracking/, this file only ties them to LCM and the clock.

#include <iomanip>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "lcm_bridge/feature_translators.h"
#include "lcm_bridge/image_translators.h"
#include "lcm_bridge/lcm_codec.h"
#include "runtime/process.h"
#include "tracking/feature_tracker.h"
#include "tracking/frame_timing.h"
#include "tracking/tracker_config.h"

namespace {

constexpr const char* kName = "pbvs_tracker";
constexpr const char* kImageChannel = "CAMERA_IMAGE";
constexpr const char* kPredictionChannel = "FEATURE_PREDICTION";
constexpr const char* kFeaturesChannel = "IMAGE_FEATURES";
constexpr int64_t kReportIntervalUtime = 5000000;  // the periodic log line, us
constexpr int kReceiveTimeoutMs = 100;             // bounds the reaction to SIGINT / SIGTERM
// Images queued in LCM at most: a tracker that falls behind drops old frames rather than
// publishing features ever later.
constexpr int kImageQueueCapacity = 2;

constexpr const char* kUsage = R"(usage: pbvs_tracker [options]

Finds the target's features in every CAMERA_IMAGE and publishes them, labelled, on
IMAGE_FEATURES (with the image's utime and seq). A fresh FEATURE_PREDICTION from the
estimator seeds and limits the search. Front-ends: `dots` (dark dots of distinct sizes,
labelled by area) and `apriltag` (tag36h11, tag ID = label). Stops with SIGINT / SIGTERM.

options:
  --config FILE    tracker config (default: config/tracker.yaml)
  --mode MODE      dots or apriltag (overrides the config's mode)
  --lcm-url URL    LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)
  --help           this text
)";

// A problem that may repeat every frame (a broken camera driver) is printed at most once per
// interval, with the number of occurrences since the last print.
class RateLimitedLog {
 public:
  void Report(const std::string& what, int64_t now_utime) {
    ++pending_;
    if (last_utime_ >= 0 && now_utime - last_utime_ < kReportIntervalUtime) return;
    std::cerr << kName << ": " << what;
    if (pending_ > 1) std::cerr << " (" << pending_ << " such since the last report)";
    std::cerr << std::endl;
    pending_ = 0;
    last_utime_ = now_utime;
  }

 private:
  int64_t last_utime_ = -1;
  int64_t pending_ = 0;
};

class TrackerNode {
 public:
  TrackerNode(lcm::LCM* lcm, std::unique_ptr<pbvs::FeatureTracker> tracker,
              double prediction_max_age_s)
      : lcm_(lcm), tracker_(std::move(tracker)), prediction_max_age_s_(prediction_max_age_s) {}

  // Decodes each message itself (rather than letting LCM decode), so that a malformed one is
  // counted and reported, never fatal.
  void OnImage(const lcm::ReceiveBuffer* buffer, const std::string& /*channel*/) {
    const int64_t receive_utime = pbvs::NowUtime();
    pbvs::GrayImage image;
    try {
      image = pbvs::FromLcm(
          pbvs::DecodeLcm<pbvs::image_t>(buffer->data, static_cast<size_t>(buffer->data_size)));
    } catch (const std::invalid_argument& e) {
      ++rejected_images_;
      rejection_log_.Report(std::string("rejected a CAMERA_IMAGE: ") + e.what(), receive_utime);
      return;
    }
    const pbvs::FeatureFrame* prediction = nullptr;
    if (prediction_ && pbvs::IsPredictionFresh(*prediction_, image, prediction_max_age_s_)) {
      prediction = &*prediction_;
      ++predictions_used_;
    }
    const int64_t start_utime = pbvs::MonotonicUtime();
    std::vector<pbvs::ImageFeature> features;
    try {
      features = tracker_->Track(image, prediction);
    } catch (const std::exception& e) {
      ++tracker_errors_;
      error_log_.Report(
          std::string("tracking failed on image ") + std::to_string(image.seq) + ": " + e.what(),
          receive_utime);
      return;
    }
    timing_.Add(static_cast<double>(pbvs::MonotonicUtime() - start_utime) * 1e-3);
    last_found_ = 0;
    for (const pbvs::ImageFeature& feature : features) last_found_ += feature.found ? 1 : 0;
    const pbvs::image_features_t message =
        pbvs::ToLcm(pbvs::MakeFeatureFrame(image, std::move(features), pbvs::NowUtime()));
    lcm_->publish(kFeaturesChannel, &message);
  }

  void OnPrediction(const lcm::ReceiveBuffer* buffer, const std::string& /*channel*/) {
    try {
      prediction_ = pbvs::FromLcm(pbvs::DecodeLcm<pbvs::image_features_t>(
          buffer->data, static_cast<size_t>(buffer->data_size)));
    } catch (const std::invalid_argument& e) {
      ++rejected_predictions_;
      rejection_log_.Report(std::string("rejected a FEATURE_PREDICTION: ") + e.what(),
                            pbvs::NowUtime());
    }
  }

  // The periodic line: rate, timing over the interval, counters since the start.
  void Report(double interval_s) {
    const pbvs::TrackerCounters& c = tracker_->counters();
    std::ostringstream line;
    line << std::fixed << std::setprecision(2) << kName << ": " << timing_.count() << " frames in "
         << interval_s << " s, track mean " << timing_.mean_ms() << " ms max " << timing_.max_ms()
         << " ms; last frame " << last_found_ << "/" << tracker_->labels().size()
         << " found; totals: frames " << c.frames << ", found " << c.features_found << ", lost "
         << c.lost << ", relabelled " << c.relabelled << ", detections " << c.detections
         << " (refused " << c.detection_refusals << ", conflicts " << c.label_conflicts
         << "), predictions used " << predictions_used_ << ", rejected images " << rejected_images_
         << ", rejected predictions " << rejected_predictions_ << ", tracker errors "
         << tracker_errors_;
    const std::string diagnostics = tracker_->diagnostics();
    if (!diagnostics.empty()) line << "; " << diagnostics;
    std::cerr << line.str() << std::endl;
    timing_.Clear();
  }

 private:
  lcm::LCM* lcm_;
  std::unique_ptr<pbvs::FeatureTracker> tracker_;
  double prediction_max_age_s_;
  std::optional<pbvs::FeatureFrame> prediction_;
  pbvs::FrameTiming timing_;
  RateLimitedLog rejection_log_;
  RateLimitedLog error_log_;
  int last_found_ = 0;
  int64_t rejected_images_ = 0;
  int64_t rejected_predictions_ = 0;
  int64_t tracker_errors_ = 0;
  int64_t predictions_used_ = 0;
};

int Run(const pbvs::CommandLine& cli, const std::string& config_path) {
  pbvs::TrackerConfig config = pbvs::LoadTrackerConfig(config_path);
  if (cli.Has("mode")) {
    try {
      config.mode = pbvs::ParseTrackerMode(cli.Get("mode", ""));
    } catch (const std::invalid_argument& e) {
      throw pbvs::CommandLineError(std::string("--mode: ") + e.what());
    }
  }
  std::unique_ptr<pbvs::FeatureTracker> tracker = pbvs::MakeFeatureTracker(config);
  const std::string lcm_url = pbvs::ResolveLcmUrl(cli);
  const std::string lcm_name = lcm_url.empty() ? std::string("(LCM default)") : lcm_url;
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM at '" + lcm_name + "'");

  std::string labels;
  for (const int label : tracker->labels()) {
    labels += (labels.empty() ? "" : ", ") + std::to_string(label);
  }
  std::cerr << kName << ": mode " << tracker->name() << ", labels {" << labels << "} from "
            << config.target_file << ", config " << config_path << ", LCM " << lcm_name << ": "
            << kImageChannel << " + " << kPredictionChannel << " -> " << kFeaturesChannel << "\n"
            << pbvs::TrackerConfigToYaml(config) << std::flush;

  TrackerNode node(&lcm, std::move(tracker), config.prediction_max_age_s);
  lcm::Subscription* images = lcm.subscribe(kImageChannel, &TrackerNode::OnImage, &node);
  images->setQueueCapacity(kImageQueueCapacity);
  lcm.subscribe(kPredictionChannel, &TrackerNode::OnPrediction, &node);

  int64_t report_utime = pbvs::MonotonicUtime();
  while (!pbvs::ShutdownRequested()) {
    // A signal interrupts the wait; LCM then returns and the loop sees the request.
    if (lcm.handleTimeout(kReceiveTimeoutMs) < 0 && !pbvs::ShutdownRequested()) {
      throw std::runtime_error("LCM receive failed on " + lcm_name);
    }
    const int64_t now_utime = pbvs::MonotonicUtime();
    if (now_utime - report_utime >= kReportIntervalUtime) {
      node.Report(static_cast<double>(now_utime - report_utime) * 1e-6);
      report_utime = now_utime;
    }
  }
  node.Report(static_cast<double>(pbvs::MonotonicUtime() - report_utime) * 1e-6);
  std::cerr << kName << ": stopping" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pbvs::ProcessSpec spec;
  spec.name = kName;
  spec.usage = kUsage;
  spec.value_flags = {"mode"};
  spec.default_config = "tracker.yaml";
  return pbvs::RunProcess(spec, argc, argv, Run);
}
