// pbvs_bench: Google Benchmark suite of the estimator's per-frame stages on the paper_dekf
// scenario (config/scenarios/paper_dekf.yaml): pose-EKF step, model-EKF update, midpoint of
// p points, rough estimation, and a whole decoupled-estimator frame.

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "estimation/decoupled_estimator.h"
#include "estimation/model_ekf.h"
#include "estimation/model_measurement.h"
#include "estimation/pose_ekf.h"
#include "estimation/rough_estimator.h"
#include "experiment/scenario.h"
#include "experiment/scenario_lookup.h"
#include "experiment/view_simulator.h"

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

}  // namespace
}  // namespace pbvs

BENCHMARK_MAIN();
