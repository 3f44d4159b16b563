#pragma once
// Midpoint triangulation (paper section II.A, eq. 3-6): the midpoint of the common
// perpendicular of two rays, with the point's covariance propagated from pixel noise.

#include <vector>

#include <Eigen/Core>

#include "camera/pinhole_camera.h"
#include "geometry/pose.h"

namespace pbvs {

// Rays r_i(t_i) = o_i + d_i t_i in one frame A.
struct RayPairMidpoint {
  Vector3 p_A;             // the midpoint (eq. 5)
  double t1 = 0.0;         // ray parameters at the feet of the common perpendicular
  double t2 = 0.0;
  double gap = 0.0;        // length of the common perpendicular (m)
  double parallax = 0.0;   // angle between the rays (rad)
  Matrix3 dp_dd1;          // d p_A / d d_1
  Matrix3 dp_dd2;          // d p_A / d d_2
};

// Rays closer to parallel than this (rad) have no usable intersection.
constexpr double kMinRayAngle = 1e-7;

// Solves eq. (3) in least squares and returns eq. (5). Throws std::domain_error if the rays
// are parallel (angle < kMinRayAngle) or the midpoint lies behind either ray's origin.
RayPairMidpoint MidpointOfRays(const Vector3& o1, const Vector3& d1, const Vector3& o2,
                               const Vector3& d2);

struct TriangulatedPoint {
  Vector3 p_A;
  Matrix3 covariance;  // m^2, from isotropic pixel noise in both views
  double parallax = 0.0;  // rad
  double gap = 0.0;       // m, length of the rays' common perpendicular
};

// One feature seen at uv1 by a camera at X_AC1 and at uv2 by a camera at X_AC2. Eq. (4) and
// (6) are the choice of A: with A = E2 (the current end-effector frame) the result is P^E2.
TriangulatedPoint TriangulateMidpoint(const PinholeCamera& camera, const Pose& X_AC1,
                                      const Vector2& uv1, const Pose& X_AC2,
                                      const Vector2& uv2, double pixel_std);

// d p_A / d [u1 v1 u2 v2] of TriangulateMidpoint (3x4), exposed for tests and consumers
// that want the full Jacobian.
Eigen::Matrix<double, 3, 4> TriangulationPixelJacobian(const PinholeCamera& camera,
                                                       const Pose& X_AC1, const Vector2& uv1,
                                                       const Pose& X_AC2, const Vector2& uv2);

// The covariance TriangulateMidpoint gives for the exact images of p_A in both cameras: the
// triangulation's noise model evaluated at a point of one's choosing (e.g. an estimate that
// does not carry the pair's own noise) rather than at the noisy midpoint. Throws
// std::domain_error if p_A is not in front of both cameras or the rays are parallel.
Matrix3 MidpointCovarianceAt(const PinholeCamera& camera, const Pose& X_AC1, const Pose& X_AC2,
                             const Vector3& p_A, double pixel_std);

}  // namespace pbvs
