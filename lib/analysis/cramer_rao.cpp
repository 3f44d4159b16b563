#include "analysis/cramer_rao.h"

#include "geometry/so3.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <sstream>
#include <stdexcept>

namespace pbvs {
Eigen::MatrixXd ProjectionJacobian(const PinholeCamera& camera, const TargetLayout& layout,
                                   const Eigen::Matrix3Xd& points_O, const Pose& X_BO,
                                   const Pose& X_BC, int j) {
  const int n = layout.num_free();
  const Pose X_CO = X_BC.inverse() * X_BO;
  const Vector3 p_O = points_O.col(j);
  const Eigen::Matrix<double, 2, 3> J_uv_pO = camera.ProjectJacobian(X_CO * p_O) * X_CO.linear();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, n + 6);
  // beta_O enters point j's coordinates one by one (TargetLayout::free_rows).
  for (int i = 0; i < n; ++i) {
    const int row = layout.free_rows()[i];
    if (row / 3 == j) J.col(i) = J_uv_pO.col(row % 3);
  }
  // p_O -> exp(delta) p_O = p_O + omega x p_O + t: d/domega = -[p_O]x, d/dt = I.
  J.block<2, 3>(0, n) = -J_uv_pO * Skew(p_O);
  J.block<2, 3>(0, n + 3) = J_uv_pO;
  return J;
}

CramerRaoBound ModelCramerRaoBound(const PinholeCamera& camera, const TargetLayout& layout,
                                   const Eigen::Matrix3Xd& points_O, const Pose& X_BO,
                                   const std::vector<Pose>& X_BC, double pixel_std) {
  if (!(pixel_std > 0.0)) {
    std::ostringstream msg;
    msg << "Cramér-Rao bound: pixel_std: expected a number > 0, received " << pixel_std;
    throw std::invalid_argument(msg.str());
  }
  const int n = layout.num_free();
  Eigen::MatrixXd fisher = Eigen::MatrixXd::Zero(n + 6, n + 6);
  CramerRaoBound bound;
  for (const Pose& X : X_BC) {
    const Pose X_CO = X.inverse() * X_BO;
    bool seen = false;
    for (int j = 0; j < layout.num_points(); ++j) {
      const Vector3 p_C = X_CO * Vector3(points_O.col(j));
      if (p_C.z() < PinholeCamera::kMinDepth || !camera.IsInImage(camera.Project(p_C))) continue;
      const Eigen::MatrixXd J = ProjectionJacobian(camera, layout, points_O, X_BO, X, j);
      fisher.noalias() += J.transpose() * J;
      ++bound.num_measurements;
      seen = true;
    }
    bound.num_views += seen ? 1 : 0;
  }
  fisher /= pixel_std * pixel_std;
  // Singular information: some combination of unknowns is not observed by these views.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(fisher);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (!(smallest > 1e-12 * eigen.eigenvalues().maxCoeff())) {
    std::ostringstream msg;
    msg << "Cramér-Rao bound: expected views that observe every model coordinate, received "
        << bound.num_views << " views whose Fisher information is singular";
    throw std::domain_error(msg.str());
  }
  const Eigen::MatrixXd covariance = eigen.eigenvectors() *
                                     eigen.eigenvalues().cwiseInverse().asDiagonal() *
                                     eigen.eigenvectors().transpose();
  bound.model_covariance = covariance.topLeftCorner(n, n);
  bound.model_std = bound.model_covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  return bound;
}

}  // namespace pbvs
