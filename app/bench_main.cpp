// pbvs_bench: Google Benchmark suite of the estimator's per-frame stages on the paper_dekf
// scenario (config/scenarios/paper_dekf.yaml): pose-EKF step, model-EKF update, midpoint of
// p points, rough estimation, and a whole decoupled-estimator frame; and, offline, batch
// bundle adjustment of a whole run.

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "analysis/bundle_adjustment.h"
#include "estimation/decoupled_estimator.h"
#include "estimation/model_ekf.h"
#include "estimation/model_measurement.h"
#include "estimation/pose_ekf.h"
#include "estimation/rough_estimator.h"
#include "experiment/scenario.h"
#include "experiment/scenario_lookup.h"
#include "experiment/view_simulator.h"
#include "runtime/process.h"
#include "camera/camera_sim.h"
#include "camera/camera_sim_config.h"
#include "tracking/tracker_config.h"

namespace pbvs {
namespace {

// The scenario, its trajectory and one trial's simulated frames, built once.
struct Fixture {
  Scenario scenario;
  std::unique_ptr<ViewSimulator> simulator;
  std::vector<SimulatedFrame> frames;

  static const Fixture& Get() {
    static const Fixture fixture;
    return fixture;
  }

 private:
  Fixture() : scenario(LoadScenario(FindScenarioFile("paper_dekf"))) {
    simulator = std::make_unique<ViewSimulator>(scenario);
    const std::vector<JointVector> trajectory = simulator->PlanEllipse();
    std::mt19937_64 rng(1);
    const int64_t period_us = static_cast<int64_t>(1e6 / scenario.camera_rate);
    for (size_t i = 0; i < trajectory.size(); ++i) {
      frames.push_back(simulator->Simulate(static_cast<int64_t>(i + 1) * period_us,
                                           trajectory[i], &rng));
    }
  }
};

void BM_PoseEkfStep(benchmark::State& state) {
  const Fixture& f = Fixture::Get();
  PoseEkf ekf(f.simulator->camera(), f.scenario.camera.X_EC, f.scenario.estimator.pose_ekf);
  ekf.Initialize(PoseVectorFromPose(f.frames[0].X_EO_true));
  size_t i = 1;
  for (auto _ : state) {
    const SimulatedFrame& frame = f.frames[i];
    ekf.Predict(1.0 / f.scenario.camera_rate);
    benchmark::DoNotOptimize(
        ekf.Update(frame.view.uv_px, frame.view.found, f.simulator->true_points_O()));
    if (++i == f.frames.size()) i = 1;
  }
}
BENCHMARK(BM_PoseEkfStep);

void BM_MidpointOfPoints(benchmark::State& state) {
  const Fixture& f = Fixture::Get();
  const int n = f.scenario.estimator.model_update_interval;
  ModelMeasurement measurement;
  std::string why;
  for (auto _ : state) {
    benchmark::DoNotOptimize(BuildModelMeasurement(
        f.simulator->camera(), f.simulator->layout(), f.scenario.camera.X_EC, f.frames[0].view,
        f.frames[n].view, 0.5, 0.0, &measurement, &why));
  }
  state.counters["points"] = f.simulator->layout().num_points();
}
BENCHMARK(BM_MidpointOfPoints);

void BM_ModelEkfUpdate(benchmark::State& state) {
  const Fixture& f = Fixture::Get();
  const TargetLayout& layout = f.simulator->layout();
  const int n = f.scenario.estimator.model_update_interval;
  ModelMeasurement measurement;
  std::string why;
  BuildModelMeasurement(f.simulator->camera(), layout, f.scenario.camera.X_EC, f.frames[0].view,
                        f.frames[n].view, 0.5, 0.0, &measurement, &why);
  ModelEkf ekf(layout, f.scenario.estimator.model_ekf);
  const Eigen::VectorXd beta = layout.ModelVectorFromPoints(f.simulator->true_points_O());
  const Eigen::MatrixXd P = 1e-4 * Eigen::MatrixXd::Identity(layout.num_free(), layout.num_free());
  for (auto _ : state) {
    ekf.Initialize(beta, P);
    benchmark::DoNotOptimize(ekf.Update(measurement));
  }
}
BENCHMARK(BM_ModelEkfUpdate);

void BM_RoughEstimation(benchmark::State& state) {
  const Fixture& f = Fixture::Get();
  const SimulatedFrame& frame = f.frames[0];
  const double depth = TablePlaneDepth(frame.view.X_BE * f.scenario.camera.X_EC,
                                       f.scenario.estimator.target_plane_height);
  for (auto _ : state) {
    benchmark::DoNotOptimize(EstimateRough(f.simulator->camera(), f.simulator->layout(),
                                           frame.view.uv_px, f.scenario.camera.X_EC, depth,
                                           f.scenario.estimator.rough));
  }
}
BENCHMARK(BM_RoughEstimation);

// A whole estimator frame, averaged over a run: pose EKF every frame, model EKF every N.
void BM_EstimatorFrame(benchmark::State& state) {
  const Fixture& f = Fixture::Get();
  auto make = [&f] {
    return DecoupledEstimator(f.simulator->camera(), f.simulator->layout(),
                              f.scenario.camera.X_EC, f.scenario.estimator);
  };
  DecoupledEstimator estimator = make();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimator.ProcessFrame(f.frames[i].view));
    if (++i == f.frames.size()) {
      state.PauseTiming();
      estimator = make();
      i = 0;
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_EstimatorFrame);

// Offline, so no per-frame budget: bundle adjustment of the whole 60 s run (1800 views x
// 5 points) from the true model and pose perturbed by a few mm, 1-2 cm and 2 degrees.
void BM_BundleAdjustment(benchmark::State& state) {
  const Fixture& f = Fixture::Get();
  std::vector<View> views;
  for (const SimulatedFrame& frame : f.frames) views.push_back(frame.view);
  const TargetLayout& layout = f.simulator->layout();
  Eigen::VectorXd beta = layout.ModelVectorFromPoints(f.simulator->true_points_O());
  for (int i = 0; i < beta.size(); ++i) beta[i] += (i % 2 == 0 ? 0.003 : -0.003);
  const Eigen::Matrix3Xd start_points_O = layout.PointsFromModelVector(beta);
  const Pose start_X_BO =
      f.scenario.X_BO *
      MakePose(Eigen::AngleAxisd(2.0 * M_PI / 180.0, Vector3(1.0, 1.0, 0.0).normalized())
                   .toRotationMatrix(),
               Vector3(0.015, -0.01, 0.01));
  BundleAdjustmentResult result;
  for (auto _ : state) {
    result = AdjustBundle(f.simulator->camera(), layout, f.scenario.camera.X_EC, views,
                          start_points_O, start_X_BO, f.scenario.pixel_noise_std);
    benchmark::DoNotOptimize(result);
  }
  state.counters["views"] = result.num_views;
  state.counters["iterations"] = result.iterations;
  state.counters["rms_px"] = result.rms_px;
  state.SetLabel("offline");
}
BENCHMARK(BM_BundleAdjustment)->Unit(benchmark::kMillisecond);

// The simulated camera (config/camera_sim.yaml) rendering the paper_dekf motion.
struct CameraFixture {
  CameraSimConfig config;
  std::vector<CameraFrame> frames;  // rendered once, for the tracker benchmarks

