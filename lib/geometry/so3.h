#pragma once
// SO(3) helpers every part shares, written once.

#include <string>

#include "geometry/pose.h"

namespace pbvs {

// The cross-product matrix: Skew(a) * b = a x b.
inline Matrix3 Skew(const Vector3& v) {
  Matrix3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// Whether X is a rigid pose: every entry finite, its rotation a rotation within tol.
bool IsRigid(const Pose& X, double tol = 1e-6);

// Throws std::invalid_argument("<what>: expected a finite pose ...") for a non-finite entry
// and CheckRotation's message ("<what> rotation: ...") for a rotation that is not one.
void CheckRigid(const Pose& X, const std::string& what);

}  // namespace pbvs
