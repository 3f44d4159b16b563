#pragma once
// Poses in monogram notation (docs/DESIGN.md "Frames and notation"): X_AB is the pose of frame B
// in frame A, so p_A = X_AB * p_B, and X_AC = X_AB * X_BC.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pbvs {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

// The paper's pose vector W = [X, Y, Z, phi, theta, psi] (section II), with
// R = Rz(phi) * Ry(theta) * Rx(psi) (ViSP's vpRzyxVector order).
using PoseVector = Eigen::Matrix<double, 6, 1>;
enum PoseVectorIndex : int {
  kPoseX = 0, kPoseY = 1, kPoseZ = 2, kPosePhi = 3, kPoseTheta = 4, kPosePsi = 5,
};

// Builds X_AB from p_AB and R_AB.
Pose MakePose(const Matrix3& R_AB, const Vector3& p_AB);

// W -> X and back. PoseVectorFromPose picks theta in [-pi/2, pi/2].
Pose PoseFromVector(const PoseVector& W);
PoseVector PoseVectorFromPose(const Pose& X);

// Geodesic distance between two rotations (rad) and between two positions (m).
double RotationAngleBetween(const Matrix3& R_a, const Matrix3& R_b);

// Throws std::invalid_argument if R is not a rotation to within tol (orthonormal, det +1).
void CheckRotation(const Matrix3& R, const char* what, double tol = 1e-6);

}  // namespace pbvs
