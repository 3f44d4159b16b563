#pragma once
// Rough single-view estimation of the target model and of X_EO (paper section III, eq.
// 10-13 and the roll search). Its assumptions: (a1) all features lie in one plane, the table
// plane, and (a2) the camera looks at that plane roughly along its normal. Under them the
// plane sits at depth h along the optical axis, from the kinematics and the known table
// height (TablePlaneDepth).

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"
#include "target/target_layout.h"

namespace pbvs {

struct RoughEstimatorOptions {
  double roll_step_deg = 1.0;  // the paper's exhaustive search over [-180, 179] deg
  bool refine_roll = true;     // golden-section refinement within one step of the best
  void Validate() const;
};

struct RoughEstimate {
  Eigen::Matrix3Xd points_O;   // the planar model (all Z = 0)
  Pose X_EO;
  PoseVector W_EO;
  double depth = 0.0;          // h used (m)
  double reprojection_rms_px = 0.0;
};

// Depth of the plane z_B = plane_height_B along the optical axis of a camera at X_BC.
// Throws std::domain_error if the optical axis does not point towards the plane.
double TablePlaneDepth(const Pose& X_BC, double plane_height_B);

// uv_px: 2 x p in layout order, every feature present. Throws std::invalid_argument on
// sizes or non-finite input, std::domain_error on degenerate geometry (frame features
// coincident or collinear in the image, h <= 0).
RoughEstimate EstimateRough(const PinholeCamera& camera, const TargetLayout& layout,
                            const Eigen::Matrix2Xd& uv_px, const Pose& X_EC, double depth,
                            const RoughEstimatorOptions& options = {});

}  // namespace pbvs
