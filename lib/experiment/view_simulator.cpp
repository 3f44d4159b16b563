#include "experiment/view_simulator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>


namespace pbvs {

ViewSimulator::ViewSimulator(const Scenario& scenario)
    : scenario_(scenario),
      arm_(scenario.robot.arm),
      camera_(scenario.camera.intrinsics),
      layout_(scenario.target.layout()) {}

JointVector ViewSimulator::SolveView(const CameraView& view, const JointVector& seed) const {
  try {
    return SolveCameraView(arm_, scenario_.camera.X_EC, view, seed);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(scenario_.file + ": " + e.what());
  }
}

std::vector<JointVector> ViewSimulator::PlanEllipse() const {
  const int num_frames =
      static_cast<int>(std::floor(scenario_.duration * scenario_.camera_rate)) + 1;
  std::vector<JointVector> trajectory;
  trajectory.reserve(num_frames);
  JointVector seed = scenario_.robot.home_position;
  for (int i = 0; i < num_frames; ++i) {
    seed = SolveView(scenario_.motion.ViewAt(i / scenario_.camera_rate), seed);
    trajectory.push_back(seed);
  }
  return trajectory;
}

SimulatedFrame ViewSimulator::Simulate(int64_t utime, const JointVector& q_true,
                                       std::mt19937_64* rng, const JointVector* q_encoder) const {
  SimulatedFrame frame;
  frame.q_true = q_true;
  frame.X_BE_true = arm_.ForwardKinematics(q_true);
  frame.X_EO_true = frame.X_BE_true.inverse() * scenario_.X_BO;
  JointVector q_measured = q_true;
  if (q_encoder != nullptr) {
    q_measured = *q_encoder;
  } else if (scenario_.encoder_resolution > 0.0) {
    for (int i = 0; i < q_measured.size(); ++i) {
      q_measured[i] = std::round(q_true[i] / scenario_.encoder_resolution) *
                      scenario_.encoder_resolution;
    }
  }
  const int p = layout_.num_points();
  const Pose X_CO = scenario_.camera.X_EC.inverse() * frame.X_EO_true;
  std::normal_distribution<double> noise(0.0, 1.0);
  frame.uv_true.resize(2, p);
  frame.view.utime = utime;
  frame.view.uv_px.resize(2, p);
  frame.view.found.assign(p, false);
  frame.view.X_BE = arm_.ForwardKinematics(q_measured);
  for (int j = 0; j < p; ++j) {
    const Vector3 p_C = X_CO * true_points_O().col(j);
    if (p_C.z() < PinholeCamera::kMinDepth) {
      frame.uv_true.col(j).setConstant(std::nan(""));
      frame.view.uv_px.col(j).setZero();
      continue;
    }
    frame.uv_true.col(j) = camera_.Project(p_C);
    frame.view.uv_px.col(j) =
        frame.uv_true.col(j) + scenario_.pixel_noise_std * Vector2(noise(*rng), noise(*rng));
    frame.view.found[j] = camera_.IsInImage(frame.view.uv_px.col(j));
  }
  return frame;
}

}  // namespace pbvs
