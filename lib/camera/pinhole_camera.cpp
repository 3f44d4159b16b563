#include "camera/pinhole_camera.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

void RequirePositiveFinite(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream msg;
    msg << "camera intrinsics: " << name << ": expected a finite number > 0, received " << value;
    throw std::invalid_argument(msg.str());
  }
}

void RequireDepth(const Vector3& p_C) {
  if (!p_C.allFinite() || p_C.z() < PinholeCamera::kMinDepth) {
    std::ostringstream msg;
    msg << "projection: expected a point in front of the camera (Z >= "
        << PinholeCamera::kMinDepth << " m), received p_C = [" << p_C.transpose() << "]";
    throw std::domain_error(msg.str());
  }
}

}  // namespace

void CameraIntrinsics::Validate() const {
  RequirePositiveFinite(px, "px");
  RequirePositiveFinite(py, "py");
  RequirePositiveFinite(width, "width");
  RequirePositiveFinite(height, "height");
  if (!std::isfinite(u0) || !std::isfinite(v0)) {
    std::ostringstream msg;
    msg << "camera intrinsics: u0, v0: expected finite numbers, received " << u0 << ", " << v0;
    throw std::invalid_argument(msg.str());
  }
}

PinholeCamera::PinholeCamera(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {
  intrinsics_.Validate();
}

Vector2 PinholeCamera::Project(const Vector3& p_C) const {
  RequireDepth(p_C);
  return Vector2(intrinsics_.u0 + intrinsics_.px * p_C.x() / p_C.z(),
                 intrinsics_.v0 + intrinsics_.py * p_C.y() / p_C.z());
}

Eigen::Matrix<double, 2, 3> PinholeCamera::ProjectJacobian(const Vector3& p_C) const {
  RequireDepth(p_C);
  const double inv_z = 1.0 / p_C.z();
  Eigen::Matrix<double, 2, 3> J;
  J << intrinsics_.px * inv_z, 0.0, -intrinsics_.px * p_C.x() * inv_z * inv_z,  //
      0.0, intrinsics_.py * inv_z, -intrinsics_.py * p_C.y() * inv_z * inv_z;
  return J;
}

Vector3 PinholeCamera::Ray(const Vector2& uv) const {
  return Vector3((uv.x() - intrinsics_.u0) / intrinsics_.px,
                 (uv.y() - intrinsics_.v0) / intrinsics_.py, 1.0);
}

Eigen::Matrix<double, 3, 2> PinholeCamera::RayJacobian() const {
  Eigen::Matrix<double, 3, 2> J = Eigen::Matrix<double, 3, 2>::Zero();
  J(0, 0) = 1.0 / intrinsics_.px;
  J(1, 1) = 1.0 / intrinsics_.py;
  return J;
}

bool PinholeCamera::IsInImage(const Vector2& uv, double margin_px) const {
  return uv.allFinite() && uv.x() >= margin_px && uv.y() >= margin_px &&
         uv.x() <= intrinsics_.width - 1 - margin_px &&
         uv.y() <= intrinsics_.height - 1 - margin_px;
}

}  // namespace pbvs
