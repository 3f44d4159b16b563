#include "target/target_frame.h"

#include <sstream>
#include <stdexcept>

namespace pbvs {

TargetFrame EstablishTargetFrame(const TargetLayout& layout, const Eigen::Matrix3Xd& points_A) {
  if (points_A.cols() != layout.num_points() || !points_A.allFinite()) {
    std::ostringstream msg;
    msg << "target frame: expected " << layout.num_points() << " finite points, received "
        << points_A.cols() << (points_A.allFinite() ? "" : " with non-finite values");
    throw std::invalid_argument(msg.str());
  }
  const Vector3 origin = points_A.col(layout.origin_index());
  const Vector3 to_axis = points_A.col(layout.axis_index()) - origin;
  const Vector3 to_plane = points_A.col(layout.plane_index()) - origin;
  // Eq. (7) finds the plane feature's angle beta by the law of cosines; Gram-Schmidt below
  // gives the same X4 = d45 cos(beta), Y4 = +d45 sin(beta) without the arccos, and eq. (8)'s
  // rotation columns directly.
  const double d_axis = to_axis.norm();
  if (d_axis < kMinFrameFeatureSeparation) {
    std::ostringstream msg;
    msg << "target frame: expected the origin feature " << layout.origin_label()
        << " and the axis feature " << layout.axis_label() << " apart, received them "
        << d_axis << " m apart";
    throw std::domain_error(msg.str());
  }
  const Vector3 x_axis = to_axis / d_axis;
  const Vector3 y_part = to_plane - to_plane.dot(x_axis) * x_axis;
  const double d_off_axis = y_part.norm();
  if (d_off_axis < kMinFrameFeatureSeparation) {
    std::ostringstream msg;
    msg << "target frame: expected the plane feature " << layout.plane_label()
        << " off the line through features " << layout.origin_label() << " and "
        << layout.axis_label() << ", received it " << d_off_axis
        << " m from that line (collinear)";
    throw std::domain_error(msg.str());
  }
  const Vector3 y_axis = y_part / d_off_axis;
  Matrix3 R_AO;
  R_AO.col(0) = x_axis;
  R_AO.col(1) = y_axis;
  R_AO.col(2) = x_axis.cross(y_axis);
  TargetFrame frame;
  frame.X_AO = MakePose(R_AO, origin);
  // Eq. (9): the points in O.
  frame.points_O = R_AO.transpose() * (points_A.colwise() - origin);
  return frame;
}

Eigen::MatrixXd TargetFramePointJacobian(const TargetLayout& layout,
                                         const Eigen::Matrix3Xd& points_A, const Vector3& p_O) {
  const TargetFrame frame = EstablishTargetFrame(layout, points_A);  // validates
  const Vector3 origin = points_A.col(layout.origin_index());
  const Vector3 to_axis = points_A.col(layout.axis_index()) - origin;
  const Vector3 to_plane = points_A.col(layout.plane_index()) - origin;
  const Matrix3& R = frame.X_AO.linear();
  const Vector3 x = R.col(0), y = R.col(1);
  const Vector3 y_raw = to_plane - to_plane.dot(x) * x;
  // Differentials of the Gram-Schmidt columns with respect to a = to_axis and q = to_plane:
  //   dx = (I - x x^T) da / |a|
  //   dy_raw = dq - x x^T dq - (x q^T + (q.x) I) dx,  dy = (I - y y^T) dy_raw / |y_raw|
  //   dz = dx cross y + x cross dy = -[y]x dx + [x]x dy.
  const Matrix3 I = Matrix3::Identity();
  auto skew = [](const Vector3& v) {
    Matrix3 S;
    S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return S;
  };
  const Matrix3 dx_da = (I - x * x.transpose()) / to_axis.norm();
  const Matrix3 dyraw_dx = -(x * to_plane.transpose() + to_plane.dot(x) * I);
  const Matrix3 dy_dyraw = (I - y * y.transpose()) / y_raw.norm();
  const Matrix3 dy_da = dy_dyraw * dyraw_dx * dx_da;
  const Matrix3 dy_dq = dy_dyraw * (I - x * x.transpose());
  const Matrix3 dz_da = -skew(y) * dx_da + skew(x) * dy_da;
  const Matrix3 dz_dq = skew(x) * dy_dq;
  // p_A = origin + R p_O: d p_A = d origin + p_Ox dx + p_Oy dy + p_Oz dz.
  const Matrix3 dp_da = p_O.x() * dx_da + p_O.y() * dy_da + p_O.z() * dz_da;
  const Matrix3 dp_dq = p_O.y() * dy_dq + p_O.z() * dz_dq;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 3 * layout.num_points());
  // a = axis - origin and q = plane - origin, so the origin enters with -(dp_da + dp_dq).
  J.block<3, 3>(0, 3 * layout.origin_index()) = I - dp_da - dp_dq;
  J.block<3, 3>(0, 3 * layout.axis_index()) = dp_da;
  J.block<3, 3>(0, 3 * layout.plane_index()) = dp_dq;
  return J;
}

}  // namespace pbvs
