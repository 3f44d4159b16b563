#include "geometry/roll_pitch_yaw.h"

#include "geometry/so3.h"

#include <cmath>

namespace pbvs {
namespace {

Matrix3 Rx(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3 R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}
Matrix3 Ry(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3 R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}
Matrix3 Rz(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}
// d/da of the elementary rotations: R'(a) = R(a) * [e]x for the rotation axis e.
}  // namespace

Matrix3 RotationFromRpy(const Vector3& rpy) { return Rz(rpy[0]) * Ry(rpy[1]) * Rx(rpy[2]); }

Vector3 RpyFromRotation(const Matrix3& R) {
  // R(2,0) = -sin(theta); R(2,1) = cos(theta) sin(psi); R(2,2) = cos(theta) cos(psi);
  // R(1,0) = sin(phi) cos(theta); R(0,0) = cos(phi) cos(theta).
  const double cos_theta = std::hypot(R(0, 0), R(1, 0));
  const double theta = std::atan2(-R(2, 0), cos_theta);
  if (cos_theta > 1e-12) {
    return Vector3(std::atan2(R(1, 0), R(0, 0)), theta, std::atan2(R(2, 1), R(2, 2)));
  }
  // Gimbal lock: only phi -+ psi is observable; put it all into psi.
  return Vector3(0.0, theta, std::atan2(-R(1, 2), R(1, 1)));
}

std::array<Matrix3, 3> RotationRpyDerivatives(const Vector3& rpy) {
  const Matrix3 rz = Rz(rpy[0]), ry = Ry(rpy[1]), rx = Rx(rpy[2]);
  return {rz * Skew(Vector3::UnitZ()) * ry * rx, rz * ry * Skew(Vector3::UnitY()) * rx,
          rz * ry * rx * Skew(Vector3::UnitX())};
}

double WrapAngle(double angle) {
  const double two_pi = 2.0 * M_PI;
  double wrapped = std::fmod(angle + M_PI, two_pi);
  if (wrapped < 0) wrapped += two_pi;
  return wrapped - M_PI;
}

}  // namespace pbvs
