#pragma once
// Pinhole camera. The paper's eq. (1) images on a plane behind the focal point with metric
// pixel spacings (f, Px, Py); we use the ordinary pinhole in pixels instead (docs/DESIGN.md):
//   u = u0 + px * X/Z,  v = v0 + py * Y/Z,  with px = f/Px, py = f/Py,
// in the camera frame C (x right, y down, z along the optical axis).

#include <Eigen/Core>

#include "geometry/pose.h"

namespace pbvs {

struct CameraIntrinsics {
  double px = 800.0;  // focal length / pixel width, pixels
  double py = 800.0;  // focal length / pixel height, pixels
  double u0 = 320.0;  // principal point, pixels
  double v0 = 240.0;
  int width = 640;  // pixels
  int height = 480;
  // Throws std::invalid_argument naming the offending field.
  void Validate() const;
};

class PinholeCamera {
 public:
  // Points closer than this along the optical axis cannot be projected (m).
  static constexpr double kMinDepth = 1e-6;

  explicit PinholeCamera(const CameraIntrinsics& intrinsics);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  // Pixel position of p_C. Throws std::domain_error if the point is not in front of the
  // camera (Z < kMinDepth).
  Vector2 Project(const Vector3& p_C) const;
  // d(u, v)/d(p_C), 2x3. Same precondition as Project.
  Eigen::Matrix<double, 2, 3> ProjectJacobian(const Vector3& p_C) const;

  // Direction in C of the ray through pixel uv, scaled to unit depth (z = 1): the paper's
  // D_C of eq. (1), with the ray origin O_C at the focal point.
  Vector3 Ray(const Vector2& uv) const;
  // d(Ray)/d(uv), 3x2 (constant).
  Eigen::Matrix<double, 3, 2> RayJacobian() const;

  bool IsInImage(const Vector2& uv, double margin_px = 0.0) const;

 private:
  CameraIntrinsics intrinsics_;
};

}  // namespace pbvs
