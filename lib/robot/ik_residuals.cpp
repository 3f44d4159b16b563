#include "robot/ik_residuals.h"

#include "geometry/so3.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

namespace pbvs {
namespace {

// Rotation vector (axis times angle, angle in [0, pi]) of R, through the quaternion so that
// small angles keep full precision (acos of the trace would lose half the digits).
Vector3 RotationVectorFromMatrix(const Matrix3& R) {
  Eigen::Quaterniond quaternion(R);
  quaternion.normalize();
  if (quaternion.w() < 0.0) quaternion.coeffs() *= -1.0;
  const double sin_half_angle = quaternion.vec().norm();
  // angle / sin(angle / 2) -> 2 / cos(angle / 2) as the angle -> 0.
  const double scale = sin_half_angle < 1e-8
                           ? 2.0 / quaternion.w()
                           : 2.0 * std::atan2(sin_half_angle, quaternion.w()) / sin_half_angle;
  return scale * quaternion.vec();
}

// Inverse of the SO(3) left Jacobian: log(exp(delta) R) = phi + J_l^-1(phi) delta + O(delta^2)
// with phi = log(R) (Barfoot, "State Estimation for Robotics", eq. 7.77a).
Matrix3 InverseLeftJacobian(const Vector3& phi) {
  const double angle = phi.norm();
  // 1/angle^2 - (1 + cos) / (2 angle sin), written with cot(angle/2) so it stays finite at pi;
  // its series 1/12 + angle^2/720 near 0.
  const double coefficient =
      angle < 1e-3 ? 1.0 / 12.0 + angle * angle / 720.0
                   : 1.0 / (angle * angle) - 1.0 / (2.0 * angle * std::tan(0.5 * angle));
  const Matrix3 S = Skew(phi);
  return Matrix3::Identity() - 0.5 * S + coefficient * S * S;
}

}  // namespace

IkResidual FlangePoseResidual(const SerialArm& arm, const Pose& X_BE_desired,
                              double rotation_weight, const JointVector& q) {
  const Pose X_BE = arm.ForwardKinematics(q);
  const ArmJacobian J = arm.Jacobian(q);
  // R_BE changes as exp([w_B dt]) R_BE, so the error R_BE R_BE*^T is perturbed on the left.
  const Vector3 phi = RotationVectorFromMatrix(X_BE.linear() * X_BE_desired.linear().transpose());
  IkResidual residual;
  residual.value.head<3>() = X_BE.translation() - X_BE_desired.translation();
  residual.value.tail<3>() = rotation_weight * phi;
  residual.jacobian.resize(6, arm.num_joints());
  residual.jacobian.topRows<3>() = J.topRows<3>();
  residual.jacobian.bottomRows<3>() =
      rotation_weight * InverseLeftJacobian(phi) * J.bottomRows<3>();
  residual.position_error = residual.value.head<3>().norm();
  residual.rotation_error = phi.norm();
  return residual;
}

IkResidual LookAtResidual(const SerialArm& arm, const Pose& X_EC, const Vector3& p_BC_desired,
                          const Vector3& look_at_B, double rotation_weight,
                          const JointVector& q) {
  const Pose X_BE = arm.ForwardKinematics(q);
  const ArmJacobian J = arm.Jacobian(q);
  const Pose X_BC = X_BE * X_EC;
  const Vector3 p_BC = X_BC.translation();
  const Vector3 z_C_in_B = X_BC.linear().col(2);
  const Vector3 p_CL_B = look_at_B - p_BC;  // camera centre to look-at point
  const double distance = p_CL_B.norm();
  if (!(distance >= kMinLookAtDistance)) {
    std::ostringstream msg;
    msg << "look-at residual: expected the camera centre at least " << kMinLookAtDistance
        << " m from the look-at point, received " << distance << " m";
    throw std::domain_error(msg.str());
  }
  const Vector3 u = p_CL_B / distance;

  // The camera centre moves as v_E + w x (R_BE p_EC); z_C turns as w x z_C.
  const Vector3 p_EC_B = X_BE.linear() * X_EC.translation();
  const Eigen::Matrix<double, 3, Eigen::Dynamic> J_p_BC =
      J.topRows<3>() - Skew(p_EC_B) * J.bottomRows<3>();
  const Eigen::Matrix<double, 3, Eigen::Dynamic> J_z_C = -Skew(z_C_in_B) * J.bottomRows<3>();
  // du/dp_BC = -(I - u u^T) / distance.
  const Matrix3 du_dp_BC = -(Matrix3::Identity() - u * u.transpose()) / distance;

  IkResidual residual;
  residual.value.head<3>() = p_BC - p_BC_desired;
  residual.value.tail<3>() = rotation_weight * (z_C_in_B - u);
  residual.jacobian.resize(6, arm.num_joints());
  residual.jacobian.topRows<3>() = J_p_BC;
  residual.jacobian.bottomRows<3>() = rotation_weight * (J_z_C - du_dp_BC * J_p_BC);
  residual.position_error = residual.value.head<3>().norm();
  residual.rotation_error = std::atan2(z_C_in_B.cross(u).norm(), z_C_in_B.dot(u));
  return residual;
}

}  // namespace pbvs
