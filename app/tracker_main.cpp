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

#include <unistd.h>

#include <vector>

#include "bus/bus_endpoint.h"
#include "runtime/live_bus.h"
#include "runtime/process.h"
#include "runtime/rate_limited_log.h"
#include "tracking/feature_tracker.h"
#include "tracking/frame_timing.h"
#include "tracking/tracker_bus.h"
#include "tracking/tracker_config.h"
#include "lcm_bridge/channels.h"

namespace {

constexpr const char* kName = "pbvs_tracker";
constexpr const char* kImageChannel = pbvs::kCameraImageChannel;
constexpr const char* kPredictionChannel = pbvs::kFeaturePredictionChannel;
constexpr const char* kFeaturesChannel = pbvs::kImageFeaturesChannel;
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


// The periodic line: rate, timing over the interval, counters since the start.
void Report(pbvs::TrackerBus* bus, const pbvs::FeatureTracker& tracker, double interval_s) {
  const pbvs::TrackerCounters& c = tracker.counters();
  const pbvs::TrackerBusCounters& b = bus->counters();
  pbvs::FrameTiming& timing = bus->timing();
  std::ostringstream line;
  line << std::fixed << std::setprecision(2) << kName << ": " << timing.count() << " frames in "
       << interval_s << " s, track mean " << timing.mean_ms() << " ms max " << timing.max_ms()
       << " ms; last frame " << bus->last_found() << "/" << tracker.labels().size()
       << " found; totals: frames " << c.frames << ", found " << c.features_found << ", lost "
       << c.lost << ", relabelled " << c.relabelled << ", detections " << c.detections
       << " (refused " << c.detection_refusals << ", conflicts " << c.label_conflicts
       << "), predictions used " << b.predictions_used << ", rejected images "
       << b.rejected_images << ", rejected predictions " << b.rejected_predictions
       << ", tracker errors " << b.tracker_errors << ", images never received "
       << b.missed_images;
  const std::string diagnostics = tracker.diagnostics();
  if (!diagnostics.empty()) line << "; " << diagnostics;
  std::cerr << line.str() << std::endl;
  timing.Clear();
}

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

  pbvs::BusGateOptions gate_options = pbvs::ForCamera(config.bus.gate, config.camera_width,
                                                      config.camera_height);
  pbvs::BusEndpoint endpoint = pbvs::BusEndpoint::FromEnvironment(
      {kName, static_cast<int>(getpid()), gate_options, config.bus.health_period_s, 0},
      pbvs::NowUtime());
  std::cerr << kName << ": " << endpoint.Describe() << "\n" << pbvs::BusConfigToYaml(config.bus);
  pbvs::RateLimitedLog log(&std::cerr, std::string(kName) + ": ", kReportIntervalUtime);
  pbvs::TrackerBus bus(tracker.get(), &endpoint, &log, config.prediction_max_age_s,
                       [] { return pbvs::NowUtime(); });
  pbvs::LiveBus<pbvs::TrackerBus> live(&lcm, &bus);
  lcm::Subscription* images = lcm.subscribe(kImageChannel, &pbvs::LiveBus<pbvs::TrackerBus>::OnMessage, &live);
  images->setQueueCapacity(kImageQueueCapacity);
  lcm.subscribe(kPredictionChannel, &pbvs::LiveBus<pbvs::TrackerBus>::OnMessage, &live);

  int64_t report_utime = pbvs::MonotonicUtime();
  while (!pbvs::ShutdownRequested()) {
    // A signal interrupts the wait; LCM then returns and the loop sees the request.
    if (lcm.handleTimeout(kReceiveTimeoutMs) < 0 && !pbvs::ShutdownRequested()) {
      throw std::runtime_error("LCM receive failed on " + lcm_name);
    }
    live.Publish(bus.OnTick(pbvs::NowUtime()));
    const int64_t now_utime = pbvs::MonotonicUtime();
    if (now_utime - report_utime >= kReportIntervalUtime) {
      Report(&bus, *tracker, static_cast<double>(now_utime - report_utime) * 1e-6);
      report_utime = now_utime;
    }
  }
  Report(&bus, *tracker, static_cast<double>(pbvs::MonotonicUtime() - report_utime) * 1e-6);
  std::cerr << kName << ": stopping" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess({kName, kUsage, {"mode"}, {}, "tracker.yaml"}, argc, argv, Run);
}
