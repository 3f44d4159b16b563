#pragma once
// The residuals r(q) that the inverse kinematics solvers (robot/inverse_kinematics.h) drive
// to zero, with their analytic Jacobians dr/dq. They live apart from the solver so that each
// Jacobian has its own finite-difference test.

#include <Eigen/Core>

#include "geometry/pose.h"
#include "robot/serial_arm.h"

namespace pbvs {

using IkResidualVector = Eigen::Matrix<double, 6, 1>;
using IkResidualJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct IkResidual {
  IkResidualVector value;        // rows 0-2 in m, rows 3-5 in m (rad times rotation_weight)
  IkResidualJacobian jacobian;   // d(value)/dq, 6 x n
  double position_error = 0.0;   // m, norm of rows 0-2
  double rotation_error = 0.0;   // rad, the unweighted angle the rows 3-5 measure
};

// Flange pose task, all in B:
//   r = [p_BE(q) - p_BE*;  w * log(R_BE(q) * R_BE*^T)]
// with log the rotation vector and w = rotation_weight (m per rad). rotation_error is the
// angle of R_BE(q)^T R_BE*.
IkResidual FlangePoseResidual(const SerialArm& arm, const Pose& X_BE_desired,
                              double rotation_weight, const JointVector& q);

// Camera look-at task, all in B:
//   r = [p_BC(q) - p_BC*;  w * (z_C(q) - u(q))],  u = (look_at_B - p_BC(q)) / |...|
// z_C - u rather than z_C x u: the cross product also vanishes with the camera looking
// away from the point. The rows 3-5 have rank 2 (rotation about the optical axis is free).
// rotation_error is the angle between z_C and u. Throws std::domain_error if the camera
// centre is within kMinLookAtDistance of look_at_B (the direction is undefined there).
constexpr double kMinLookAtDistance = 1e-9;  // m
IkResidual LookAtResidual(const SerialArm& arm, const Pose& X_EC, const Vector3& p_BC_desired,
                          const Vector3& look_at_B, double rotation_weight,
                          const JointVector& q);

}  // namespace pbvs
