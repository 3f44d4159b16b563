#pragma once
// The paper's roll-pitch-yaw convention, R = Rz(phi) * Ry(theta) * Rx(psi) (eq. 14).

#include <array>

#include "geometry/pose.h"

namespace pbvs {

// rpy = (phi, theta, psi) in rad.
Matrix3 RotationFromRpy(const Vector3& rpy);

// Inverse of RotationFromRpy with theta in [-pi/2, pi/2]. At theta = +-pi/2 (gimbal lock)
// phi is set to 0 and psi carries the whole rotation about the common axis.
Vector3 RpyFromRotation(const Matrix3& R);

// dR/dphi, dR/dtheta, dR/dpsi at rpy (used by the pose EKF's output Jacobian).
std::array<Matrix3, 3> RotationRpyDerivatives(const Vector3& rpy);

// Wraps an angle to [-pi, pi).
double WrapAngle(double angle);

}  // namespace pbvs
