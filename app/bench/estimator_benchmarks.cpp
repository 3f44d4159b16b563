// The estimator's stages on one paper_dekf trial: the pose-EKF step (every frame), the
// midpoint triangulation and the model-EKF update (every N frames), the rough estimation
// (at start and re-initialisation), and a whole frame of the decoupled estimator and of the
// baselines it is compared with (estimator_factory.h), at the same per-frame budget.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/bench_fixtures.h"
#include "config/estimator_config.h"
#include "estimation/decoupled_estimator.h"
#include "experiment/scenario_lookup.h"
#include "estimation/baselines/estimator_factory.h"
#include "estimation/core/model_ekf.h"
#include "estimation/core/model_measurement.h"
#include "estimation/core/pose_ekf.h"
#include "estimation/init/rough_estimator.h"

namespace pbvs::bench {
namespace {

void BM_PoseEkfStep(benchmark::State& state) {
  const PaperDekfRun& f = PaperDekf();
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
  const PaperDekfRun& f = PaperDekf();
  const int n = f.scenario.estimator.model_update_interval;
  ModelMeasurement measurement;
  ModelSkip skip;
  for (auto _ : state) {
    benchmark::DoNotOptimize(BuildModelMeasurement(f.simulator->camera(), f.simulator->layout(),
                                                   f.scenario.camera.X_EC, f.frames[0].view,
                                                   f.frames[n].view, {0.5, 0.0}, &measurement,
                                                   &skip));
  }
  state.counters["points"] = f.simulator->layout().num_points();
}
BENCHMARK(BM_MidpointOfPoints);

void BM_ModelEkfUpdate(benchmark::State& state) {
  const PaperDekfRun& f = PaperDekf();
  const TargetLayout& layout = f.simulator->layout();
  const int n = f.scenario.estimator.model_update_interval;
  ModelMeasurement measurement;
  ModelSkip skip;
  BuildModelMeasurement(f.simulator->camera(), layout, f.scenario.camera.X_EC, f.frames[0].view,
                        f.frames[n].view, {0.5, 0.0}, &measurement, &skip);
  ModelEkf ekf(layout, f.scenario.estimator.model_ekf);
  const Eigen::VectorXd beta = layout.ModelVectorFromPoints(f.simulator->true_points_O());
  const Eigen::MatrixXd P = 1e-4 * Eigen::MatrixXd::Identity(layout.num_free(), layout.num_free());
  for (auto _ : state) {
    // The shipped config estimates the target pose, which starts from X_BO.
    ekf.Initialize(beta, P, f.scenario.X_BO);
    benchmark::DoNotOptimize(ekf.Update(measurement));
  }
}
BENCHMARK(BM_ModelEkfUpdate);

void BM_RoughEstimation(benchmark::State& state) {
  const PaperDekfRun& f = PaperDekf();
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

// A whole estimator frame, averaged over a run: pose EKF every frame, model EKF every N
// (the paper-pair config of the section V.B scenario, config/estimator_paper_pairs.yaml).
void BM_EstimatorFrame(benchmark::State& state) {
  const PaperDekfRun& f = PaperDekf();
  auto make = [&f] {
    return DecoupledEstimator(f.simulator->camera(), f.simulator->layout(), f.scenario.camera.X_EC,
                              f.scenario.estimator);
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

// The shipped decoupled EKF (config/estimator.yaml: every view in one pair, re-linearised)
// on the same run: each iteration is the whole 60 s run, timed frame by frame, so that the
// mean and the p99 of a frame are reported (counters mean_us, p99_us, max_us).
void BM_EstimatorFrameShipped(benchmark::State& state) {
  const PaperDekfRun& f = PaperDekf();
  const std::filesystem::path config =
      std::filesystem::path(FindScenarioFile("paper_dekf")).parent_path().parent_path() /
      "estimator.yaml";
  const EstimatorOptions options = LoadEstimatorOptions(config.string());
  std::vector<double> frame_us;
  for (auto _ : state) {
    DecoupledEstimator estimator(f.simulator->camera(), f.simulator->layout(),
                                 f.scenario.camera.X_EC, options);
    for (const auto& frame : f.frames) {
      const auto start = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(estimator.ProcessFrame(frame.view));
      frame_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
              .count());
    }
  }
  std::sort(frame_us.begin(), frame_us.end());
  double sum = 0.0;
  for (double us : frame_us) sum += us;
  state.counters["mean_us"] = sum / static_cast<double>(frame_us.size());
  state.counters["p99_us"] = frame_us[static_cast<size_t>(0.99 * (frame_us.size() - 1))];
  state.counters["max_us"] = frame_us.back();
}
BENCHMARK(BM_EstimatorFrameShipped)->Unit(benchmark::kMillisecond);

// One frame of a baseline, averaged over a run as BM_EstimatorFrame (the ideal-model filter
// is given the true model, the others start as the decoupled EKF does).
void BaselineFrame(benchmark::State& state, EstimatorMethod method) {
  const PaperDekfRun& f = PaperDekf();
  auto make = [&f, method] {
    return MakeEstimator(method, f.simulator->camera(), f.simulator->layout(),
                         f.scenario.camera.X_EC, f.scenario.estimator,
                         f.simulator->true_points_O());
  };
  std::unique_ptr<TargetEstimator> estimator = make();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimator->ProcessFrame(f.frames[i].view));
    if (++i == f.frames.size()) {
      state.PauseTiming();
      estimator = make();
      i = 0;
      state.ResumeTiming();
    }
  }
  state.SetLabel(ToString(method));
}
void BM_AugmentedFrame(benchmark::State& state) {
  BaselineFrame(state, EstimatorMethod::kAugmented);
}
BENCHMARK(BM_AugmentedFrame);
void BM_DualEkfFrame(benchmark::State& state) { BaselineFrame(state, EstimatorMethod::kDual); }
BENCHMARK(BM_DualEkfFrame);
void BM_IdealModelFrame(benchmark::State& state) {
  BaselineFrame(state, EstimatorMethod::kIdealModel);
}
BENCHMARK(BM_IdealModelFrame);

}  // namespace
}  // namespace pbvs::bench
