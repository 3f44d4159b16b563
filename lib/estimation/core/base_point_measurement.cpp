#include "estimation/core/base_point_measurement.h"

#include "geometry/so3.h"

#include <Eigen/Geometry>

namespace pbvs {
BasePointMeasurement BasePointMeasurementOf(const ModelMeasurement& measurement) {
  BasePointMeasurement result;
  for (size_t j = 0; j < measurement.triangulated.size(); ++j) {
    if (measurement.triangulated[j]) result.point_indices.push_back(static_cast<int>(j));
  }
  const int m = static_cast<int>(result.point_indices.size());
  const Matrix3 R_BE = measurement.X_BE.linear();
  result.p_B.resize(3 * m);
  result.covariance = Eigen::MatrixXd::Zero(3 * m, 3 * m);
  for (int k = 0; k < m; ++k) {
    const int j = result.point_indices[k];
    result.p_B.segment<3>(3 * k) = measurement.X_BE * measurement.points_E.col(j);
    result.covariance.block<3, 3>(3 * k, 3 * k) =
        R_BE * measurement.point_covariances[j] * R_BE.transpose();
  }
  return result;
}

Pose PerturbTargetPose(const Pose& X_BO, const TargetPoseDelta& delta) {
  const Vector3 omega = delta.segment<3>(kDeltaOmega);
  const double angle = omega.norm();
  const Matrix3 Exp = angle > 0.0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                  : Matrix3::Identity();
  return MakePose(X_BO.linear() * Exp,
                  X_BO.translation() + X_BO.linear() * delta.segment<3>(kDeltaTranslation));
}

Eigen::VectorXd BasePointOutput(const TargetLayout& layout, const Pose& X_BO,
                                const Eigen::VectorXd& beta_O,
                                const std::vector<int>& point_indices) {
  // The model's points carried into B: the output equation of eq. (14) with X_BO for X_EO.
  return ModelOutput(layout, X_BO, beta_O, point_indices);
}

Eigen::MatrixXd BasePointOutputJacobian(const TargetLayout& layout, const Pose& X_BO,
                                        const Eigen::VectorXd& beta_O,
                                        const std::vector<int>& point_indices) {
  const int n = layout.num_free();
  const int m = static_cast<int>(point_indices.size());
  const Matrix3 R_BO = X_BO.linear();
  const Eigen::Matrix3Xd points_O = layout.PointsFromModelVector(beta_O);
  // Where each point's free coordinates sit in beta_O (eq. 15).
  const std::vector<int>& free_rows = layout.free_rows();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3 * m, n + 6);
  for (int k = 0; k < m; ++k) {
    const int j = point_indices[k];
    for (int i = 0; i < n; ++i) {
      if (free_rows[i] / 3 == j) H.block<3, 1>(3 * k, i) = R_BO.col(free_rows[i] % 3);
    }
    // R Exp(omega) p ~ R (p + omega x p) = R p - R [p]x omega.
    H.block<3, 3>(3 * k, n + kDeltaOmega) = -R_BO * Skew(points_O.col(j));
    H.block<3, 3>(3 * k, n + kDeltaTranslation) = R_BO;
  }
  return H;
}

}  // namespace pbvs
