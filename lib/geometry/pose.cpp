#include "geometry/pose.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {

Pose MakePose(const Matrix3& R_AB, const Vector3& p_AB) {
  Pose X_AB = Pose::Identity();
  X_AB.linear() = R_AB;
  X_AB.translation() = p_AB;
  return X_AB;
}

Pose PoseFromVector(const PoseVector& W) {
  return MakePose(RotationFromRpy(W.segment<3>(kPosePhi)), W.head<3>());
}

PoseVector PoseVectorFromPose(const Pose& X) {
  PoseVector W;
  W.head<3>() = X.translation();
  W.segment<3>(kPosePhi) = RpyFromRotation(X.linear());
  return W;
}

double RotationAngleBetween(const Matrix3& R_a, const Matrix3& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

void CheckRotation(const Matrix3& R, const char* what, double tol) {
  const double orthonormality = (R.transpose() * R - Matrix3::Identity()).norm();
  const double det = R.determinant();
  if (!R.allFinite() || orthonormality > tol || std::abs(det - 1.0) > tol) {
    std::ostringstream msg;
    msg << what << ": expected a rotation matrix (R^T R = I, det R = +1), received one with "
        << "|R^T R - I| = " << orthonormality << " and det R = " << det;
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace pbvs
