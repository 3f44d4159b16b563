#include "bench/bench_fixtures.h"

#include <random>

#include "experiment/scenario_lookup.h"
#include "runtime/process.h"

namespace pbvs::bench {
namespace {

PaperDekfRun MakePaperDekf() {
  PaperDekfRun run;
  run.scenario = LoadScenario(FindScenarioFile("paper_dekf"));
  run.simulator = std::make_unique<ViewSimulator>(run.scenario);
  const std::vector<JointVector> trajectory = run.simulator->PlanEllipse();
  std::mt19937_64 rng(1);
  const int64_t period_us = static_cast<int64_t>(1e6 / run.scenario.camera_rate);
  for (size_t i = 0; i < trajectory.size(); ++i) {
    run.frames.push_back(
        run.simulator->Simulate(static_cast<int64_t>(i + 1) * period_us, trajectory[i], &rng));
  }
  return run;
}

}  // namespace

const PaperDekfRun& PaperDekf() {
  static const PaperDekfRun run = MakePaperDekf();
  return run;
}

CameraSimConfig BenchCameraSimConfig(MarkerMode mode, int supersampling) {
  CameraSimConfig config = LoadCameraSimConfig(DefaultConfigPath("camera_sim.yaml"));
  config.scene.mode = mode;
  config.renderer.supersampling = supersampling;
  return config;
}

std::vector<CameraFrame> RenderPaperDekfFrames(MarkerMode mode, int supersampling, int count) {
  CameraSim camera(BenchCameraSimConfig(mode, supersampling));
  const PaperDekfRun& run = PaperDekf();
  std::vector<CameraFrame> frames;
  for (int i = 0; i < count; ++i) {
    frames.push_back(camera.Capture(run.frames[i].q_true, run.frames[i].view.utime, i));
  }
  return frames;
}

}  // namespace pbvs::bench
