#pragma once
// Inputs shared by the pbvs_bench stages, built once: one trial of the paper_dekf scenario
// (config/scenarios/paper_dekf.yaml: the ellipse motion at 30 Hz, noisy pixels, quantised
// encoders) and camera-sim frames rendered along it.

#include <memory>
#include <vector>

#include "sim/camera/camera_sim.h"
#include "sim/camera/camera_sim_config.h"
#include "experiment/scenario.h"
#include "experiment/view_simulator.h"

namespace pbvs::bench {

struct PaperDekfRun {
  Scenario scenario;
  std::unique_ptr<ViewSimulator> simulator;
  std::vector<SimulatedFrame> frames;  // one per camera frame of the scenario's duration
};
const PaperDekfRun& PaperDekf();

// config/camera_sim.yaml with the given markers and supersampling.
CameraSimConfig BenchCameraSimConfig(MarkerMode mode, int supersampling);

// The first `count` frames of PaperDekf() rendered by the camera sim.
std::vector<CameraFrame> RenderPaperDekfFrames(MarkerMode mode, int supersampling, int count);

}  // namespace pbvs::bench
