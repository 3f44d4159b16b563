#pragma once
// Synthetic measurements for the offline runner: the true model points projected through
// the true camera pose plus Gaussian pixel noise, and the encoders quantised. No rendering.

#include <random>
#include <vector>

#include "estimation/core/model_measurement.h"
#include "experiment/scenario.h"
#include "robot/serial_arm.h"

namespace pbvs {

struct SimulatedFrame {
  View view;                 // what the estimator sees (noisy pixels, encoder X_BE)
  JointVector q_true;
  Pose X_BE_true;
  Pose X_EO_true;
  Eigen::Matrix2Xd uv_true;  // exact pixel positions
};

class ViewSimulator {
 public:
  explicit ViewSimulator(const Scenario& scenario);

  // Joint angles that put the camera at `view`, starting the IK at `seed`. Throws
  // std::runtime_error naming the view if the arm cannot reach it.
  JointVector SolveView(const CameraView& view, const JointVector& seed) const;
  // Joint angles at each camera frame of the scenario's ellipse motion (frame i at
  // t = i / camera_rate).
  std::vector<JointVector> PlanEllipse() const;

  // q_encoder: the encoder reading the estimator is given (e.g. ROBOT_STATUS samples
  // interpolated to the exposure); null: q_true quantised to the scenario's encoder step.
  SimulatedFrame Simulate(int64_t utime, const JointVector& q_true, std::mt19937_64* rng,
                          const JointVector* q_encoder = nullptr) const;

  const SerialArm& arm() const { return arm_; }
  const PinholeCamera& camera() const { return camera_; }
  const TargetLayout& layout() const { return layout_; }
  const Eigen::Matrix3Xd& true_points_O() const { return scenario_.target.points_O; }

 private:
  const Scenario scenario_;  // a copy: a simulator may outlive the scenario it was made from
  SerialArm arm_;
  PinholeCamera camera_;
  TargetLayout layout_;
};

}  // namespace pbvs
