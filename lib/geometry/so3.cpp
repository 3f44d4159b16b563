#include "geometry/so3.h"

#include <stdexcept>

namespace pbvs {

bool IsRigid(const Pose& X, double tol) {
  if (!X.matrix().allFinite()) return false;
  const Matrix3 R = X.linear();
  return (R.transpose() * R - Matrix3::Identity()).norm() <= tol &&
         std::abs(R.determinant() - 1.0) <= tol;
}

void CheckRigid(const Pose& X, const std::string& what) {
  if (!X.matrix().allFinite()) {
    throw std::invalid_argument(what +
                                ": expected a finite pose (a rotation and a translation in m), "
                                "received NaN or infinity");
  }
  CheckRotation(X.linear(), (what + " rotation").c_str());
}

}  // namespace pbvs
