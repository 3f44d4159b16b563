#pragma once
// Camera poses for synthetic scenes: a camera at `eye` looking at `target`, in the project's
// camera convention (x right, y down, z along the optical axis).

#include <cmath>
#include <stdexcept>

#include "geometry/pose.h"

namespace pbvs {
namespace test {

// X_AC of a camera at eye_A whose optical axis passes through target_A, with its image "up"
// (-y_C) as close as possible to up_A. Throws if the view direction is parallel to up_A.
inline Pose LookAt(const Vector3& eye_A, const Vector3& target_A,
                   const Vector3& up_A = Vector3::UnitZ()) {
  const Vector3 z = (target_A - eye_A).normalized();
  const Vector3 x_unnormalised = z.cross(up_A);  // right = forward x up
  if (x_unnormalised.norm() < 1e-9) {
    throw std::invalid_argument("LookAt: view direction parallel to up");
  }
  const Vector3 x = x_unnormalised.normalized();
  const Vector3 y = z.cross(x);  // down
  Matrix3 R_AC;
  R_AC << x, y, z;
  return MakePose(R_AC, eye_A);
}

// Camera orbit for the closed-loop style tests: the camera on a circle of `radius` at
// `height` above target_A, tilted so that it looks at target_A, at angle `phase` (rad).
inline Pose OrbitCamera(const Vector3& target_A, double radius, double height, double phase) {
  const Vector3 eye = target_A + Vector3(radius * std::cos(phase), radius * std::sin(phase),
                                         height);
  return LookAt(eye, target_A, Vector3(std::cos(phase), std::sin(phase), 0.0));
}

}  // namespace test
}  // namespace pbvs
