#pragma once
// Noise-free frames of the synthetic scene for the online estimator tests: the camera
// orbits the target at ~0.25 m at 30 Hz, looking at it, with a slow height wobble; and a
// start near the truth, as the experiments' perturbed-truth starts.

#include <cmath>
#include <cstdint>

#include "estimation/decoupled_estimator.h"
#include "estimation/init/estimator_start.h"
#include "estimation/core/model_measurement.h"
#include "estimation/target_estimator.h"
#include "geometry/pose.h"
#include "geometry/roll_pitch_yaw.h"
#include "target/target_layout.h"
#include "test_support/synthetic_scene.h"

namespace pbvs {
namespace test {

constexpr double kOrbitRate = 30.0;             // Hz
constexpr int64_t kOrbitFramePeriodUs = 33333;  // 1 / 30 s

inline Pose OrbitX_BCAt(const SyntheticScene& scene, int k) {
  const double t = k / kOrbitRate;
  return scene.OrbitX_BC(0.5 * t, 0.08, 0.24 + 0.02 * std::sin(0.7 * t));
}
inline View OrbitFrameAt(const SyntheticScene& scene, int k) {
  return scene.ViewFrom(OrbitX_BCAt(scene, k), (k + 1) * kOrbitFramePeriodUs);
}

// The truth of `view` with every model coordinate moved by up to `model_error` m (a fixed
// pattern), the position by (3, -2, 4) mm and the rotation by ~2 deg.
inline StartEstimate PerturbedStart(const SyntheticScene& scene, const TargetLayout& layout,
                                    const View& view, double model_error = 0.002,
                                    double model_std = 0.003) {
  Eigen::VectorXd beta = layout.ModelVectorFromPoints(scene.points_O());
  for (int i = 0; i < beta.size(); ++i) beta[i] += model_error * std::cos(1.0 + 2.3 * i);
  const Pose X_EO = scene.X_EO(view);
  const Pose X_EO_start = MakePose(X_EO.linear() * RotationFromRpy(Vector3(0.02, -0.015, 0.025)),
                                   X_EO.translation() + Vector3(0.003, -0.002, 0.004));
  return StartEstimate{layout.PointsFromModelVector(beta), X_EO_start, model_std,
                       InitializationMethod::kMidpoint};
}

// Options for exact pixels and encoders, assuming `pixel_std`; with ego motion the true
// rates are zero, and a process noise of 1e-8 keeps the rate states from absorbing the
// mismatch between the encoders' metric motion and a wrongly scaled model.
inline EstimatorOptions NoiseFreeEstimatorOptions(bool ego_motion, double pixel_std) {
  EstimatorOptions options;
  options.target_plane_height = 0.0;
  options.pose_ekf.pixel_std = pixel_std;
  options.pose_ekf.ego_motion = ego_motion;
  if (ego_motion) {
    options.pose_ekf.process_noise.linear_acceleration_psd = 1e-8;
    options.pose_ekf.process_noise.angular_acceleration_psd = 1e-8;
  }
  return options;
}

// The largest coordinate error of the estimator's model (m).
inline double ModelError(const TargetEstimator& estimator, const SyntheticScene& scene) {
  return (estimator.points_O() - scene.points_O()).cwiseAbs().maxCoeff();
}

}  // namespace test
}  // namespace pbvs
