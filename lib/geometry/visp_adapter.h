#pragma once
// The one place where ViSP's poses meet ours (docs/DESIGN.md): ViSP's aMb is our X_AB. Only the
// .cpp includes ViSP, so callers stay free of its heavy headers.

#include "geometry/pose.h"

class vpHomogeneousMatrix;
class vpRzyxVector;

namespace pbvs {

// X_AB <-> aMb. FromVisp throws std::invalid_argument if aMb's rotation is not one.
void ToVisp(const Pose& X_AB, vpHomogeneousMatrix* aMb);
Pose FromVisp(const vpHomogeneousMatrix& aMb);

// Our rpy (phi, theta, psi) with R = Rz(phi) Ry(theta) Rx(psi) is ViSP's vpRzyxVector.
void ToVisp(const Vector3& rpy, vpRzyxVector* rzyx);
Vector3 FromVisp(const vpRzyxVector& rzyx);

}  // namespace pbvs
