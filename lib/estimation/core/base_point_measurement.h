#pragma once
// The model EKF's measurement when it also estimates the target pose X_BO
// (model_ekf.estimate_target_pose, docs/decoupled_ekf.md "Target pose in the state"): the
// points triangulated from a view pair (eq. 3-6) carried into the base B with the encoders'
// X_BE of the current view. No eq. (8) frame is computed from them, so the noise is only
// each point's own triangulation noise, and the origin feature is measured too.
//
// Output p_B,j = X_BO * p_O,j(beta_O), with X_BO perturbed on the right,
// X_BO (+) delta = (R_BO Exp(omega), p_BO + R_BO t), delta = [omega (rad, in O); t (m, in O)],
// the parameterisation of the Cramér-Rao bound (analysis/cramer_rao.h).

#include <vector>

#include <Eigen/Core>

#include "estimation/core/model_measurement.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

using TargetPoseDelta = Eigen::Matrix<double, 6, 1>;
enum TargetPoseDeltaIndex : int { kDeltaOmega = 0, kDeltaTranslation = 3 };

struct BasePointMeasurement {
  std::vector<int> point_indices;  // model indices of the triangulated points (origin too)
  Eigen::VectorXd p_B;             // stacked 3-vectors of those points in B
  Eigen::MatrixXd covariance;      // block diagonal: R_BE Sigma_j R_BE^T
};

// The triangulated points of `measurement` (in E_k) expressed in B with measurement.X_BE.
BasePointMeasurement BasePointMeasurementOf(const ModelMeasurement& measurement);

// X_BO (+) delta as above.
Pose PerturbTargetPose(const Pose& X_BO, const TargetPoseDelta& delta);

// The stacked p_B,j = X_BO * p_O,j(beta_O) of the given points.
Eigen::VectorXd BasePointOutput(const TargetLayout& layout, const Pose& X_BO,
                                const Eigen::VectorXd& beta_O,
                                const std::vector<int>& point_indices);

// d(BasePointOutput(X_BO (+) delta, beta_O)) / d[beta_O; delta] at delta = 0:
// 3m x (3p - 6 + 6), R_BO's columns on each free coordinate, R_BO [-[p_O,j]x | I] on delta.
Eigen::MatrixXd BasePointOutputJacobian(const TargetLayout& layout, const Pose& X_BO,
                                        const Eigen::VectorXd& beta_O,
                                        const std::vector<int>& point_indices);

}  // namespace pbvs
