#pragma once
// The model EKF's measurement (paper section IV, eq. 14-15): the target points triangulated
// (eq. 3-6) from the view pair (k-N, k) in the current end-effector frame E_k, and the pose
// W_EO computed from those same points by eq. (8). Using that pose, never the pose EKF's,
// is what decouples the two filters.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

// One camera view: pixel positions (2 x p, layout order), which are present, and the
// end-effector pose in the base from the encoders at the exposure time.
struct View {
  int64_t utime = 0;
  Eigen::Matrix2Xd uv_px;
  std::vector<bool> found;
  Pose X_BE = Pose::Identity();
};

struct ModelMeasurement {
  std::vector<int> point_indices;   // model indices of the measured non-origin points
  Eigen::VectorXd p_E;              // P^Ek of eq. (15): stacked 3-vectors of those points
  Eigen::MatrixXd covariance;       // R_k: block diagonal, from pixel noise (midpoint.h)
  Eigen::Matrix3Xd points_E;        // every triangulated point in E_k (3 x p, layout order)
  std::vector<bool> triangulated;   // which columns of points_E hold a point
  std::vector<Matrix3> point_covariances;  // each triangulated point's covariance (m^2)
  Pose X_EO;                        // eq. (8) from the triangulated points
  Pose X_BE = Pose::Identity();     // E_k in the base: the current view's encoder pose
  double min_parallax = 0.0;        // rad, smallest ray angle over the measured points
  double max_gap = 0.0;             // m, largest ray miss distance
};

// Fails (returns false, with the reason in *why) when a frame feature is missing from a
// view, when the pair's parallax is below min_parallax (rad), or when triangulation is
// degenerate; never throws for geometry. Throws std::invalid_argument if a view does not
// hold p positions and p flags.
bool BuildModelMeasurement(const PinholeCamera& camera, const TargetLayout& layout,
                           const Pose& X_EC, const View& previous, const View& current,
                           double pixel_std, double min_parallax, ModelMeasurement* measurement,
                           std::string* why);

// Eq. (15): F(W_EO, beta_O) = R V1 + V2 for the measured points, and H = dF/dbeta_O.
Eigen::VectorXd ModelOutput(const TargetLayout& layout, const Pose& X_EO,
                            const Eigen::VectorXd& beta_O, const std::vector<int>& point_indices);
Eigen::MatrixXd ModelOutputJacobian(const TargetLayout& layout, const Pose& X_EO,
                                    const std::vector<int>& point_indices);

// The covariance of the residual P^Ek - F(W_EO, beta_O) when W_EO itself comes from the
// noisy triangulated points (eq. 8): the pixel noise of the origin, axis and plane features
// moves the frame and so every predicted point. The paper gives no R_k; ignoring this term
// makes the filter overconfident (normalised innovations ~5x their dof) and mis-weights the
// view pairs.
Eigen::MatrixXd ModelResidualCovariance(const TargetLayout& layout,
                                        const ModelMeasurement& measurement,
                                        const Eigen::VectorXd& beta_O);

}  // namespace pbvs
