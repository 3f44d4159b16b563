// The sensor side of a frame: the camera sim rendering one image, and the tracker finding
// the features in it (dots with the estimator's prediction windows, AprilTag detection).

#include <benchmark/benchmark.h>

#include "bench/bench_fixtures.h"
#include "runtime/process.h"
#include "tracking/tracker_config.h"

namespace pbvs::bench {
namespace {

// One 640x480 frame: render (supersampled, box-filtered) plus noise and 8-bit quantisation.
void BM_CameraSimFrame(benchmark::State& state) {
  CameraSim camera(BenchCameraSimConfig(MarkerMode::kDots, static_cast<int>(state.range(0))));
  const PaperDekfRun& f = PaperDekf();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(camera.Capture(f.frames[i].q_true, f.frames[i].view.utime, 0));
    if (++i == f.frames.size()) i = 0;
  }
}
BENCHMARK(BM_CameraSimFrame)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

std::unique_ptr<FeatureTracker> MakeTracker(TrackerMode mode) {
  TrackerConfig config = LoadTrackerConfig(DefaultConfigPath("tracker.yaml"));
  config.mode = mode;
  return MakeFeatureTracker(config);
}

// Dot tracking per frame with prediction windows centred on the true positions.
void BM_DotTrackingWithPrediction(benchmark::State& state) {
  static const std::vector<CameraFrame> frames = RenderPaperDekfFrames(MarkerMode::kDots, 3, 240);
  std::unique_ptr<FeatureTracker> tracker = MakeTracker(TrackerMode::kDots);
  std::vector<FeatureFrame> predictions;
  for (const CameraFrame& frame : frames) {
    FeatureFrame prediction;
    prediction.utime = frame.image.utime;
    for (size_t j = 0; j < frame.truth.labels.size(); ++j) {
      ImageFeature feature;
      feature.label = frame.truth.labels[j];
      feature.uv = frame.truth.uv.col(static_cast<int>(j));
      feature.found = true;
      feature.window_half_size = Vector2(20.0, 20.0);
      prediction.features.push_back(feature);
    }
    predictions.push_back(prediction);
  }
  tracker->Track(frames[0].image, nullptr);
  size_t i = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker->Track(frames[i].image, &predictions[i]));
    if (++i == frames.size()) i = 1;
  }
}
BENCHMARK(BM_DotTrackingWithPrediction)->Unit(benchmark::kMicrosecond);

// AprilTag detection of the 5 tags in a whole 640x480 frame.
void BM_AprilTagDetection(benchmark::State& state) {
  static const std::vector<CameraFrame> frames =
      RenderPaperDekfFrames(MarkerMode::kAprilTag, 3, 60);
  std::unique_ptr<FeatureTracker> tracker = MakeTracker(TrackerMode::kAprilTag);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker->Track(frames[i].image, nullptr));
    if (++i == frames.size()) i = 0;
  }
}
BENCHMARK(BM_AprilTagDetection)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pbvs::bench
