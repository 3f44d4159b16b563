#include "geometry/visp_adapter.h"

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRzyxVector.h>

namespace pbvs {

void ToVisp(const Pose& X_AB, vpHomogeneousMatrix* aMb) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) (*aMb)[r][c] = X_AB.linear()(r, c);
    (*aMb)[r][3] = X_AB.translation()[r];
  }
  (*aMb)[3][0] = (*aMb)[3][1] = (*aMb)[3][2] = 0.0;
  (*aMb)[3][3] = 1.0;
}

Pose FromVisp(const vpHomogeneousMatrix& aMb) {
  Matrix3 R;
  Vector3 p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = aMb[r][c];
    p[r] = aMb[r][3];
  }
  CheckRotation(R, "ViSP homogeneous matrix");
  return MakePose(R, p);
}

void ToVisp(const Vector3& rpy, vpRzyxVector* rzyx) {
  // vpRzyxVector stores (phi, theta, psi) for R = Rz(phi) Ry(theta) Rx(psi).
  rzyx->buildFrom(rpy[0], rpy[1], rpy[2]);
}

Vector3 FromVisp(const vpRzyxVector& rzyx) { return Vector3(rzyx[0], rzyx[1], rzyx[2]); }

}  // namespace pbvs
