#include "estimation/core/midpoint.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

namespace pbvs {

RayPairMidpoint MidpointOfRays(const Vector3& o1, const Vector3& d1, const Vector3& o2,
                               const Vector3& d2) {
  // Minimise |o1 + t1 d1 - o2 - t2 d2|^2 (eq. 3 in least squares). With w = o1 - o2 the
  // normal equations are M t = r, M = [a -b; b -c], r = [-d; -e].
  const Vector3 w = o1 - o2;
  const double a = d1.dot(d1), b = d1.dot(d2), c = d2.dot(d2);
  const double d = d1.dot(w), e = d2.dot(w);
  const double denominator = a * c - b * b;  // = a c sin^2(angle between the rays)
  const double sin_angle = std::sqrt(std::max(0.0, denominator / (a * c)));
  if (!std::isfinite(sin_angle) || sin_angle < std::sin(kMinRayAngle)) {
    std::ostringstream msg;
    msg << "midpoint triangulation: expected two non-parallel rays, received rays "
        << std::asin(std::min(1.0, sin_angle)) << " rad apart";
    throw std::domain_error(msg.str());
  }
  RayPairMidpoint result;
  result.t1 = (b * e - c * d) / denominator;
  result.t2 = (a * e - b * d) / denominator;
  if (result.t1 <= 0.0 || result.t2 <= 0.0) {
    std::ostringstream msg;
    msg << "midpoint triangulation: expected the point in front of both cameras, received "
        << "ray parameters t1 = " << result.t1 << ", t2 = " << result.t2;
    throw std::domain_error(msg.str());
  }
  const Vector3 foot1 = o1 + result.t1 * d1;
  const Vector3 foot2 = o2 + result.t2 * d2;
  // docs/DESIGN.md: eq. (5) as printed uses t1 in the second term; the midpoint uses each ray's
  // own parameter.
  result.p_A = 0.5 * (foot1 + foot2);
  result.gap = (foot1 - foot2).norm();
  result.parallax = std::atan2(d1.cross(d2).norm(), b);

  // Implicit differentiation of M t = r: dt = M^-1 (dr - dM t).
  Eigen::Matrix2d M;
  M << a, -b, b, -c;
  const Eigen::Matrix2d M_inv = M.inverse();
  const double t1 = result.t1, t2 = result.t2;
  Eigen::Matrix<double, 2, 3> rhs1, rhs2;
  // d/d d1: da = 2 d1^T, db = d2^T, dd = w^T.
  rhs1.row(0) = -w.transpose() - (2.0 * t1 * d1 - t2 * d2).transpose();
  rhs1.row(1) = -(t1 * d2).transpose();
  // d/d d2: db = d1^T, dc = 2 d2^T, de = w^T.
  rhs2.row(0) = (t2 * d1).transpose();
  rhs2.row(1) = -w.transpose() - (t1 * d1 - 2.0 * t2 * d2).transpose();
  const Eigen::Matrix<double, 2, 3> dt_dd1 = M_inv * rhs1;
  const Eigen::Matrix<double, 2, 3> dt_dd2 = M_inv * rhs2;
  result.dp_dd1 = 0.5 * (d1 * dt_dd1.row(0) + t1 * Matrix3::Identity() + d2 * dt_dd1.row(1));
  result.dp_dd2 = 0.5 * (d1 * dt_dd2.row(0) + d2 * dt_dd2.row(1) + t2 * Matrix3::Identity());
  return result;
}

namespace {

RayPairMidpoint MidpointOfPixels(const PinholeCamera& camera, const Pose& X_AC1,
                                 const Vector2& uv1, const Pose& X_AC2, const Vector2& uv2) {
  if (!uv1.allFinite() || !uv2.allFinite()) {
    throw std::invalid_argument("midpoint triangulation: expected finite pixel coordinates, "
                                "received NaN or infinity");
  }
  // Eq. (1) in the pinhole convention: origin at the focal point, direction K^-1 [u v 1].
  return MidpointOfRays(X_AC1.translation(), X_AC1.linear() * camera.Ray(uv1),
                        X_AC2.translation(), X_AC2.linear() * camera.Ray(uv2));
}

Eigen::Matrix<double, 3, 4> PixelJacobian(const PinholeCamera& camera, const Pose& X_AC1,
                                          const Pose& X_AC2, const RayPairMidpoint& m) {
  Eigen::Matrix<double, 3, 4> J;
  J.leftCols<2>() = m.dp_dd1 * X_AC1.linear() * camera.RayJacobian();
  J.rightCols<2>() = m.dp_dd2 * X_AC2.linear() * camera.RayJacobian();
  return J;
}

}  // namespace

TriangulatedPoint TriangulateMidpoint(const PinholeCamera& camera, const Pose& X_AC1,
                                      const Vector2& uv1, const Pose& X_AC2,
                                      const Vector2& uv2, double pixel_std) {
  const RayPairMidpoint m = MidpointOfPixels(camera, X_AC1, uv1, X_AC2, uv2);
  const Eigen::Matrix<double, 3, 4> J = PixelJacobian(camera, X_AC1, X_AC2, m);
  TriangulatedPoint point;
  point.p_A = m.p_A;
  point.covariance = pixel_std * pixel_std * J * J.transpose();
  point.parallax = m.parallax;
  point.gap = m.gap;
  return point;
}

Eigen::Matrix<double, 3, 4> TriangulationPixelJacobian(const PinholeCamera& camera,
                                                       const Pose& X_AC1, const Vector2& uv1,
                                                       const Pose& X_AC2, const Vector2& uv2) {
  return PixelJacobian(camera, X_AC1, X_AC2, MidpointOfPixels(camera, X_AC1, uv1, X_AC2, uv2));
}

Matrix3 MidpointCovarianceAt(const PinholeCamera& camera, const Pose& X_AC1, const Pose& X_AC2,
                             const Vector3& p_A, double pixel_std) {
  const Vector3 p_C1 = X_AC1.inverse() * p_A;
  const Vector3 p_C2 = X_AC2.inverse() * p_A;
  if (!(p_C1.z() > 0.0) || !(p_C2.z() > 0.0)) {
    std::ostringstream msg;
    msg << "midpoint covariance: expected the point in front of both cameras, received depths "
        << p_C1.z() << " and " << p_C2.z() << " m";
    throw std::domain_error(msg.str());
  }
  const Eigen::Matrix<double, 3, 4> J = TriangulationPixelJacobian(
      camera, X_AC1, camera.Project(p_C1), X_AC2, camera.Project(p_C2));
  return pixel_std * pixel_std * J * J.transpose();
}

}  // namespace pbvs