  CameraFixture(MarkerMode mode, int supersampling, int num_frames) {
    config = LoadCameraSimConfig(DefaultConfigPath("camera_sim.yaml"));
    config.scene.mode = mode;
    config.renderer.supersampling = supersampling;
    if (num_frames > 0) {
      CameraSim camera(config);
      const Fixture& f = Fixture::Get();
      for (int i = 0; i < num_frames; ++i) {
        frames.push_back(camera.Capture(f.frames[i].q_true, f.frames[i].view.utime, i));
      }
    }
  }
};

// One 640x480 frame: render (supersampled, box-filtered) plus noise and 8-bit quantisation.
void BM_CameraSimFrame(benchmark::State& state) {
  const CameraFixture fixture(MarkerMode::kDots, static_cast<int>(state.range(0)), 0);
  CameraSim camera(fixture.config);
  const Fixture& f = Fixture::Get();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(camera.Capture(f.frames[i].q_true, f.frames[i].view.utime, 0));
    if (++i == f.frames.size()) i = 0;
  }
  state.SetLabel("supersampling " + std::to_string(state.range(0)));
}
BENCHMARK(BM_CameraSimFrame)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

std::unique_ptr<FeatureTracker> MakeTracker(TrackerMode mode) {
  TrackerConfig config = LoadTrackerConfig(DefaultConfigPath("tracker.yaml"));
  config.mode = mode;
  return MakeFeatureTracker(config);
}

// Dot tracking per frame with prediction windows centred on the true positions.
void BM_DotTrackingWithPrediction(benchmark::State& state) {
  static const CameraFixture fixture(MarkerMode::kDots, 3, 240);
  std::unique_ptr<FeatureTracker> tracker = MakeTracker(TrackerMode::kDots);
  std::vector<FeatureFrame> predictions;
  for (const CameraFrame& frame : fixture.frames) {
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
  tracker->Track(fixture.frames[0].image, nullptr);
  size_t i = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker->Track(fixture.frames[i].image, &predictions[i]));
    if (++i == fixture.frames.size()) i = 1;
  }
}
BENCHMARK(BM_DotTrackingWithPrediction)->Unit(benchmark::kMicrosecond);

// AprilTag detection of the 5 tags in a whole 640x480 frame.
void BM_AprilTagDetection(benchmark::State& state) {
  static const CameraFixture fixture(MarkerMode::kAprilTag, 3, 60);
  std::unique_ptr<FeatureTracker> tracker = MakeTracker(TrackerMode::kAprilTag);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker->Track(fixture.frames[i].image, nullptr));
    if (++i == fixture.frames.size()) i = 0;
  }
}
BENCHMARK(BM_AprilTagDetection)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pbvs

BENCHMARK_MAIN();
