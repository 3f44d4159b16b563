#pragma once
// The image output equation (2) seen as a function of the target model beta_O: which
// features can enter an update at a given pose, d(u, v)/d(beta_O) of each through that pose,
// and the model's uncertainty per point. Shared by the baselines that update the model
// directly from pixels (the augmented-state EKF and the dual EKF); the decoupled EKF never
// does.

#include <Eigen/Core>
#include <vector>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

// Model indices of the features that are flagged in `found`, have finite pixels and whose
// model point lies in front of the camera at X_CO: the selection PoseEkf::Update makes, so
// that a filter alongside the pose EKF uses the same features.
std::vector<int> UsableFeatures(const Eigen::Matrix2Xd& uv_px, const std::vector<bool>& found,
                                const Pose& X_CO, const Eigen::Matrix3Xd& points_O);

// dh/dbeta_O for the features in `indices` (in that order), h the stacked pixels [u_j v_j]
// of points_O seen from the camera at X_CO: 2m x (3p-6). Entry a of beta_O is coordinate
// free_rows[a] % 3 of point free_rows[a] / 3 (eq. 15), so the block of feature j is
// d(u, v)/d(p_C) R_CO restricted to point j's free coordinates and zero elsewhere. Throws
// std::domain_error if a listed point is behind the camera.
Eigen::MatrixXd ModelProjectionJacobian(const PinholeCamera& camera, const TargetLayout& layout,
                                        const Pose& X_CO, const Eigen::Matrix3Xd& points_O,
                                        const std::vector<int>& indices);

// Each point's 3 x 3 covariance in O from the covariance of beta_O ((3p-6) x (3p-6)), zero
// for the coordinates the frame fixes: what PoseEkf::Update's gate allows for a model's
// uncertainty.
std::vector<Matrix3> PointCovariancesOf(const TargetLayout& layout, const Eigen::MatrixXd& P_beta);

}  // namespace pbvs
