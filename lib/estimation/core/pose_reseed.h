#pragma once
// The check behind the decoupled EKF's pose reseed (decoupled_estimator.h): how far the pose
// EKF's W_EO is from the model EKF's own target pose X_BO (estimate_target_pose) carried
// into the current end-effector frame, X_EO = X_EB X_BO, in the metric of both covariances.

#include <Eigen/Core>

#include "geometry/pose.h"

namespace pbvs {

struct PoseDisagreement {
  PoseVector W_model = PoseVector::Zero();  // W_EO of X_EB X_BO
  // Its covariance: the model's 6 x 6 X_BO perturbation covariance (delta = [omega; t] in O,
  // base_point_measurement.h) carried through d W_EO / d delta.
  Eigen::Matrix<double, 6, 6> Sigma_model = Eigen::Matrix<double, 6, 6>::Zero();
  // (W_model - W_pose)^T (P_pose + Sigma_model)^-1 (W_model - W_pose), angles wrapped.
  double mahalanobis_squared = 0.0;
};

// W_pose and P_pose: the pose EKF's pose vector and its 6 x 6 covariance. Sigma_delta: the
// model EKF's target_pose_covariance(). d W_EO / d delta is taken numerically.
PoseDisagreement ComparePoseWithTargetPose(const PoseVector& W_pose,
                                           const Eigen::Matrix<double, 6, 6>& P_pose,
                                           const Pose& X_EB, const Pose& X_BO,
                                           const Eigen::Matrix<double, 6, 6>& Sigma_delta);

}  // namespace pbvs
