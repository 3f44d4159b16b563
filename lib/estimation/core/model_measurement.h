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
#include "estimation/core/view.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

// Why a view pair gave no measurement (counted per kind and carried on TARGET_MODEL).
enum class ModelSkipKind {
  kNone = 0,
  kFeatureMissing,  // a feature it needs is not in both views
  kLowParallax,     // the rays of some point meet at less than min_parallax
  kDegenerate,      // triangulation or the frame of eq. (8) is degenerate
};
const char* ToString(ModelSkipKind kind);  // "none", "feature missing", ...

struct ModelSkip {
  ModelSkipKind kind = ModelSkipKind::kNone;
  std::string reason;  // in words, naming the feature or the angle
};

struct ModelPairOptions {
  double pixel_std = 0.5;     // px, the noise triangulation covariances are propagated from
  double min_parallax = 0.0;  // rad, the smallest ray angle accepted over the measured points
  // Eq. (8) builds the frame from the origin, axis and plane features, so the paper's pair
  // needs all three in both views. The measurement in B (estimate_target_pose,
  // base_point_measurement.h) needs no frame: false lets a pair measure whatever points
  // both views hold (at least one).
  bool require_frame_features = true;
};

struct ModelMeasurement {
  std::vector<int> point_indices;   // model indices of the measured non-origin points
  Eigen::VectorXd p_E;              // P^Ek of eq. (15): stacked 3-vectors of those points
  Eigen::MatrixXd covariance;       // R_k: block diagonal, from pixel noise (midpoint.h)
  Eigen::Matrix3Xd points_E;        // every triangulated point in E_k (3 x p, layout order)
  std::vector<bool> triangulated;   // which columns of points_E hold a point
  std::vector<Matrix3> point_covariances;  // each triangulated point's covariance (m^2)
  bool has_frame = false;           // the frame features were triangulated: X_EO holds
  Pose X_EO;                        // eq. (8) from the triangulated points
  Pose X_BE = Pose::Identity();     // E_k in the base: the current view's encoder pose
  // The two cameras in the base (X_BE * X_EC of each view): what R_k is a function of, with
  // the point, so that it can be evaluated elsewhere than at the noisy midpoint.
  Pose X_BC_previous = Pose::Identity();
  Pose X_BC_current = Pose::Identity();
  double min_parallax = 0.0;        // rad, smallest ray angle over the measured points
  double max_gap = 0.0;             // m, largest ray miss distance
};

// Fails (returns false, with the kind and reason in *skip) when a feature it needs is
// missing from a view (a frame feature, with options.require_frame_features; else every
// feature), when the pair's parallax is below options.min_parallax, or when triangulation
// (or the frame) is degenerate; never throws for geometry. Throws std::invalid_argument if
// a view does not hold p positions and p flags.
bool BuildModelMeasurement(const PinholeCamera& camera, const TargetLayout& layout,
                           const Pose& X_EC, const View& previous, const View& current,
                           const ModelPairOptions& options, ModelMeasurement* measurement,
                           ModelSkip* skip);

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
