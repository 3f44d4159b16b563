#pragma once
// Output equation of the pose EKF: s = G(W_EO, beta_C, beta_O) (eq. 2), the pinhole
// projections of the model points seen from the camera at X_EC, and its Jacobian
// H = dG/dx (section IV).

#include <vector>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "estimation/core/pose_state.h"

namespace pbvs {

class PoseMeasurementModel {
 public:
  PoseMeasurementModel(const PinholeCamera& camera, const Pose& X_EC);

  // Predicted pixel positions of points_O (3 x p) for the pose in x: 2 x p. Throws
  // std::domain_error if a point is behind the camera.
  Eigen::Matrix2Xd Predict(const PoseState& x, const Eigen::Matrix3Xd& points_O) const;

  // Stacked predictions [u_j v_j] and the 2m x 12 Jacobian for the features listed in
  // `indices` (model indices), in that order.
  void PredictWithJacobian(const PoseState& x, const Eigen::Matrix3Xd& points_O,
                           const std::vector<int>& indices, Eigen::VectorXd* predicted,
                           Eigen::MatrixXd* H) const;

  const PinholeCamera& camera() const { return camera_; }
  const Pose& X_EC() const { return X_EC_; }
  const Pose& X_CE() const { return X_CE_; }

 private:
  PinholeCamera camera_;
  Pose X_EC_;
  Pose X_CE_;
};

}  // namespace pbvs
