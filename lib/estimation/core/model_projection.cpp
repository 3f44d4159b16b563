#include "estimation/core/model_projection.h"

#include <sstream>
#include <stdexcept>

namespace pbvs {

std::vector<int> UsableFeatures(const Eigen::Matrix2Xd& uv_px, const std::vector<bool>& found,
                                const Pose& X_CO, const Eigen::Matrix3Xd& points_O) {
  std::vector<int> usable;
  for (int j = 0; j < points_O.cols(); ++j) {
    if (found[j] && uv_px.col(j).allFinite() &&
        (X_CO * points_O.col(j)).z() >= PinholeCamera::kMinDepth) {
      usable.push_back(j);
    }
  }
  return usable;
}

Eigen::MatrixXd ModelProjectionJacobian(const PinholeCamera& camera, const TargetLayout& layout,
                                        const Pose& X_CO, const Eigen::Matrix3Xd& points_O,
                                        const std::vector<int>& indices) {
  if (points_O.cols() != layout.num_points()) {
    std::ostringstream msg;
    msg << "model projection Jacobian: expected " << layout.num_points() << " points, received "
        << points_O.cols();
    throw std::invalid_argument(msg.str());
  }
  const std::vector<int>& rows = layout.free_rows();
  const int m = static_cast<int>(indices.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2 * m, layout.num_free());
  for (int k = 0; k < m; ++k) {
    const int j = indices[k];
    // p_C = R_CO p_O + p_CO, so d(u, v)/d(p_O) = d(u, v)/d(p_C) R_CO.
    const Eigen::Matrix<double, 2, 3> J_uv_pO =
        camera.ProjectJacobian(X_CO * points_O.col(j)) * X_CO.linear();
    for (int a = 0; a < static_cast<int>(rows.size()); ++a) {
      if (rows[a] / 3 == j) H.block<2, 1>(2 * k, a) = J_uv_pO.col(rows[a] % 3);
    }
  }
  return H;
}

std::vector<Matrix3> PointCovariancesOf(const TargetLayout& layout, const Eigen::MatrixXd& P_beta) {
  const std::vector<int>& rows = layout.free_rows();
  if (P_beta.rows() != layout.num_free() || P_beta.cols() != layout.num_free()) {
    std::ostringstream msg;
    msg << "model point covariances: expected a " << layout.num_free() << " x " << layout.num_free()
        << " covariance, received " << P_beta.rows() << " x " << P_beta.cols();
    throw std::invalid_argument(msg.str());
  }
  std::vector<Matrix3> covariances(static_cast<size_t>(layout.num_points()), Matrix3::Zero());
  for (size_t a = 0; a < rows.size(); ++a) {
    for (size_t b = 0; b < rows.size(); ++b) {
      if (rows[a] / 3 != rows[b] / 3) continue;
      covariances[static_cast<size_t>(rows[a] / 3)](rows[a] % 3, rows[b] % 3) =
          P_beta(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
    }
  }
  return covariances;
}

}  // namespace pbvs
