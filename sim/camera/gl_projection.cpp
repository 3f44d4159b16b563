#include "sim/camera/gl_projection.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {

Eigen::Matrix4d PinholeProjectionMatrix(const CameraIntrinsics& intrinsics, double near_clip,
                                        double far_clip) {
  intrinsics.Validate();
  if (!(near_clip > 0.0) || !(far_clip > near_clip) || !std::isfinite(far_clip)) {
    std::ostringstream received;
    received << "near " << near_clip << ", far " << far_clip;
    throw std::invalid_argument("PinholeProjectionMatrix: expected 0 < near_clip < far_clip "
                                "(m), received " + received.str());
  }
  const double w = intrinsics.width;
  const double h = intrinsics.height;
  // Clip coordinates (x_c, y_c, z_c, w_c) with w_c = Z, so x_ndc = x_c / Z. Solving
  // x_w = s (u + d) = s w (x_ndc + 1) / 2, d = 0.5 - kPixelCentre, for x_ndc gives
  // x_ndc = 2 (u + d) / w - 1 with u = u0 + px X/Z; likewise for y with v.
  const double d = 0.5 - kPixelCentre;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * intrinsics.px / w;
  P(0, 2) = 2.0 * (intrinsics.u0 + d) / w - 1.0;
  P(1, 1) = 2.0 * intrinsics.py / h;
  P(1, 2) = 2.0 * (intrinsics.v0 + d) / h - 1.0;
  P(2, 2) = (far_clip + near_clip) / (far_clip - near_clip);
  P(2, 3) = -2.0 * far_clip * near_clip / (far_clip - near_clip);
  P(3, 2) = 1.0;
  return P;
}

Eigen::Vector2d WindowFromCamera(const Eigen::Matrix4d& projection,
                                 const CameraIntrinsics& intrinsics, int supersampling,
                                 const Vector3& p_C) {
  const Eigen::Vector4d clip = projection * p_C.homogeneous();
  const double x_ndc = clip.x() / clip.w();
  const double y_ndc = clip.y() / clip.w();
  return Eigen::Vector2d(0.5 * (x_ndc + 1.0) * supersampling * intrinsics.width,
                         0.5 * (y_ndc + 1.0) * supersampling * intrinsics.height);
}

}  // namespace pbvs
