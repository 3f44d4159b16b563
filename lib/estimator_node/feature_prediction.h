#pragma once
// FEATURE_PREDICTION: where each model point should appear in the next image, and how far
// from there the tracker should look. The pose EKF is propagated ahead by dt (the constant-
// velocity model of section IV, x = A2 x, P = A2 P A2^T + Q), the model points are projected
// through the output equation (eq. 2, pinhole in pixels as in pinhole_camera.h), and the
// predicted innovation covariance of feature j is
//   S_j = H_j P H_j^T + J_j Sigma_j J_j^T + R,
// with H_j the pose EKF's output Jacobian rows, J_j = d(u, v)/d(p_O) and Sigma_j the model
// EKF's covariance of point j (ModelEkf::point_covariances, optional), R = pixel_std^2 I.
// The search window's half size on each axis is k sqrt(S_j(axis, axis)) plus the feature's
// projected radius plus a margin, clamped to [min, max].
//
// With the pose EKF's ego_motion option its rates hold only the residual motion (the
// encoders explain the rest, pose_process_model.h), so propagating them alone predicts
// almost no motion. PredictFeaturesWithEgoMotion propagates instead with the ego-motion
// transition and the end-effector motion over the horizon (end_effector_motion.h):
// x = f(x, X_{E_pred E_now}) + dt Wdot, P = F P F^T + Q.

#include <vector>

#include <Eigen/Core>

#include "estimation/core/pose_ekf.h"
#include "lcm_bridge/bus_types.h"

namespace pbvs {

struct FeaturePredictionOptions {
  double sigma_multiplier = 3.0;   // k: the window covers k std of the predicted innovation
  double margin_px = 2.0;          // px, added to every window
  double min_half_size_px = 6.0;   // px
  double max_half_size_px = 60.0;  // px
  // Add the model EKF's point covariance to S_j (wide windows while the model is rough).
  bool include_model_covariance = true;
  void Validate() const;
};

struct FeaturePrediction {
  std::vector<ImageFeature> features;  // one per model point, model order
  int num_in_view = 0;                 // features predicted in front of the camera, in the image
  bool finite = true;                  // false: some value was NaN or infinite (do not publish)
};

// The prediction dt seconds (>= 0) after the pose EKF's current state. `labels`,
// `feature_radii` (m, the physical radius of each feature, 0 if unknown) and, unless empty,
// `point_covariances` hold one entry per column of points_O. A point that the predicted pose
// puts behind the camera gets found = false and zero position, window and std; one outside
// the image gets found = false and its (finite) prediction. Throws std::invalid_argument on
// mismatched sizes and std::logic_error if the pose EKF is not initialised.
FeaturePrediction PredictFeatures(const PoseEkf& pose_ekf, double dt,
                                  const Eigen::Matrix3Xd& points_O,
                                  const std::vector<Matrix3>& point_covariances,
                                  const std::vector<int>& labels,
                                  const std::vector<double>& feature_radii,
                                  const FeaturePredictionOptions& options);

// As PredictFeatures, propagated by the ego-motion transition with X_EpredEnow, the
// end-effector's motion over dt (X_{E_pred E_now}). Also throws std::domain_error at the
// transition's gimbal lock (theta = +-pi/2).
FeaturePrediction PredictFeaturesWithEgoMotion(
    const PoseEkf& pose_ekf, double dt, const Pose& X_EpredEnow, const Eigen::Matrix3Xd& points_O,
    const std::vector<Matrix3>& point_covariances, const std::vector<int>& labels,
    const std::vector<double>& feature_radii, const FeaturePredictionOptions& options);

}  // namespace pbvs
